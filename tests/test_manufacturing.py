"""What we write is what other tools read: every family and every resized output through the
independent readers (trimesh's default load, FreeCAD's Mesh and Part.read, lib3mf in strict
mode, the Khronos glTF validator), physical size and up axis across formats, OBJ indices for
mixed parts, and the cut list of a resized cabinet."""

import functools
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

cq = pytest.importorskip("cadquery")

from pipeline.build import build, export, tessellate  # noqa: E402
from pipeline.catalogue import run_catalogue  # noqa: E402
from pipeline.families import FAMILIES  # noqa: E402
from SARWorkbench import io  # noqa: E402
from SARWorkbench.core import analyze, resize  # noqa: E402
from SARWorkbench.ops.cutlist import read_cutlist  # noqa: E402

from .freecad_scripts.support import require_freecad, require_program  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
COUCH = ROOT / "tests" / "data" / "corpus" / "couch2" / "couch2.obj"
MESH_OUTPUTS = ("stl", "obj", "3mf", "glb")


# ------------------------------------------------------------------ the independent readers

def trimesh_verdict(path):
    """trimesh's default load (process=True: vertices merged), all geometry in one mesh."""
    loaded = trimesh.load(str(path))
    mesh = loaded.to_mesh() if isinstance(loaded, trimesh.Scene) else loaded
    return {"is_watertight": bool(mesh.is_watertight), "winding": bool(mesh.is_winding_consistent),
            "degenerate": int((~mesh.nondegenerate_faces()).sum()), "extents": mesh.extents}


def freecad_verdict(path):
    """FreeCAD's Mesh (0.20.2 reads STL, OBJ, PLY, OFF; not 3MF or GLB)."""
    require_freecad()
    import Mesh as FreeCADMesh

    mesh = FreeCADMesh.Mesh(str(path))
    return {"isSolid": bool(mesh.isSolid()), "hasNonManifolds": bool(mesh.hasNonManifolds()),
            "facets": int(mesh.CountFacets)}


def lib3mf_strict(path):
    """lib3mf, the 3MF Consortium's reader, in strict mode: raises what it refuses."""
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    reader = model.QueryReader("3mf")
    reader.SetStrictModeActive(True)
    reader.ReadFromFile(str(path))
    objects = []
    iterator = model.GetMeshObjects()
    while iterator.MoveNext():
        mesh = iterator.GetCurrentMeshObject()
        points = np.array([list(p.Coordinates) for p in mesh.GetVertices()])
        resource, index, has = mesh.GetObjectLevelProperty()
        color = None
        if has:
            c = model.GetBaseMaterialGroupByID(resource).GetDisplayColor(index)
            color = (c.Red, c.Green, c.Blue, c.Alpha)
        objects.append({"name": mesh.GetName(), "points": points, "color": color,
                        "triangles": mesh.GetTriangleCount(),
                        "manifold": bool(mesh.IsManifoldAndOriented())})
    return {"unit": model.GetUnit(), "MilliMeter": lib3mf.ModelUnit.MilliMeter,
            "warnings": reader.GetWarningCount(), "objects": objects}


def gltf_validator(paths):
    """The Khronos glTF validator (web/node_modules) on GLBs: the errors and warnings of each."""
    node = require_program("node")
    if not (ROOT / "web" / "node_modules" / "gltf-validator").is_dir():
        pytest.fail("gltf-validator is missing from web/node_modules (make setup installs it)")
    script = """
const validator = (await import('gltf-validator')).default;
const fs = await import('node:fs');
const out = {};
for (const path of JSON.parse(process.argv[1])) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(path)), { maxIssues: 20 });
  out[path] = { errors: report.issues.numErrors, warnings: report.issues.numWarnings,
                messages: report.issues.messages.filter((m) => m.severity <= 1).slice(0, 3),
                vertices: report.info ? report.info.totalVertexCount : 0,
                generator: report.info ? report.info.generator : null };
}
console.log(JSON.stringify(out));
"""
    run = subprocess.run([node, "--input-type=module", "-e", script, json.dumps([str(p) for p in paths])],
                         cwd=ROOT / "web", capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    return json.loads(run.stdout)


# ------------------------------------------------------------------ every family, every reader

@functools.lru_cache(maxsize=None)
def family_mesh(name):
    return tessellate(build(name))


def resized_family(name):
    """The family's default build widened by 10% of its width range (every family can)."""
    family = FAMILIES[name]
    mesh = family_mesh(name)
    width = family.parameter("width")
    target = min(width.default + 0.1 * (width.max - width.min), width.max)
    return resize(mesh, analyze(mesh), (target, None, None))


@pytest.fixture(scope="module")
def family_files(tmp_path_factory):
    """Each family, as built and resized, written in every mesh format through io."""
    folder = tmp_path_factory.mktemp("families")
    files = {}
    for name in FAMILIES:
        for which, mesh in (("built", family_mesh(name)), ("resized", resized_family(name))):
            for ext in MESH_OUTPUTS:
                path = folder / f"{name}-{which}.{ext}"
                io.write_mesh(mesh, path)
                files[name, which, ext] = (path, mesh)
    return files


@pytest.mark.slow
def test_trimesh_default_load_finds_every_family_watertight(family_files):
    for (name, which, ext), (path, mesh) in family_files.items():
        verdict = trimesh_verdict(path)
        assert verdict["is_watertight"] and verdict["winding"], (name, which, ext)
        assert verdict["degenerate"] == 0, (name, which, ext)
        # the physical size: mm, or metres (y up) for glTF
        expected = np.ptp(mesh.vertices, axis=0)
        if ext == "glb":
            expected = expected[[0, 2, 1]] / 1000.0
        np.testing.assert_allclose(verdict["extents"], expected, rtol=1e-6, atol=1e-6)


@pytest.mark.freecad
def test_freecad_mesh_finds_every_family_solid(family_files):
    for (name, which, ext), (path, mesh) in family_files.items():
        if ext not in ("stl", "obj"):
            continue
        verdict = freecad_verdict(path)
        assert verdict["isSolid"] and not verdict["hasNonManifolds"], (name, which, ext, verdict)
        assert verdict["facets"] == mesh.num_faces


def test_lib3mf_strict_reads_every_family(family_files):
    for (name, which, ext), (path, mesh) in family_files.items():
        if ext != "3mf":
            continue
        model = lib3mf_strict(path)  # raises on anything strict mode refuses
        assert model["unit"] == model["MilliMeter"] and model["warnings"] == 0
        [obj] = model["objects"]
        assert obj["manifold"] and obj["name"] == path.stem
        # vertices shared: one per position, as the tessellation has them
        assert len(obj["points"]) == len(np.unique(mesh.vertices, axis=0))
        assert obj["triangles"] == mesh.num_faces


def test_khronos_validator_passes_every_family_glb(family_files):
    paths = [path for (_, _, ext), (path, _) in family_files.items() if ext == "glb"]
    reports = gltf_validator(paths)
    for path in paths:
        report = reports[str(path)]
        assert report["errors"] == 0 and report["warnings"] == 0, (path.name, report["messages"])
        assert report["vertices"] > 0 and report["generator"].startswith("SARWorkbench")


def test_check_is_as_strict_as_trimesh_and_freecad(tmp_path):
    """A closed box plus a triangle with a repeated corner: manifold3d accepts it, the others
    do not, and sar check says so."""
    box = trimesh.creation.box(extents=(10, 20, 30))
    faces = np.vstack([box.faces, [box.faces[0][0], box.faces[0][1], box.faces[0][1]]])
    path = tmp_path / "fin.stl"
    trimesh.Trimesh(box.vertices, faces, process=False).export(path)
    assert not trimesh_verdict(path)["is_watertight"]
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "check", str(path), "--json"],
                         capture_output=True, encoding="utf-8", timeout=120)
    report = json.loads(run.stdout)
    assert report["manifold3d"] == "NoError" and not report["is_watertight"]
    assert report["status"] == "DegenerateTriangles"
    assert not report["readers"]["trimesh"]["is_watertight"] and report["readers"]["freecad"]["hasNonManifolds"]
    assert any("trimesh" in note for note in report["notes"])


