"""`sar export-runtime` and SARWorkbench.io.runtime: the GLB a configurator resizes at run time."""

import json
import struct
from pathlib import Path

import numpy as np
import pytest

from SARWorkbench import io
from SARWorkbench.cli import main
from SARWorkbench.core import analyze
from SARWorkbench.core import uv as core_uv
from SARWorkbench.io.errors import FileError
from SARWorkbench.io.glb import read_accessor, read_glb, write_glb
from SARWorkbench.io.runtime import (SAMPLE_ATTRIBUTE, UV_SHARE_ATTRIBUTES, build_recipe,
                                     export_runtime, sample_coordinates)

from . import shapes

CORPUS = Path(__file__).resolve().parent / "data" / "corpus"
COUCH = CORPUS / "couch2" / "couch2.obj"
CHAIR = CORPUS / "chair2" / "chair2.obj"


@pytest.fixture(scope="module")
def couch_glb(tmp_path_factory):
    out = tmp_path_factory.mktemp("export") / "couch2.glb"
    assert main(["export-runtime", str(COUCH), "-o", str(out), "--up", "y"]) == 0
    asset = io.load(COUCH)
    return out, asset, analyze(asset.mesh, groups=asset.part_masks(), up="y")


def test_recipe_is_what_the_issue_specifies(couch_glb):
    out, _, an = couch_glb
    tree, _ = read_glb(out.read_bytes())
    recipe = tree["scenes"][0]["extras"]["sar"]
    assert recipe["version"] == 2 and recipe["up"] == "y"
    assert set(recipe["axes"]) == {"x", "y", "z"}
    for axis in an.axes:
        entry = recipe["axes"][axis.name]
        assert entry["lo"] == axis.lo and entry["hi"] == axis.hi
        assert entry["min_extent"] == axis.min_extent
        # the runs that take a growth, as [lo, hi, share]; a shrink's own where they differ
        assert entry["slabs"] == [[s.lo, s.hi, s.ratio] for s in axis.active_slabs if s.ratio > 0]
        shrink = [[s.lo, s.hi, s.shrink_share] for s in axis.active_slabs if s.shrink_share > 0]
        assert entry.get("shrink", entry["slabs"]) == shrink
        assert ("deep" in entry) == (axis.deep_from is not None)
        assert len(entry["slabs"]) < axis.num_slabs or all(s.active for s in axis.slabs)
        assert "max_extent" not in entry  # no fold limit on the couch
    assert "frame" not in recipe and "sample" not in recipe
    assert recipe["uv"]["mode"] == "gradient"
    for i, axis in enumerate(an.axes):
        names = recipe["uv"]["attributes"][axis.name]
        assert names["grow"] == UV_SHARE_ATTRIBUTES[i]
        assert ("deep" in names) == (axis.deep_from is not None)


def test_nodes_are_baked_and_parts_kept(couch_glb):
    out, asset, _ = couch_glb
    tree, binary = read_glb(out.read_bytes())
    assert all(set(node) <= {"name", "mesh", "children", "extras"} for node in tree["nodes"])
    assert [n["name"] for n in tree["nodes"]] == [p.name for p in asset.parts]
    assert [m["name"] for m in tree["meshes"]] == [p.geometry for p in asset.parts]
    for node, part in zip(tree["nodes"], asset.parts):
        primitive = tree["meshes"][node["mesh"]]["primitives"][0]
        positions = read_accessor(tree, binary, primitive["attributes"]["POSITION"])
        np.testing.assert_array_equal(positions, asset.mesh.vertices[part.vertices].astype(np.float32))
    # materials and the texture image are there as in a plain GLB save of the same asset
    plain = out.with_name("plain.glb")
    io.save(asset, asset.mesh, plain)
    plain_tree, _ = read_glb(plain.read_bytes())
    for key in ("materials", "textures", "images", "samplers"):
        assert len(tree.get(key, [])) == len(plain_tree.get(key, [])), key
    assert tree["materials"] == plain_tree["materials"]


def test_uv_shares_per_textured_primitive(couch_glb):
    out, asset, an = couch_glb
    tree, binary = read_glb(out.read_bytes())
    recipe = tree["scenes"][0]["extras"]["sar"]
    an = analyze(asset.mesh, groups=asset.part_masks(), up="y")  # as the command analysed it
    shares = core_uv.uv_shares(asset.mesh, an)
    for node, part in zip(tree["nodes"], asset.parts):
        primitive = tree["meshes"][node["mesh"]]["primitives"][0]
        assert part.has_uv == ("TEXCOORD_0" in primitive["attributes"])
        ours = {name for name in primitive["attributes"] if name.startswith("_SAR_UVSHARE")}
        if not part.has_uv:
            assert not ours
            continue
        count = tree["accessors"][primitive["attributes"]["POSITION"]]["count"]
        for i, axis in enumerate("xyz"):
            for direction, name in recipe["uv"]["attributes"][axis].items():
                accessor = tree["accessors"][primitive["attributes"][name]]
                assert (accessor["type"], accessor["componentType"], accessor["count"]) == ("VEC2", 5126, count)
                stored = read_accessor(tree, binary, primitive["attributes"][name])
                k = core_uv.DIRECTIONS.index(direction)
                expected = shares[part.vertices, i, k, :] * [1.0, -1.0]  # glTF's v runs down
                np.testing.assert_allclose(stored, expected, rtol=1e-6, atol=1e-9)


