"""Binary STL (and GLB) read and written with numpy: the same triangles as trimesh reads, the
checks of the general reader kept, and what other readers make of the files written."""

import numpy as np
import pytest
import trimesh

from SARWorkbench import io
from SARWorkbench.core import analyze, resize
from SARWorkbench.io import stlfile

from . import shapes


def _binary_stl(path, mesh, header=b"made by a test"):
    data = bytearray(trimesh.exchange.stl.export_stl(mesh))
    data[:80] = header.ljust(80, b" ")
    path.write_bytes(bytes(data))
    return path


def test_binary_stl_reads_as_trimesh_reads_it(tmp_path):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    box = trimesh.Trimesh(mesh.vertices, mesh.faces)
    path = _binary_stl(tmp_path / "box.stl", box, header=b"solid but binary")  # a header may say "solid"
    asset = io.load(path)
    plain = trimesh.load(path, process=False)
    np.testing.assert_array_equal(asset.mesh.vertices[asset.mesh.faces], plain.vertices[plain.faces])
    merged = trimesh.load(path)  # trimesh's default merges equal corners, as this reader does
    assert asset.mesh.num_vertices == len(merged.vertices)
    assert asset.num_parts == 1 and asset.parts[0].name == "box.stl" and asset.unit is None


def test_binary_stl_written_is_what_trimesh_reads(tmp_path):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    io.write_mesh(mesh, tmp_path / "out.stl")
    data = (tmp_path / "out.stl").read_bytes()
    assert not data.startswith(b"solid") and len(data) == 84 + 50 * mesh.num_faces
    back = trimesh.load(tmp_path / "out.stl")
    assert back.is_watertight and back.is_winding_consistent
    np.testing.assert_allclose(back.extents, mesh.extents, atol=1e-4)
    # the normals written are the corners' own (trimesh recomputes them the same)
    records = np.frombuffer(data[84:], stlfile.RECORD)
    np.testing.assert_allclose(records["normal"], trimesh.load(tmp_path / "out.stl", process=False).face_normals,
                               atol=1e-5)


def test_stl_in_chunks_is_the_stl_at_once(tmp_path, monkeypatch):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    io.write_mesh(mesh, tmp_path / "whole.stl")
    monkeypatch.setattr(stlfile, "CHUNK_TRIANGLES", 7)
    io.write_mesh(mesh, tmp_path / "chunked.stl")
    assert (tmp_path / "whole.stl").read_bytes() == (tmp_path / "chunked.stl").read_bytes()


def test_a_binary_stl_that_lies_about_its_size_goes_to_the_general_reader(tmp_path):
    box = trimesh.creation.box(extents=(10, 20, 30))
    path = _binary_stl(tmp_path / "cut.stl", box)
    path.write_bytes(path.read_bytes()[:-20])  # truncated: the count no longer fits the size
    assert stlfile.binary_triangle_count(path, path.stat().st_size) is None
    with pytest.raises(io.FileError) as error:
        io.load(path)
    assert "\n" not in str(error.value) and "cut.stl" in str(error.value)


def test_an_empty_binary_stl_holds_no_triangles(tmp_path):
    path = tmp_path / "none.stl"
    path.write_bytes(b"x" * 80 + b"\0\0\0\0")
    with pytest.raises(io.FileError, match="none.stl holds no triangles"):
        io.load(path)


def test_a_binary_stl_with_nan_is_refused_in_one_line(tmp_path):
    box = trimesh.creation.box(extents=(10, 20, 30))
    path = _binary_stl(tmp_path / "nan.stl", box)
    data = bytearray(path.read_bytes())
    data[84 + 12: 84 + 16] = np.array([np.nan], "<f4").tobytes()
    path.write_bytes(bytes(data))
    with pytest.raises(io.FileError, match="non-finite coordinate"):
        io.load(path)


def test_welding_survives_a_collision_of_its_key():
    """Two positions whose 64-bit keys collide must stay two (the rows are then compared)."""
    golden = 0x9E3779B97F4A7C15
    a = np.array([[0x3F800000, 0x40000000, 0]], np.uint32)
    b = np.array([[0x3F800000 ^ (golden >> 32), 0x40000000 ^ (golden & 0xFFFFFFFF), 1]], np.uint32)
    points = np.vstack([a, b, a]).view(np.float32)
    ids, first = stlfile.weld_float32(np.ascontiguousarray(points))
    assert ids[0] == ids[2] != ids[1] and len(first) == 2
    rng = np.random.default_rng(0)
    grid = rng.integers(0, 5, (1000, 3)).astype(np.float32)
    ids, first = stlfile.weld_float32(grid)
    np.testing.assert_array_equal(grid[first][ids], grid)
    assert len(first) == len(np.unique(grid, axis=0))


# ------------------------------------------------------------------ GLB resized in place