# ------------------------------------------------------------------ size and up axis across formats

def physical(path, unit="mm", up="z"):
    """Extents in mm along width, depth, height of a file read by trimesh, by what its format
    states (3MF's unit attribute, glTF's metres and Y up) or what we say it is."""
    loaded = trimesh.load(str(path))
    mesh = loaded.to_mesh() if isinstance(loaded, trimesh.Scene) else loaded
    extents = np.array(mesh.extents, dtype=float)
    kind = path.suffix.lower().lstrip(".")
    if kind == "glb":
        unit, up = "m", "y"
    if kind == "3mf":
        stated = (loaded.units if isinstance(loaded, trimesh.Scene) else None) or "millimeter"
        assert stated.startswith("millimeter"), stated
        unit, up = "mm", "z"
    scale = {"mm": 1.0, "cm": 10.0, "m": 1000.0}[unit]
    width, a, b = extents * scale
    return np.array([width, b, a]) if up == "y" else np.array([width, a, b])


@pytest.fixture(scope="module")
def sources(tmp_path_factory):
    """One model in every input format, with its unit, up axis and true size (mm, w/d/h)."""
    folder = tmp_path_factory.mktemp("sources")
    solid = build("stool")
    export(solid, folder / "stool.step")
    mesh = family_mesh("stool")
    io.write_mesh(mesh, folder / "stool.stl")
    io.write_mesh(mesh, folder / "stool.3mf")
    io.write_mesh(mesh, folder / "stool.glb")       # metres, y up
    shutil.copytree(COUCH.parent, folder / "couch")  # the corpus' couch: cm, y up
    couch = trimesh.load(str(COUCH))
    w, h, d = np.array(couch.extents) * 10.0
    # path, its numbers' unit and up axis, what the command line says (--unit, --up), true size
    return {
        "step": (folder / "stool.step", "mm", "z", [], (400, 400, 450)),
        "stl": (folder / "stool.stl", "mm", "z", [], (400, 400, 450)),
        "3mf": (folder / "stool.3mf", "mm", "z", [], (400, 400, 450)),
        # a GLB states metres and Y up; --unit mm: the sizes typed are in mm
        "glb": (folder / "stool.glb", "m", "y", ["--unit", "mm"], (400, 400, 450)),
        "obj": (folder / "couch" / "couch2.obj", "cm", "y", ["--unit", "cm", "--up", "y"], (w, d, h)),
    }


OUTPUTS = ("stl", "obj", "3mf", "glb", "ply", "off")


@pytest.mark.parametrize("source", ["step", "stl", "3mf", "glb", "obj"])
def test_physical_size_and_up_axis_across_every_pair_of_formats(sources, tmp_path, source):
    path, unit, up, flags, size = sources[source]
    typed_unit = flags[flags.index("--unit") + 1] if "--unit" in flags else unit
    for out in OUTPUTS:
        target = tmp_path / f"from-{source}.{out}"
        width = size[0] * 1.25 / {"mm": 1.0, "cm": 10.0, "m": 1000.0}[typed_unit]
        command = [sys.executable, "-m", "SARWorkbench", "resize", str(path), "-o", str(target),
                   "--width", str(width), *flags]
        run = subprocess.run(command, capture_output=True, encoding="utf-8", timeout=300)
        assert run.returncode == 0, (source, out, run.stderr)
        # formats that state nothing hold the input's numbers and frame, but a metre input's
        # are millimetres (what every tool reads an STL in), and the command says so
        unitless = out not in ("3mf", "glb")
        if unitless and unit == "m":
            assert f"written in mm (the input is in m; {out.upper()} states no unit)" in run.stdout, run.stdout
        got = physical(target, unit="mm" if unitless and unit == "m" else unit, up=up)
        np.testing.assert_allclose(got, (size[0] * 1.25, size[1], size[2]), rtol=1e-5,
                                   err_msg=f"{source} -> {out}")