def test_trimesh_reads_the_file_back(couch_glb):
    import trimesh

    out, asset, _ = couch_glb
    scene = trimesh.load_scene(str(out), process=False)
    assert sum(len(g.vertices) for g in scene.geometry.values()) == asset.mesh.num_vertices
    again = io.load(out)
    parts = {p.name: p for p in asset.parts}
    assert set(parts) == {p.name for p in again.parts}
    for part in again.parts:  # trimesh may list the nodes in another order
        rows = parts[part.name].vertices
        np.testing.assert_allclose(again.mesh.vertices[part.vertices], asset.mesh.vertices[rows], atol=1e-4)
        np.testing.assert_allclose(again.mesh.uvs[part.vertices], asset.mesh.uvs[rows], atol=1e-5)


def test_rigid_parts_carry_their_sample_coordinates(tmp_path):
    import trimesh

    # knobs side by side along a bar, touching: no clean run until they ride along rigidly
    bar = trimesh.creation.box(extents=(1000, 20, 20))
    knobs = [trimesh.creation.icosphere(subdivisions=1, radius=55).apply_translation((-450 + 100 * k, 0, 55))
             for k in range(10)]
    path = tmp_path / "knobs.stl"
    path.write_bytes(trimesh.util.concatenate([bar] + knobs).export(file_type="stl"))
    asset = io.load(path)
    an = analyze(asset.mesh)
    width = an.axes[0]
    assert width.strategy.startswith("rigid") and len(width.rigid_vertices)
    data, layout = export_runtime(asset, an)
    tree, binary = read_glb(data)
    recipe = tree["scenes"][0]["extras"]["sar"]
    assert recipe["sample"] == SAMPLE_ATTRIBUTE
    sample = sample_coordinates(an)
    assert np.isfinite(sample).all()
    # a rigid vertex is evaluated at its part's sample point, where w is what the engine uses
    np.testing.assert_array_equal(sample, an.sample_points())
    moving = width.rigid_vertices
    assert np.all(sample[moving, 0] == width.rigid_samples)
    for entry in layout:
        primitive = tree["meshes"][entry["mesh"]]["primitives"][0]
        stored = read_accessor(tree, binary, primitive["attributes"][SAMPLE_ATTRIBUTE])
        np.testing.assert_allclose(stored, sample[entry["vertices"]], rtol=1e-6)


def test_natural_frame_is_carried(tmp_path):
    import trimesh

    turned = shapes.rotated(shapes.rounded_box(800.0, 400.0, 600.0, 30.0, 0.5), 4.0)
    path = tmp_path / "turned.stl"
    path.write_bytes(trimesh.Trimesh(turned.vertices, turned.faces, process=False).export(file_type="stl"))
    out = tmp_path / "turned.glb"
    assert main(["export-runtime", str(path), "-o", str(out), "--frame", "natural"]) == 0
    recipe = read_glb(out.read_bytes())[0]["scenes"][0]["extras"]["sar"]
    frame = np.array(recipe["frame"])
    np.testing.assert_allclose(frame @ frame.T, np.eye(3), atol=1e-9)
    assert np.degrees(np.arccos((np.trace(frame) - 1) / 2)) == pytest.approx(4.0, abs=0.05)
    assert recipe["up"] == "z" and recipe["sample"] == SAMPLE_ATTRIBUTE


def test_fold_limits_and_axes_without_slabs(tmp_path):
    an = analyze(shapes.bench())
    recipe = build_recipe(an, up="z", unit="millimeters")
    assert recipe["unit"] == "millimeters"
    for axis in an.axes:
        entry = recipe["axes"][axis.name]
        assert ("max_extent" in entry) == bool(np.isfinite(axis.max_extent))
    json.dumps(recipe, allow_nan=False)  # JSON without inf or nan


def test_glb_container_round_trip_and_bad_files():
    tree = {"asset": {"version": "2.0"}, "buffers": [{"byteLength": 3}]}
    data = write_glb(tree, b"abc")
    assert len(data) % 4 == 0 and data[:4] == b"glTF"
    again, binary = read_glb(data)
    assert again == tree and binary == b"abc\0"
    with pytest.raises(FileError, match="does not start with a glTF header"):
        read_glb(b"glTF")
    with pytest.raises(FileError, match="does not start with a glTF header"):
        read_glb(b"x" * 40)
    with pytest.raises(FileError, match="version 1"):
        read_glb(struct.pack("<III", 0x46546C67, 1, 20) + b"\0" * 8)
    with pytest.raises(FileError, match=r"\(version 2, \d+ of \d+ bytes\)"):
        read_glb(data[:-4])


