"""What a shop gets, checked by other tools: the parts and cut lists of resized furniture, the
union of touching parts (OpenSCAD's CGAL), STEP products with their colours and materials,
parts laid flat and the part sheet, each part's name, normals and material in GLB and 3MF."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

cq = pytest.importorskip("cadquery")

from pipeline.build import build, tessellate  # noqa: E402
from pipeline.catalogue import run_catalogue  # noqa: E402
from pipeline.families import FAMILIES  # noqa: E402
from SARWorkbench import io  # noqa: E402
from SARWorkbench.ops.cutlist import read_cutlist  # noqa: E402

from .freecad_scripts.support import require_freecad, require_program  # noqa: E402
from .readers import gltf_validator, lib3mf_strict  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
COUCH = ROOT / "tests" / "data" / "corpus" / "couch2" / "couch2.obj"
MESH_OUTPUTS = ("stl", "obj", "3mf", "glb")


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
    io.write_mesh(tessellate(build("cabinet")), parts)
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