def test_cm_obj_to_3mf_is_ten_times_the_numbers_and_z_up(tmp_path):
    target = tmp_path / "couch.3mf"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(COUCH), "-o", str(target),
                          "--up", "y", "--unit", "cm", "--width", "300"], capture_output=True, encoding="utf-8")
    assert run.returncode == 0, run.stderr
    source = trimesh.load(str(COUCH)).extents
    model = lib3mf_strict(target)
    points = np.vstack([o["points"] for o in model["objects"]])
    np.testing.assert_allclose(np.ptp(points, axis=0), (3000, source[2] * 10, source[1] * 10), rtol=1e-5)
    assert model["unit"] == model["MilliMeter"]
    # object names and colours kept from the OBJ's groups and materials (the MTL's Kd)
    names = {o["name"] for o in model["objects"]}
    assert names == {p.name for p in io.load(COUCH).parts}
    diffuse = couch_diffuse()
    for obj in model["objects"]:
        material = next(m for m in diffuse if obj["name"].startswith(m) or m.startswith(obj["name"]))
        assert obj["color"][:3] == tuple(round(255 * c) for c in diffuse[material]), obj["name"]


def couch_diffuse():
    """The couch's MTL: material name -> Kd (r, g, b in 0..1)."""
    out, name = {}, None
    for line in COUCH.with_suffix(".mtl").read_text(encoding="utf-8").splitlines():
        words = line.split()
        if words[:1] == ["newmtl"]:
            name = words[1]
        elif words[:1] == ["Kd"]:
            out[name] = tuple(float(w) for w in words[1:4])
    return out


def glb_json(path):
    """A GLB's JSON chunk."""
    data = path.read_bytes()
    length = int.from_bytes(data[12:16], "little")
    return json.loads(data[20:20 + length])


def test_y_up_cm_obj_to_glb_is_metres_y_up_and_passes_the_khronos_validator(tmp_path):
    """The couch (cm, y up) widened to 300 cm as GLB: glTF's metres, still y up (the spec's),
    node names and colours from the OBJ's groups and materials, no validator error or warning."""
    target = tmp_path / "couch.glb"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(COUCH), "-o", str(target),
                          "--up", "y", "--unit", "cm", "--width", "300"], capture_output=True, encoding="utf-8",
                         timeout=300)
    assert run.returncode == 0, run.stderr
    assert "written in m with y up" in run.stdout
    report = gltf_validator([target])[str(target)]
    assert report["errors"] == 0 and report["warnings"] == 0, report["messages"]
    assert report["generator"].startswith("SARWorkbench")
    source = trimesh.load(str(COUCH)).extents  # cm: width, height (y), depth
    np.testing.assert_allclose(trimesh.load(str(target)).extents, (3.0, source[1] / 100, source[2] / 100),
                               rtol=1e-5)
    gltf = glb_json(target)
    assert sorted(n["name"] for n in gltf["nodes"] if "mesh" in n) == sorted(p.name for p in io.load(COUCH).parts)
    diffuse = couch_diffuse()
    colours = {m["name"]: m["pbrMetallicRoughness"]["baseColorFactor"][:3] for m in gltf["materials"]}
    assert colours.keys() == diffuse.keys()
    for name, colour in colours.items():
        np.testing.assert_allclose(colour, diffuse[name], atol=1 / 255)


def test_y_up_cm_obj_to_step_is_refused_in_one_line(tmp_path):
    """STEP holds exact solids: a mesh input is refused (exit 2, one line), nothing written."""
    target = tmp_path / "couch.step"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(COUCH), "-o", str(target),
                          "--up", "y", "--unit", "cm", "--width", "300"], capture_output=True, encoding="utf-8",
                         timeout=300)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert run.stderr.strip().count("\n") == 0 and "STEP output needs a STEP input" in run.stderr
    assert list(tmp_path.iterdir()) == []


def test_z_up_step_to_glb_has_the_height_on_y(sources, tmp_path):
    path = sources["step"][0]
    target = tmp_path / "stool.glb"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(path), "-o", str(target),
                          "--height", "600"], capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr
    extents = trimesh.load(str(target)).extents
    np.testing.assert_allclose(extents, (0.4, 0.6, 0.4), rtol=1e-4)  # metres; height on y
    report = gltf_validator([target])[str(target)]
    assert report["errors"] == 0 and report["warnings"] == 0, report["messages"]


@pytest.mark.freecad
def test_z_up_step_to_step_is_read_by_freecad_at_its_size_z_up(sources, tmp_path):
    """STEP in, STEP out: mm and z up both sides; FreeCAD's Part.read finds a valid solid of the
    size asked, the height still on z."""
    require_freecad()
    import Part

    path = sources["step"][0]
    target = tmp_path / "stool.step"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(path), "-o", str(target),
                          "--height", "600", "--width", "500"], capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr
    shape = Part.read(str(target))
    assert shape.isValid() and len(shape.Solids) >= 1
    # extents from a fine tessellation's points, which lie on the solid (BoundBox pads curved
    # faces; optimalBoundingBox ends the process on FreeCAD 0.20.2)
    points = np.array([tuple(p) for p in shape.tessellate(0.005)[0]])
    np.testing.assert_allclose(np.ptp(points, axis=0), (500.0, 400.0, 600.0), atol=0.01)