def test_cli_json_and_usage_errors(couch_glb, tmp_path, capsys):
    out = tmp_path / "couch.glb"
    assert main(["export-runtime", str(COUCH), "-o", str(out), "--up", "y", "--json",
                 "--epsilon", "0.03", "--short-run", "0"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["sizes"] == {"width": "x", "height": "y", "depth": "z"}
    assert report["num_parts"] == 2 and report["num_textured_parts"] == 2
    couch = io.load(COUCH)
    an = analyze(couch.mesh, groups=couch.part_masks(), epsilon=0.03, short_run=0.0)
    assert report["recipe"]["axes"]["x"]["min_extent"] == an.axes[0].min_extent

    assert main(["export-runtime", str(COUCH), "-o", str(tmp_path / "off.glb"), "--uv", "off", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["num_textured_parts"] == 2 and report["num_parts_with_uv_shares"] == 0
    assert "uv" not in report["recipe"]
    tree, _ = read_glb((tmp_path / "off.glb").read_bytes())
    assert all(not any(a.startswith("_SAR_UVSHARE") for a in p["attributes"])
               for m in tree["meshes"] for p in m["primitives"])

    assert main(["export-runtime", str(COUCH), "-o", str(tmp_path / "couch.obj")]) == 2
    assert "name the output *.glb" in capsys.readouterr().err
    assert main(["export-runtime", str(tmp_path / "missing.obj"), "-o", str(out)]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["export-runtime", str(COUCH), "-o", str(tmp_path / "nowhere" / "x.glb")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["export-runtime", str(out), "-o", str(out)]) == 2
    assert "refusing to overwrite the input" in capsys.readouterr().err
    assert main(["export-runtime", str(COUCH), "-o", str(out), "--epsilon", "2"]) == 2
    assert "epsilon must be between" in capsys.readouterr().err


def test_step_input_has_one_part_and_its_unit(tmp_path):
    import cadquery as cq

    source = tmp_path / "box.step"
    cq.exporters.export(cq.Workplane().box(800, 400, 600).edges().fillet(20), str(source))
    out = tmp_path / "box.glb"
    assert main(["export-runtime", str(source), "-o", str(out)]) == 0
    tree, _ = read_glb(out.read_bytes())
    recipe = tree["scenes"][0]["extras"]["sar"]
    assert recipe["unit"] == "millimeters" and recipe["up"] == "z"
    assert len(tree["meshes"]) == 1
    assert recipe["axes"]["x"]["hi"] - recipe["axes"]["x"]["lo"] == pytest.approx(800, rel=1e-6)


def test_unit_of_a_file_that_states_none_goes_into_the_recipe(tmp_path, capsys):
    out = tmp_path / "couch.glb"
    assert main(["export-runtime", str(COUCH), "-o", str(out), "--up", "y", "--unit", "cm"]) == 0
    assert "warning" not in capsys.readouterr().err
    assert read_glb(out.read_bytes())[0]["scenes"][0]["extras"]["sar"]["unit"] == "cm"
    # without --unit the recipe states none, and the command says so
    assert main(["export-runtime", str(COUCH), "-o", str(out), "--up", "y"]) == 0
    assert "the file states no unit, so neither does the recipe (give --unit)" in capsys.readouterr().err
    assert "unit" not in read_glb(out.read_bytes())[0]["scenes"][0]["extras"]["sar"]
    # a file that states its unit keeps it; another --unit is refused
    glb = tmp_path / "plain.glb"
    assert main(["resize", str(COUCH), "-o", str(glb), "--up", "y", "--unit", "cm", "--width", "300"]) == 0
    capsys.readouterr()
    assert main(["export-runtime", str(glb), "-o", str(tmp_path / "again.glb"), "--unit", "cm"]) == 2
    assert "plain.glb states its unit (m); --unit cm is for files that state none" in capsys.readouterr().err


def test_obj_materials_are_dielectric_in_every_glb_written(couch_glb, tmp_path):
    # glTF's default metallic factor is 1: without one, viewers draw OBJ furniture as metal
    out, _, _ = couch_glb
    assert main(["resize", str(COUCH), "-o", str(tmp_path / "plain.glb"), "--up", "y", "--width", "300"]) == 0
    for path in (out, tmp_path / "plain.glb"):
        materials = read_glb(path.read_bytes())[0]["materials"]
        assert [m["name"] for m in materials] == ["alu", "dark_fabric"]  # the MTL's names kept
        assert all(m["pbrMetallicRoughness"]["metallicFactor"] == 0.0 for m in materials)