def _textured_glb(tmp_path):
    """A real textured model with several parts, as a GLB (through the general writer)."""
    from .conftest import DATA

    asset = io.load(DATA / "corpus" / "couch2" / "couch2.obj")
    path = tmp_path / "couch.glb"
    io.save(asset, asset.mesh, path, up="y")
    return path


def test_a_plain_glb_reads_as_trimesh_reads_it(tmp_path):
    path = _textured_glb(tmp_path)
    plain, general = io.load(path, output_kind="glb"), io.load(path)
    assert plain.plain_glb is not None and general.plain_glb is None
    assert plain.mesh.uvs is not None and plain.num_parts == general.num_parts >= 2
    np.testing.assert_array_equal(plain.mesh.vertices, general.mesh.vertices)
    np.testing.assert_array_equal(plain.mesh.faces, general.mesh.faces)
    np.testing.assert_array_equal(plain.mesh.uvs, general.mesh.uvs)
    assert [p.name for p in plain.parts] == [p.name for p in general.parts]
    np.testing.assert_array_equal(plain.part_masks(), general.part_masks())


def test_a_plain_glb_resized_in_place_is_what_the_general_writer_writes(tmp_path):
    from .test_manufacturing import gltf_validator

    path = _textured_glb(tmp_path)
    plain, general = io.load(path, output_kind="glb"), io.load(path)
    an = analyze(plain.mesh, groups=plain.part_masks())
    out = resize(plain.mesh, an, tuple(an.extents * (1.4, 1.0, 1.2)))
    io.save(plain, out, tmp_path / "plain.glb")
    io.save(general, out, tmp_path / "general.glb")
    a, b = io.load(tmp_path / "plain.glb"), io.load(tmp_path / "general.glb")

    def by_part(asset):
        m = asset.mesh
        return {p.name: (m.vertices[p.vertices], m.uvs[p.vertices], m.faces[p.faces] - p.vertices.start)
                for p in asset.parts}

    mine, theirs = by_part(a), by_part(b)
    assert mine.keys() == theirs.keys()
    for name, (vertices, uvs, faces) in mine.items():
        np.testing.assert_allclose(vertices, theirs[name][0], atol=1e-6 * an.extents.max())
        np.testing.assert_allclose(uvs, theirs[name][1], atol=1e-6)
        np.testing.assert_array_equal(faces, theirs[name][2])
    # the textures are the input's bytes, and the Khronos validator finds nothing wrong
    from SARWorkbench.io.glb import read_glb

    def images(file):
        tree, binary = read_glb(file.read_bytes())
        views = [tree["bufferViews"][i["bufferView"]] for i in tree.get("images", [])]
        return [binary[v.get("byteOffset", 0): v.get("byteOffset", 0) + v["byteLength"]] for v in views]

    assert images(tmp_path / "plain.glb") == images(path) and images(path)
    report = gltf_validator([tmp_path / "plain.glb"])[str(tmp_path / "plain.glb")]
    assert report["errors"] == 0 and report["warnings"] == 0, report["messages"]
    assert report["generator"].startswith("SARWorkbench")


def test_glbs_that_are_not_plain_go_through_trimesh(tmp_path):
    from .test_io import two_part_scene

    instanced = tmp_path / "bench.glb"  # one geometry drawn by two nodes
    instanced.write_bytes(two_part_scene().export(file_type="glb"))
    assert io.load(instanced, output_kind="glb").plain_glb is None
    from SARWorkbench.io.glb import read_glb, write_glb

    tree, binary = read_glb(_textured_glb(tmp_path).read_bytes())
    for change in ({"extensionsRequired": ["KHR_draco_mesh_compression"]}, {"skins": [{"joints": [0]}]}):
        odd = tmp_path / "odd.glb"
        odd.write_bytes(write_glb({**tree, **change}, binary))
        assert io.load(odd, output_kind="glb").plain_glb is None


@pytest.mark.parametrize("kind", ["glb", "stl"])
def test_resizing_a_glb_or_stl_into_its_format_needs_no_trimesh(tmp_path, kind):
    """What keeps the command near the file-copy floor: trimesh (and scipy) take 0.5-0.8 s to import."""
    import subprocess
    import sys

    path = _textured_glb(tmp_path)
    if kind == "stl":
        path = tmp_path / "couch.stl"
        io.write_mesh(shapes.rounded_box(100, 50, 30, 5), path)
    code = ("import sys; from SARWorkbench.cli import main; "
            f"code = main(['resize', {str(path)!r}, '-o', {str(tmp_path / ('w.' + kind))!r}, "
            f"'--width', {'3' if kind == 'glb' else '150'!r}]); "
            "print(code, 'trimesh' in sys.modules, 'scipy' in sys.modules, 'PIL' in sys.modules)")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.stdout.split()[-4:] == ["0", "False", "False", "False"], run.stdout + run.stderr