def test_round_trips_in_one_format_convert_nothing(tmp_path):
    for ext in ("glb", "3mf", "obj"):
        source = tmp_path / f"a.{ext}"
        io.write_mesh(family_mesh("stool"), source)
        first = io.load(source)
        target = tmp_path / f"b.{ext}"
        written = io.save(first, first.mesh, target)
        assert np.array_equal(written["matrix"], np.eye(4)), ext
        # lib3mf keeps positions as float32 (3MF's own precision): a micrometre on 450 mm
        atol = 1e-5 if ext == "3mf" else 1e-9
        np.testing.assert_allclose(io.load(target).mesh.vertices, first.mesh.vertices, rtol=0, atol=atol)


# ------------------------------------------------------------------ OBJ with mixed parts

def test_obj_indices_are_right_for_plain_and_textured_parts_mixed(tmp_path):
    from PIL import Image

    scene = trimesh.Scene()
    image = Image.new("RGB", (8, 8), (200, 30, 30))
    for k in range(4):  # plain, textured, plain, textured
        box = trimesh.creation.box(extents=(10, 10, 10))
        box.apply_translation((20 * k, 0, 0))
        if k % 2:
            uv = np.random.default_rng(k).random((len(box.vertices), 2))
            box.visual = trimesh.visual.TextureVisuals(
                uv=uv, material=trimesh.visual.material.SimpleMaterial(name=f"tex{k}", image=image))
        scene.add_geometry(box, geom_name=f"part{k}", node_name=f"part{k}")
    source = tmp_path / "mixed.glb"
    source.write_bytes(scene.export(file_type="glb"))
    asset = io.load(source)
    target = tmp_path / "mixed.obj"
    io.save(asset, asset.mesh, target, up="y")  # a GLB's frame: OBJ keeps it
    text = target.read_text(encoding="utf-8")
    num_vt = sum(line.startswith("vt ") for line in text.splitlines())
    highest = max(int(corner.split("/")[1]) for line in text.splitlines() if line.startswith("f ")
                  for corner in line.split()[1:] if "/" in corner)
    assert highest == num_vt  # no face points past the written vt lines
    back = trimesh.load(str(target), process=False, split_objects=True)
    # trimesh names a split object "object_material": the object names are kept
    by_name = {name.split("_")[0]: geometry for name, geometry in back.geometry.items()}
    assert sorted(by_name) == ["part0", "part1", "part2", "part3"] == sorted(back.geometry and by_name)
    for part in asset.parts:
        geometry = by_name[part.name]
        # a GLB states metres; its OBJ (which states no unit) is written in mm
        np.testing.assert_allclose(geometry.vertices, asset.mesh.vertices[part.vertices] * 1000.0, atol=1e-6)
        if part.has_uv:
            np.testing.assert_allclose(geometry.visual.uv, asset.mesh.uvs[part.vertices], atol=1e-9)
    # the mixed OBJ read and written again keeps every part's texture coordinates
    again = io.load(target)
    # (the reader groups an OBJ's faces by material, as trimesh does: four parts, two textured)
    assert len(again.parts) == 4 and sum(p.has_uv for p in again.parts) == 2
    second = tmp_path / "again.obj"
    io.save(again, again.mesh, second)
    lines = second.read_text(encoding="utf-8").splitlines()
    assert sum(line.startswith("vt ") for line in lines) == num_vt > 0


# ------------------------------------------------------------------ parts and cut lists

def test_cut_list_of_a_cabinet_resized_to_three_widths(tmp_path):
    sets = {"narrow": {"width": 700}, "standard": {}, "wide": {"width": 1600}}
    manifest = run_catalogue("cabinet", sets, tmp_path / "out", formats="stl,3mf", parts=True,
                             thumbnails=False, truth=False)
    base = FAMILIES["cabinet"].defaults
    lists = {}
    for v in manifest["variants"]:
        assert v["status"] == "ok" and v["cutlist"] == f"{v['name']}/parts/cutlist.csv"
        text = (tmp_path / "out" / v["cutlist"]).read_text(encoding="utf-8")
        assert text.startswith("section,name,label,material,quantity,length_mm,width_mm,thickness_mm,grain,")
        lists[v["name"]] = {row["name"]: row for row in read_cutlist(text)}
        # boards first, then hardware, in their own sections
        sections = [row["section"] for row in read_cutlist(text)]
        assert sections == sorted(sections, key=("board", "hardware").index) and sections[-1] == "hardware"
    standard = lists["standard"]
    for name, width in (("narrow", 700), ("standard", base["width"]), ("wide", 1600)):
        rows = lists[name]
        stretch = width - base["width"]
        quantities = {n: r["quantity"] for n, r in rows.items()}
        assert quantities == {"side": 2, "top": 1, "bottom / shelf": 1 + base["shelves"], "back": 1,
                              "door": 2, "foot": 4}, name
        for board in ("side", "top", "bottom / shelf", "back", "door"):
            assert rows[board]["is_board"] and rows[board]["section"] == "board", (name, board)
            # every board keeps its thickness
            assert rows[board]["dimensions_mm"][2] == standard[board]["dimensions_mm"][2]
        # measured on the exact solids: a round foot is its 40 mm, not its tessellation's 39.98
        assert rows["foot"]["dimensions_mm"] == pytest.approx((40.0, 40.0, 40.0), abs=1e-6)
        assert not rows["foot"]["is_board"] and rows["foot"]["section"] == "hardware"
        assert rows["side"]["dimensions_mm"] == standard["side"]["dimensions_mm"]
        # the length runs along the grain: across the top, the bottom and the shelves, which grow
        # by exactly the stretch; up each door, which keeps its height however wide it gets
        for board in ("top", "bottom / shelf"):
            assert rows[board]["dimensions_mm"][0] == pytest.approx(standard[board]["dimensions_mm"][0] + stretch,
                                                                    abs=0.01), (name, board)
        assert rows["door"]["dimensions_mm"][0] == standard["door"]["dimensions_mm"][0]
        assert rows["door"]["dimensions_mm"][1] == pytest.approx(standard["door"]["dimensions_mm"][1] + stretch / 2,
                                                                 abs=0.01)
        # the hardboard back has no grain: it may turn on the sheet, and its length is its longest edge
        assert rows["back"]["grain"] == "none" and rows["back"]["can_rotate"]
        assert rows["back"]["dimensions_mm"][0] >= rows["back"]["dimensions_mm"][1]
        assert rows["door"]["grain"] == "length" and not rows["door"]["can_rotate"]
        assert rows["door"]["label"] == "door L / door R" and rows["side"]["label"] == "side L / side R"
        # banding from the family: a door all round, the top's front and ends, a side's front
        assert rows["door"]["banding"] == ("L1", "L2", "W1", "W2")
        assert rows["top"]["banding"] == ("L1", "W1", "W2") and rows["side"]["banding"] == ("L1",)
        assert rows["back"]["banding"] == ()
        assert rows["top"]["material"] == "oak veneered board" and rows["back"]["material"] == "hardboard"
    # a door wider than it is high still has its length up the grain
    assert lists["wide"]["door"]["dimensions_mm"][1] > lists["wide"]["door"]["dimensions_mm"][0]
    # the part files are what lib3mf reads in strict mode, in mm; the cut list agrees with them
    model = lib3mf_strict(tmp_path / "out" / "wide" / "parts" / "top.3mf")
    assert model["objects"][0]["name"] == "top" and model["objects"][0]["manifold"]
    assert np.ptp(model["objects"][0]["points"], axis=0)[0] == pytest.approx(lists["wide"]["top"]["dimensions_mm"][0])


