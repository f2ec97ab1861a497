"""What we write is what other tools read: every family and every resized output through the
independent readers (trimesh's default load, FreeCAD's Mesh and Part.read, lib3mf in strict
mode, the Khronos glTF validator: tests/readers.py), physical size and up axis across formats,
OBJ indices for mixed parts. The parts, cut lists and per-part files: test_manufacturing_parts."""

import functools
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

cq = pytest.importorskip("cadquery")

from pipeline.build import build, export, tessellate  # noqa: E402
from pipeline.families import FAMILIES  # noqa: E402
from SARWorkbench import io  # noqa: E402
from SARWorkbench.core import analyze, resize  # noqa: E402

from .freecad_scripts.support import require_freecad  # noqa: E402
from .readers import freecad_verdict, gltf_validator, lib3mf_strict, trimesh_verdict  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
COUCH = ROOT / "tests" / "data" / "corpus" / "couch2" / "couch2.obj"
MESH_OUTPUTS = ("stl", "obj", "3mf", "glb")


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


@pytest.mark.parametrize("family, sizes", [("cabinet", ["--width", "1200"]), ("table", ["--width", "2000"])])
def test_step_we_write_passes_freecads_bop_check(tmp_path, family, sizes):
    """A family's STEP as built, resized as an exact solid, and its parts as `sar parts` writes
    them: every solid read back by FreeCAD passes its BOP check (``check(True)``). Families
    whose fillets blend into each other (sofa, bed, chair) fail it already as cadquery builds
    them: FreeCAD's reader works each edge's tolerance out again (STEP holds none), a little
    under what the BOP check measures; see docs/manufacturing.md."""
    require_freecad()
    import Part

    base, resized, parts = tmp_path / f"{family}.step", tmp_path / f"{family}-resized.step", tmp_path / "parts"
    for command in (["generate", family, "-o", str(base)], ["resize", str(base), "-o", str(resized), *sizes],
                    ["parts", str(resized), "-o", str(parts)]):
        run = subprocess.run([sys.executable, "-m", "SARWorkbench", *command], capture_output=True,
                             encoding="utf-8", timeout=600)
        assert run.returncode == 0, run.stderr
    files = [base, resized] + sorted(parts.glob("*.step"))[:3]
    for path in files:
        shape = Part.read(str(path))
        assert shape.Solids, path.name
        for k, solid in enumerate(shape.Solids):
            try:
                solid.check(True)
            except ValueError as error:  # OCC's findings
                raise AssertionError(f"{path.name} solid {k}: {str(error).splitlines()[1:3]}") from None
