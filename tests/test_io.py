"""Files in and out: every format round-trips geometry, parts and vertex order."""

import numpy as np
import pytest
import trimesh

from SARWorkbench import io
from SARWorkbench.io import units
from SARWorkbench.core import analyze, resize

from . import shapes
from .conftest import DATA


def two_part_scene():
    """A scene with two named nodes, one geometry instanced twice, and a transform."""
    seat = trimesh.creation.box(extents=(1000, 400, 40))
    leg = trimesh.creation.box(extents=(40, 40, 400))
    scene = trimesh.Scene()
    scene.add_geometry(seat, geom_name="seat", node_name="seat",
                       transform=trimesh.transformations.translation_matrix((0, 0, 420)))
    for k, x in enumerate((-450, 450)):
        scene.add_geometry(leg, geom_name="leg", node_name=f"leg{k}",
                           transform=trimesh.transformations.translation_matrix((x, 0, 200)))
    return scene


def test_glb_scene_parts_instances_and_transforms_survive(tmp_path):
    source = tmp_path / "bench.glb"
    source.write_bytes(two_part_scene().export(file_type="glb"))
    asset = io.load(source)
    assert asset.num_parts == 3 and asset.mesh.num_vertices == 3 * 8
    np.testing.assert_allclose(asset.mesh.extents, (1000, 400, 440))
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (1500, None, None), anchor="center")
    target = tmp_path / "wide.glb"
    io.save(asset, out, target)
    back = io.load(target)
    assert sorted(p.name for p in back.parts) == ["leg0", "leg1", "seat"]
    np.testing.assert_allclose(back.mesh.extents, (1500, 400, 440), atol=1e-4)
    # the legs were one instanced geometry; now they sit at different places, each keeps its size
    for part in back.parts:
        if part.name.startswith("leg"):
            np.testing.assert_allclose(np.ptp(back.mesh.vertices[part.vertices], axis=0), (40, 40, 400), atol=1e-4)


@pytest.mark.parametrize("ext", ["glb", "ply", "off", "obj", "3mf", "stl"])
def test_vertex_order_and_coordinates_round_trip(tmp_path, ext):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    an = analyze(mesh)
    out = resize(mesh, an, (150, 60, 40))
    path = tmp_path / f"box.{ext}"
    written = io.write_mesh(out, path)  # mm, z up: a GLB is written in metres, y up
    back = io.load(path).mesh
    out = out.replace(vertices=units.apply(written["matrix"], out.vertices))
    if ext == "stl":  # STL holds triangles, not shared vertices: the same corners, face by face
        np.testing.assert_allclose(back.vertices[back.faces], out.vertices[out.faces], atol=1e-4)
    else:
        assert back.num_vertices == out.num_vertices
        np.testing.assert_allclose(back.vertices, out.vertices, atol=1e-5)
        np.testing.assert_array_equal(back.faces, out.faces)


def test_ascii_and_binary_stl(tmp_path):
    box = trimesh.creation.box(extents=(10, 20, 30))
    (tmp_path / "a.stl").write_text(trimesh.exchange.stl.export_stl_ascii(box))
    (tmp_path / "b.stl").write_bytes(trimesh.exchange.stl.export_stl(box))
    for name in ("a.stl", "b.stl"):
        np.testing.assert_allclose(io.load(tmp_path / name).mesh.extents, (10, 20, 30))


def test_obj_groups_and_materials_of_a_real_model(tmp_path):
    source = DATA / "corpus" / "couch2" / "couch2.obj"
    asset = io.load(source)
    assert asset.num_parts >= 2
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (300, None, None))
    target = tmp_path / "couch.obj"
    io.save(asset, out, target)
    assert (tmp_path / "couch.mtl").exists()
    back = io.load(target)
    np.testing.assert_allclose(back.mesh.extents[0], 300, atol=1e-4)
    assert back.mesh.num_faces == asset.mesh.num_faces


def test_step_is_tessellated_watertight(tmp_path):
    import cadquery as cq

    from SARWorkbench.ops.watertight import check_mesh

    path = tmp_path / "cabinet.step"
    cq.exporters.export(cq.Workplane().box(600, 400, 700).edges().fillet(10), str(path))
    asset = io.load(path)
    assert asset.unit == "millimeters"
    np.testing.assert_allclose(asset.mesh.extents, (600, 400, 700), atol=1e-6)
    check = check_mesh(asset.mesh)
    assert check["is_watertight"] and check["genus"] == 0


def test_saving_never_leaves_partial_files(tmp_path):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    with pytest.raises(io.FileError, match="unknown format"):
        io.write_mesh(mesh, tmp_path / "box.dwg")
    with pytest.raises(io.FileError, match="does not exist"):
        io.write_mesh(mesh, tmp_path / "missing" / "box.stl")
    assert list(tmp_path.iterdir()) == []


def test_outputs_get_ordinary_permissions(tmp_path):
    import os
    import stat

    mesh = shapes.rounded_box(100, 50, 30, 5)
    io.write_mesh(mesh, tmp_path / "box.stl")
    mode = stat.S_IMODE(os.stat(tmp_path / "box.stl").st_mode)
    mask = os.umask(0)
    os.umask(mask)
    assert mode == 0o666 & ~mask