@pytest.mark.parametrize("family", ["bookcase", "sideboard"])
def test_a_fused_family_lists_one_row_per_board(tmp_path, family):
    """A fused family is one solid, its cut list the boards a workshop cuts for it."""
    defaults = FAMILIES[family].defaults
    wider = defaults["width"] + 200
    manifest = run_catalogue(family, {"base": {}, "wider": {"width": wider}}, tmp_path / "out", formats="stl",
                             parts=True, thumbnails=False, truth=False)
    lists = {}
    for v in manifest["variants"]:
        assert v["status"] == "ok", v
        lists[v["name"]] = {r["name"]: r for r in read_cutlist((tmp_path / "out" / v["cutlist"]).read_text("utf-8"))}
        assert v["num_parts"] == sum(r["quantity"] for r in lists[v["name"]].values()) > 5
    base, wide = lists["base"], lists["wider"]
    assert set(base) == set(wide) and {"side", "top", "back"} <= set(base)
    assert base["side"]["quantity"] == 2 and base["side"]["dimensions_mm"] == wide["side"]["dimensions_mm"]
    # the top is the full width, along its grain, and grows by the change
    assert base["top"]["dimensions_mm"][0] == pytest.approx(defaults["width"], abs=1e-6)
    assert wide["top"]["dimensions_mm"][0] == pytest.approx(wider, abs=1e-6)
    if family == "bookcase":
        assert base["bottom / shelf"]["quantity"] == 1 + defaults["shelves"]
        assert base["foot"]["section"] == "hardware" and base["foot"]["quantity"] == 4
    else:
        assert base["door"]["quantity"] == defaults["doors"] and base["knob"]["section"] == "hardware"
        assert wide["door"]["dimensions_mm"][0] == base["door"]["dimensions_mm"][0]  # up the grain
        assert wide["door"]["dimensions_mm"][1] == pytest.approx(base["door"]["dimensions_mm"][1] + 200 / defaults["doors"],
                                                                 abs=0.01)  # the CSV's 0.01 mm


@pytest.mark.freecad
def test_sar_parts_of_a_step_cabinet_are_exact_named_solids(tmp_path):
    require_freecad()
    import Part

    step = tmp_path / "cabinet.step"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "generate", "cabinet", "-o", str(step)],
                         capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr
    out = tmp_path / "parts"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "parts", str(step), "--width", "1200",
                          "-o", str(out), "--json"], capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    rows = {r["name"]: r for r in report["parts"]}
    assert rows["top"]["dimensions_mm"] == pytest.approx([1200, 450, 18], abs=1e-6)
    assert rows["door"]["quantity"] == 2 and rows["door"]["dimensions_mm"][1] == pytest.approx(575.5, abs=1e-6)
    assert rows["door"]["label"] == "door L / door R"  # the product names, without counters
    assert rows["foot"]["dimensions_mm"] == pytest.approx([40, 40, 40], abs=1e-6)  # the exact solid's
    for row in report["parts"]:
        for name in row["files"]:
            shape = Part.read(str(out / name))   # FreeCAD reads each part as one valid solid
            assert shape.isValid() and len(shape.Solids) == 1, name
            assert shape.Volume == pytest.approx(row["volume_mm3"], rel=1e-6)
    assert (out / "cutlist.csv").read_text(encoding="utf-8").startswith("section,name,label,material,quantity,length_mm")


# ------------------------------------------------------------------ docs/manufacturing.md