def test_an_stl_asset_makes_its_scene_when_another_format_needs_it(tmp_path):
    """Written as GLB (metres, Y up) from an STL in cm, shipped to a worker process (pickled)."""
    import pickle

    path = tmp_path / "box.stl"
    io.write_mesh(shapes.rounded_box(100, 50, 30, 5), path)
    asset = pickle.loads(pickle.dumps(io.load(path)))
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (150, None, None))
    io.save(asset, out, tmp_path / "wide.glb", unit="cm")
    back = io.load(tmp_path / "wide.glb")
    np.testing.assert_allclose(back.mesh.extents, (1.5, 0.3, 0.5), atol=1e-6)  # 150 x 50 x 30 cm, Y up
    assert [p.name for p in back.parts] == ["box.stl"]


def test_reading_and_writing_a_large_stl_stays_small_in_memory(tmp_path):
    """What the file layer adds to a resize, per triangle (numpy's allocations, traced): the
    engine's own peak is measured end to end by make bench (scripts/bench_cli.py)."""
    import tracemalloc

    from scripts.bench_reliability import write_grid_box_stl

    path = tmp_path / "grid.stl"
    count = write_grid_box_stl(path, 300_000)
    tracemalloc.start()
    try:
        asset = io.load(path)
        _, read_peak = tracemalloc.get_traced_memory()
        kept = asset.mesh.vertices.nbytes + asset.mesh.faces.nbytes
        tracemalloc.reset_peak()
        before, _ = tracemalloc.get_traced_memory()
        io.write_mesh(asset.mesh, tmp_path / "out.stl")
        _, write_peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    # welded: a vertex per position (half a vertex a triangle on a grid) and the faces: 36 bytes
    # a triangle, against 96 for the corners as the file holds them
    assert kept / count < 40
    # reading: the 32-bit corners, the sort of their keys and the ids, about 110 bytes a triangle
    assert read_peak / count < 150, read_peak / count
    # writing: a chunk of records at a time, whatever the size
    assert write_peak - before < 200 * stlfile.CHUNK_TRIANGLES
    assert (tmp_path / "out.stl").stat().st_size == path.stat().st_size


@pytest.mark.parametrize("color", [None, (200, 120, 40, 255)])
def test_a_mesh_glb_is_what_trimesh_writes_byte_for_byte(tmp_path, color):
    """write_mesh writes a plain mesh's GLB itself, as trimesh's exporter lays it out, with
    vertex normals (area weighted; trimesh weighs by corner angle, so they differ a little)."""
    from SARWorkbench.io import units
    from SARWorkbench.io.writing import _glb_with_generator

    mesh = shapes.rounded_box(100, 50, 30, 5)
    io.write_mesh(mesh, tmp_path / "box.glb", color=color)
    matrix = units.output_frame("glb", "mm", "z")[0]
    geometry = trimesh.Trimesh(units.apply(matrix, mesh.vertices), mesh.faces, process=False)
    if color is not None:
        geometry.visual.face_colors = np.asarray(color, dtype=np.uint8)
    scene = trimesh.Scene()
    scene.add_geometry(geometry, geom_name="box", node_name="box")
    theirs = trimesh.load(trimesh.util.wrap_as_stream(_glb_with_generator(scene.export(file_type="glb",
                                                                                      include_normals=True))),
                          file_type="glb", process=False)
    ours = trimesh.load(tmp_path / "box.glb", process=False)
    [a], [b] = ours.geometry.values(), theirs.geometry.values()
    assert list(ours.geometry) == list(theirs.geometry) == ["box"]
    np.testing.assert_array_equal(a.vertices, b.vertices)
    np.testing.assert_array_equal(a.faces, b.faces)
    if color is not None:
        np.testing.assert_array_equal(a.visual.vertex_colors, b.visual.vertex_colors)
    ours_normals = np.asarray(a.vertex_normals)  # read from the file's NORMAL
    assert np.allclose(np.linalg.norm(ours_normals, axis=1), 1.0, atol=1e-6)
    assert (np.einsum("ij,ij->i", ours_normals, np.asarray(b.vertex_normals)) > 0.9).mean() > 0.99


def test_writing_a_mesh_as_stl_glb_or_3mf_needs_no_trimesh(tmp_path):
    """A catalogue's default formats: its processes do not pay trimesh's (and scipy's) import."""
    import subprocess
    import sys

    code = ("import sys; from SARWorkbench.core import Mesh; from SARWorkbench.io import write_mesh\n"
            "m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])\n"
            f"for ext in ('stl', 'glb', '3mf'): write_mesh(m, {str(tmp_path)!r} + '/t.' + ext, color=(9, 8, 7, 255))\n"
            "print('trimesh' in sys.modules, 'scipy' in sys.modules)")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.stdout.split() == ["False", "False"], run.stdout + run.stderr
    for ext in ("stl", "glb", "3mf"):
        assert trimesh.load(tmp_path / f"t.{ext}", force="mesh").is_watertight