@pytest.mark.slow
@pytest.mark.freecad  # the STEP parts come from the exact B-rep resize (FreeCAD's Part)
def test_the_manufacturing_page_runs_and_shows_what_it_makes(tmp_path):
    import re

    page = (ROOT / "docs" / "manufacturing.md").read_text(encoding="utf-8")
    [shell] = re.findall(r"^```sh\n(.*?)^```$", page, flags=re.M | re.S)
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
               PYTHONPATH=str(ROOT))
    run = subprocess.run(["bash", "-ec", shell], cwd=tmp_path, env=env, capture_output=True, encoding="utf-8",
                         timeout=600)
    assert run.returncode == 0 and "Traceback" not in run.stderr, run.stderr
    [shown] = re.findall(r"^```\n(section,name,label.*?)^```$", page, flags=re.M | re.S)
    made = (tmp_path / "out" / "manufacturing" / "cabinets" / "1200" / "parts" / "cutlist.csv").read_text("utf-8")
    assert made == shown
    # the optimisers' imports and the part sheet, as the page shows them
    parts = tmp_path / "out" / "manufacturing" / "cabinet-1200"
    for header, name in (("Length,Width,Qty", "cutlist-cutlistoptimizer.csv"), ("Name,Count,", "cutlist-opencutlist.csv")):
        [shown] = re.findall(rf"^```\n({header}.*?)^```$", page, flags=re.M | re.S)
        assert (parts / name).read_text("utf-8") == shown
    sheet = tmp_path / "out" / "manufacturing" / "cabinets" / "1200" / "parts" / "sheet.svg"
    assert sheet.read_text("utf-8") == (ROOT / "docs" / "images" / "cabinet-part-sheet.svg").read_text("utf-8")
    assert len(list((parts / "flat").glob("*.step"))) == 12
    assert (tmp_path / "out" / "manufacturing" / "sheet" / "sheet.png").stat().st_size > 10_000
    assert len(list((tmp_path / "out" / "manufacturing" / "cabinet-1200").glob("*.step"))) == 12
    manifest = json.loads((tmp_path / "out" / "manufacturing" / "cabinets" / "manifest.json").read_text("utf-8"))
    assert [v["cutlist"] for v in manifest["variants"]] == [f"{n}/parts/cutlist.csv" for n in ("600", "900", "1200")]
    [python] = re.findall(r"^```python\n(.*?)^```$", page, flags=re.M | re.S)
    run = subprocess.run([sys.executable, "-c", python], cwd=tmp_path, env=env, capture_output=True, encoding="utf-8",
                         timeout=300)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "out" / "manufacturing" / "py" / "cutlist.csv").is_file()


# ------------------------------------------------------------------ touching parts and a union

@pytest.mark.slow
def test_check_reports_touching_parts_and_its_union_survives_openscads_cgal(tmp_path):
    """12 boards that meet face to face: OpenSCAD's CGAL union drops them all; the union
    ``sar check --union`` writes is one watertight solid that CGAL keeps whole."""
    openscad = require_program("openscad")
    parts = tmp_path / "cabinet-parts.stl"
    io.write_mesh(family_mesh("cabinet"), parts)
    joined = tmp_path / "cabinet-joined.stl"
    sar = [sys.executable, "-m", "SARWorkbench", "check"]
    run = subprocess.run([*sar, str(parts), "--json", "--union", str(joined)], capture_output=True,
                         encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    contacts = report["contacts"]
    assert report["num_parts"] == contacts["num_shells"] == 12 and contacts["valid"]
    # every board touches another (the feet touch the bottom), none overlaps
    assert len(contacts["touching"]) >= 11 and contacts["overlapping"] == []
    touched = {k for pair in contacts["touching"] for k in pair}
    assert touched == set(range(12))
    assert report["union"]["num_parts"] == 1 and report["union"]["is_watertight"]
    assert report["union"]["volume"] == pytest.approx(report["volume"], rel=1e-6)
    text = subprocess.run([*sar, str(parts)], capture_output=True, encoding="utf-8", timeout=300).stdout
    assert "pair(s) of parts touch, 0 overlap" in text and "--union OUT joins them" in text

    def cgal_union(path):
        scad = tmp_path / f"{path.stem}.scad"
        scad.write_text(f'union() {{ import("{path.name}"); translate([-50, -50, -50]) cube([40, 40, 40]); }}\n')
        out = tmp_path / f"{path.stem}-cgal.stl"
        done = subprocess.run([openscad, "-o", str(out), str(scad)], cwd=tmp_path, capture_output=True,
                              encoding="utf-8", timeout=600)
        assert done.returncode == 0, done.stderr[-2000:]
        return trimesh.load(str(out)).volume

    cube = 40.0 ** 3
    assert cgal_union(parts) == pytest.approx(cube, rel=1e-6)  # CGAL lost the touching boards
    assert cgal_union(joined) == pytest.approx(report["volume"] + cube, rel=1e-5)


def test_union_of_an_open_part_is_refused_in_one_line(tmp_path):
    box = trimesh.creation.box(extents=(10, 10, 10))
    open_box = trimesh.Trimesh(box.vertices, box.faces[:-1], process=False)
    path = tmp_path / "open.stl"
    open_box.export(str(path))
    other = trimesh.creation.box(extents=(10, 10, 10))
    other.apply_translation((30, 0, 0))
    both = tmp_path / "two.stl"
    trimesh.util.concatenate([open_box, other]).export(str(both))
    out = tmp_path / "joined.stl"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "check", str(both), "--union", str(out)],
                         capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 2 and "cannot join the parts: shell 1 of 2 is not a closed solid" in run.stderr
    assert "Traceback" not in run.stderr and not out.exists()


# ------------------------------------------------------------------ STEP products, colours, materials

def step_entities(path):
    """The PRODUCT names, COLOUR_RGB triples and material names a STEP file's text holds."""
    import re

    text = Path(path).read_text(encoding="utf-8", errors="replace")
    products = re.findall(r"=\s*PRODUCT\('([^']*)'", text)
    colours = {tuple(round(float(v), 3) for v in m) for m in
               re.findall(r"COLOUR_RGB\('[^']*',\s*([-\d.E+]+),\s*([-\d.E+]+),\s*([-\d.E+]+)\)", text)}
    materials = set(re.findall(r"DESCRIPTIVE_REPRESENTATION_ITEM\('([^']*)'", text))
    return products, colours, materials


@pytest.mark.freecad
def test_step_products_colours_and_materials_survive_a_resize_and_sar_parts(tmp_path):
    require_freecad()
    import Part

    sar = [sys.executable, "-m", "SARWorkbench"]
    step, wide = tmp_path / "cabinet.step", tmp_path / "cabinet-1200.step"
    for command in (["generate", "cabinet", "-o", str(step)],
                    ["resize", str(step), "--width", "1200", "-o", str(wide)]):
        run = subprocess.run([*sar, *command], capture_output=True, encoding="utf-8", timeout=300)
        assert run.returncode == 0, run.stderr
    products, colours, materials = step_entities(step)
    assert len(products) == 13  # the assembly and its 12 parts
    assert {"side L", "side R", "door L", "door R", "top", "back"} <= set(products)
    assert len(colours) == 3 and materials == {"oak veneered board", "hardboard", "beech"}
    products_after, colours_after, materials_after = step_entities(wide)
    assert sorted(products_after[1:]) == sorted(products[1:])  # every part's name, no counters added
    assert colours_after == colours and materials_after == materials
    shape = Part.read(str(wide))  # FreeCAD reads the 12 solids, each valid, 300 mm wider
    assert len(shape.Solids) == 12 and all(s.isValid() for s in shape.Solids)
    assert shape.BoundBox.XLength == pytest.approx(1200, abs=1e-6)
    out = tmp_path / "parts"
    run = subprocess.run([*sar, "parts", str(wide), "-o", str(out), "--json"], capture_output=True,
                         encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr
    rows = {r["name"]: r for r in json.loads(run.stdout)["parts"]}
    # the material comes from the STEP's products: the hardboard back has no grain and may turn
    assert rows["top"]["material"] == "oak veneered board" and rows["back"]["material"] == "hardboard"
    assert rows["back"]["can_rotate"] and not rows["top"]["can_rotate"]
    door_products, door_colours, door_materials = step_entities(out / "door-L.step")
    assert "door L" in door_products and len(door_colours) == 1 and door_materials == {"oak veneered board"}
    assert door_colours <= colours


# ------------------------------------------------------------------ laid flat, and the part sheet

@pytest.mark.freecad
def test_parts_laid_flat_have_length_along_x_and_thickness_along_z(tmp_path):
    require_freecad()
    import Part

    sar = [sys.executable, "-m", "SARWorkbench"]
    step = tmp_path / "cabinet.step"
    run = subprocess.run([*sar, "generate", "cabinet", "-o", str(step)], capture_output=True, encoding="utf-8",
                         timeout=300)
    assert run.returncode == 0, run.stderr
    for fmt in ("step", "stl"):
        out = tmp_path / fmt
        run = subprocess.run([*sar, "parts", str(step), "--width", "1200", "-o", str(out), "--format", fmt,
                              "--flat", "--json"], capture_output=True, encoding="utf-8", timeout=300)
        assert run.returncode == 0, run.stderr
        for row in json.loads(run.stdout)["parts"]:
            for name in row["files"]:
                flat = out / "flat" / name
                if fmt == "step":  # FreeCAD reads the exact solid: its box is the cut list's, from 0
                    shape = Part.read(str(flat))
                    box = shape.BoundBox
                    assert shape.isValid() and shape.Volume == pytest.approx(row["volume_mm3"], rel=1e-6)
                    corner, size = (box.XMin, box.YMin, box.ZMin), (box.XLength, box.YLength, box.ZLength)
                    tolerance = 1e-6
                else:  # trimesh reads the triangles: the feet's circles fall short of their 40 mm
                    mesh = trimesh.load(str(flat))
                    assert mesh.is_watertight and mesh.volume > 0  # turned, never mirrored
                    corner, size = mesh.bounds[0], mesh.extents
                    tolerance = 1e-6 if row["is_board"] else 0.05
                assert corner == pytest.approx((0, 0, 0), abs=tolerance), name
                assert size == pytest.approx(row["dimensions_mm"], abs=tolerance), name


def test_the_part_sheet_shows_sizes_units_material_grain_and_banding(tmp_path):
    import xml.etree.ElementTree as ET

    manifest = run_catalogue("cabinet", {"wide": {"width": 1200}}, tmp_path / "out", formats="stl", parts=True,
                             thumbnails=False, truth=False)
    [variant] = manifest["variants"]
    rows = read_cutlist((tmp_path / "out" / variant["cutlist"]).read_text(encoding="utf-8"))
    svg = ET.parse(tmp_path / "out" / variant["part_sheet"]).getroot()  # well-formed XML
    ns = {"svg": "http://www.w3.org/2000/svg"}
    texts = ["".join(t.itertext()) for t in svg.iter("{http://www.w3.org/2000/svg}text")]
    assert any("all lengths in mm" in t for t in texts)
    boards = {g.get("data-name"): g for g in svg.iterfind(".//svg:g[@class='board']", ns)}
    assert set(boards) == {r["name"] for r in rows if r["is_board"]}
    for row in rows:
        length, width, thickness = row["dimensions_mm"]
        size = f"{length:.1f} × {width:.1f} × {thickness:.1f} mm"
        if not row["is_board"]:
            assert any(t.startswith(f"{row['quantity']} × {row['name']} ({row['material']}): {size}") for t in texts)
            continue
        group = boards[row["name"]]
        shown = ["".join(t.itertext()) for t in group.iterfind("svg:text", ns)]
        assert f"{row['quantity']} × {row['name']}" in shown and size in shown and row["material"] in shown
        banding = " ".join(row["banding"]) or "none"
        grain = "grain along the length" if row["grain"] == "length" else "no grain: may turn"
        assert f"{grain}; banding: {banding}" in shown
        assert sorted(line.get("data-side") for line in group.iterfind("svg:line[@class='band']", ns)) == \
            sorted(row["banding"])
        assert (group.find("svg:line[@class='grain']", ns) is not None) == (row["grain"] == "length")
        # drawn to one scale: the rectangle's sides are in the board's proportions
        rect = group.find("svg:rect", ns)
        assert float(rect.get("width")) / float(rect.get("height")) == pytest.approx(length / width, rel=0.01)


# ------------------------------------------------------------------ names, normals, materials per part

def glb_tree(path):
    """A GLB's JSON chunk and binary chunk, read by hand from the container's layout."""
    import struct

    data = Path(path).read_bytes()
    length = struct.unpack("<I", data[12:16])[0]
    tree = json.loads(data[20:20 + length])
    binary = data[20 + length + 8:]
    return tree, binary


def glb_accessor(tree, binary, index):
    accessor = tree["accessors"][index]
    view = tree["bufferViews"][accessor["bufferView"]]
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    width = {"VEC3": 3, "VEC2": 2, "SCALAR": 1}[accessor["type"]]
    dtype = {5126: "<f4", 5125: "<u4", 5123: "<u2", 5121: "<u1"}[accessor["componentType"]]
    return np.frombuffer(binary, dtype, accessor["count"] * width, start).reshape(accessor["count"], -1)


def test_glb_and_3mf_keep_each_part_with_its_name_normals_and_material(tmp_path):
    sar = [sys.executable, "-m", "SARWorkbench"]
    stool = tmp_path / "stool.glb"
    outputs = {"obj-parts": tmp_path / "couch.glb", "family": stool, "plain-glb": tmp_path / "stool-wide.glb"}
    commands = [["resize", str(COUCH), "--width", "250", "--unit", "cm", "--up", "y", "-o", str(outputs["obj-parts"])],
                ["generate", "stool", "-o", str(stool)],
                ["resize", str(stool), "--width", "0.45", "-o", str(outputs["plain-glb"])],
                ["resize", str(COUCH), "--width", "250", "--unit", "cm", "--up", "y", "-o", str(tmp_path / "couch.3mf")]]
    for command in commands:
        run = subprocess.run([*sar, *command], capture_output=True, encoding="utf-8", timeout=300)
        assert run.returncode == 0, run.stderr
    reports = gltf_validator(list(outputs.values()))
    for which, path in outputs.items():
        assert reports[str(path)]["errors"] == 0 and reports[str(path)]["warnings"] == 0, (which, reports[str(path)])
        tree, binary = glb_tree(path)
        for mesh in tree["meshes"]:
            for primitive in mesh["primitives"]:
                normals = glb_accessor(tree, binary, primitive["attributes"]["NORMAL"]).astype(np.float64)
                positions = glb_accessor(tree, binary, primitive["attributes"]["POSITION"]).astype(np.float64)
                faces = glb_accessor(tree, binary, primitive["indices"]).reshape(-1, 3).astype(np.int64)
                np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5)
                # each corner's normal leans the way its triangle faces (outward, not flipped)
                e1, e2 = positions[faces[:, 1]] - positions[faces[:, 0]], positions[faces[:, 2]] - positions[faces[:, 0]]
                facing = np.cross(e1, e2)
                big = np.linalg.norm(facing, axis=1) > 1e-12
                corners = normals[faces].mean(axis=1)
                assert (np.einsum("ij,ij->i", corners[big], facing[big]) > 0).mean() > 0.99, which
    tree, _ = glb_tree(outputs["obj-parts"])
    assert sorted(n["name"] for n in tree["nodes"] if "mesh" in n) == ["alu", "dark_fabric"]
    assert sorted(m["name"] for m in tree["materials"]) == ["alu", "dark_fabric"]
    model = lib3mf_strict(tmp_path / "couch.3mf")
    assert sorted(o["name"] for o in model["objects"]) == ["alu", "dark_fabric"]
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    read = wrapper.CreateModel()
    read.QueryReader("3mf").ReadFromFile(str(tmp_path / "couch.3mf"))
    groups = read.GetBaseMaterialGroups()
    names = []
    while groups.MoveNext():
        group = groups.GetCurrentBaseMaterialGroup()
        names += [group.GetName(k) for k in group.GetAllPropertyIDs()]
    assert sorted(names) == ["alu", "dark_fabric"]  # the materials' names, not their colours' codes


def test_a_step_assembly_resized_to_meshes_keeps_one_named_object_per_solid(tmp_path):
    sar = [sys.executable, "-m", "SARWorkbench"]
    step = tmp_path / "cabinet.step"
    run = subprocess.run([*sar, "generate", "cabinet", "-o", str(step)], capture_output=True, encoding="utf-8",
                         timeout=300)
    assert run.returncode == 0, run.stderr
    names = sorted(["side L", "side R", "top", "bottom", "shelf 1", "back", "door L", "door R",
                    "foot 1", "foot 2", "foot 3", "foot 4"])
    for ext in ("3mf", "glb", "obj"):
        run = subprocess.run([*sar, "resize", str(step), "--width", "1000", "-o", str(tmp_path / f"wide.{ext}")],
                             capture_output=True, encoding="utf-8", timeout=300)
        assert run.returncode == 0, run.stderr
    model = lib3mf_strict(tmp_path / "wide.3mf")
    assert sorted(o["name"] for o in model["objects"]) == names and all(o["manifold"] for o in model["objects"])
    top = next(o for o in model["objects"] if o["name"] == "top")
    assert np.ptp(top["points"], axis=0)[0] == pytest.approx(1000, abs=1e-3)
    assert gltf_validator([tmp_path / "wide.glb"])[str(tmp_path / "wide.glb")]["errors"] == 0
    tree, _ = glb_tree(tmp_path / "wide.glb")
    assert sorted(n["name"] for n in tree["nodes"] if "mesh" in n) == names
    assert {m["name"] for m in tree["materials"]} == {"oak veneered board", "hardboard", "beech"}
    objects = [line.split(maxsplit=1)[1] for line in (tmp_path / "wide.obj").read_text().splitlines()
               if line.startswith("o ")]
    assert sorted(objects) == names
