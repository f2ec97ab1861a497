"""Cut lists a workshop imports: length along the grain, banding per side, grainless materials
free to turn, labels, boards before hardware, and the CSV imports of two cut-list optimisers
read by the rules their importers document."""

import csv
import io
import json
import subprocess
import sys

import numpy as np
import pytest

from SARWorkbench.ops import cutlist


def board(size):
    """A closed box from the origin to ``size`` (mm), outward triangles."""
    import trimesh

    mesh = trimesh.creation.box(extents=size)
    return np.asarray(mesh.vertices) + np.asarray(size) / 2, np.asarray(mesh.faces)


def test_length_follows_the_grain_not_the_longest_edge():
    # a door 600 wide and 400 high, grain up: its length is the 400 along z
    vertices, faces = board((600.0, 16.0, 400.0))
    up = cutlist.measure_part(vertices, faces, "door", "oak veneer", grain=(0, 0, 1))
    assert up.dimensions_mm == pytest.approx((400.0, 600.0, 16.0))
    # without a grain it runs along the longest face edge
    free = cutlist.measure_part(vertices, faces, "door", "oak veneer")
    assert free.dimensions_mm == pytest.approx((600.0, 400.0, 16.0))
    assert up.has_grain and up.is_board


@pytest.mark.parametrize("material, grained", [("oak veneered board", True), ("birch plywood 18", True),
                                               ("MDF 18", False), ("hardboard", False), ("white melamine", False),
                                               ("", True)])
def test_grainless_materials_may_turn(material, grained):
    vertices, faces = board((800.0, 300.0, 18.0))
    record = cutlist.measure_part(vertices, faces, "shelf", material)
    [row] = cutlist.group_parts([record])
    assert row.has_grain is grained and row.can_rotate is (not grained)


def test_banding_names_the_long_and_the_short_edges():
    vertices, faces = board((900.0, 450.0, 18.0))  # a top: length along x, width along y
    front, left, right, up = (0, -1, 0), (-1, 0, 0), (1, 0, 0), (0, 0, 1)
    record = cutlist.measure_part(vertices, faces, "top", "oak", grain=(1, 0, 0), banded=[front, left, right, up])
    # the front is a long edge (L1: it faces -y, across the width); the ends are W1, W2; the
    # upper face is no edge
    assert record.banding == ("L1", "W1", "W2")
    turned = cutlist.measure_part(vertices, faces, "top", "oak", grain=(0, 1, 0), banded=[front])
    assert turned.dimensions_mm == pytest.approx((450.0, 900.0, 18.0)) and turned.banding == ("W1",)


def test_identical_parts_are_one_row_labelled_by_side_and_hardware_comes_last():
    foot = cutlist.PartRecord("foot 1", "beech", (40.0, 40.0, 40.0), 38000.0, False, has_grain=False)
    records = [foot, cutlist.PartRecord("door L", "oak", (739.0, 425.5, 16.0), 5e6, True, banding=("L1", "L2")),
               cutlist.PartRecord("foot 2", "beech", (40.0, 40.0, 40.0), 38000.0, False, has_grain=False),
               cutlist.PartRecord("door R", "oak", (739.0, 425.5, 16.0), 5e6, True, banding=("L1", "L2")),
               cutlist.PartRecord("door 3", "oak", (739.0, 425.5, 16.0), 5e6, True, banding=())]
    rows = cutlist.group_parts(records)
    assert [(r.section, r.name, r.label, r.quantity) for r in rows] == [
        ("board", "door", "door L / door R", 2), ("board", "door", "door", 1), ("hardware", "foot", "foot", 2)]
    [back] = cutlist.read_cutlist(cutlist.cutlist_csv(rows[:1]))
    assert back["banding"] == ("L1", "L2") and back["label"] == "door L / door R" and back["grain"] == "length"


def cabinet_rows():
    records = [cutlist.PartRecord("side L", "oak veneered board", (742.0, 430.0, 18.0), 5743080.0, True, banding=("L1",)),
               cutlist.PartRecord("side R", "oak veneered board", (742.0, 430.0, 18.0), 5743080.0, True, banding=("L1",)),
               cutlist.PartRecord("back", "hardboard", (1120.0, 742.0, 8.0), 6648320.0, True, has_grain=False),
               cutlist.PartRecord("foot 1", "beech", (40.0, 40.0, 40.0), 38746.0, False, has_grain=False)]
    return cutlist.group_parts(records)


def test_cutlist_optimizer_layout_has_its_documented_import_columns():
    # CutList Optimizer (cutlistoptimizer.com) imports panels from a CSV with the header
    # Length,Width,Qty,Material,Label,Enabled, the length along the stock's grain: so the
    # public exporters written for it (a FreeCAD cut-list macro's README,
    # guilhermegjr/FreeCAD-Plugins-and-Macros macros/cutlist, and others) write it.
    text = cutlist.cutlist_csv(cabinet_rows(), "cutlistoptimizer")
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["Length", "Width", "Qty", "Material", "Label", "Enabled"]
    assert len(rows) == 3  # the boards; the foot is hardware, not cut from a sheet
    for length, width, qty, material, label, enabled in rows[1:]:
        assert float(length) > 0 and float(width) > 0 and int(qty) >= 1 and label and enabled == "true"
    assert rows[1] == ["742.00", "430.00", "2", "oak veneered board", "side L / side R", "true"]


def test_opencutlist_layout_passes_its_importers_checks():
    # OpenCutList's importer (lairdubois/lairdubois-opencutlist-sketchup-extension,
    # ruby/worker/importer/importer_load_worker.rb) maps columns to name, count, length, width,
    # thickness, material, tags: a part needs a name and a positive length, width and
    # thickness, a count is a positive integer, tags split on ','. Its rules, applied here:
    text = cutlist.cutlist_csv(cabinet_rows(), "opencutlist")
    rows = list(csv.DictReader(io.StringIO(text)))
    assert list(rows[0]) == ["Name", "Count", "Length", "Width", "Thickness", "Material", "Tags"]
    assert len(rows) == 2
    for row in rows:
        assert row["Name"] and int(row["Count"]) > 0
        assert all(float(row[k]) > 0 for k in ("Length", "Width", "Thickness")) and row["Material"]
    assert rows[0]["Tags"].split(",") == ["grain", "band-L1"] and rows[1]["Tags"].split(",") == ["can-rotate"]


def test_an_unknown_layout_is_refused():
    with pytest.raises(ValueError, match="cut list layout must be one of sar, cutlistoptimizer, opencutlist"):
        cutlist.cutlist_csv(cabinet_rows(), "maxcut")


@pytest.mark.slow
def test_sar_parts_writes_the_optimisers_layouts_and_refuses_an_unknown_one(tmp_path):
    pytest.importorskip("cadquery")
    step = tmp_path / "cabinet.step"
    sar = [sys.executable, "-m", "SARWorkbench"]
    run = subprocess.run([*sar, "generate", "cabinet", "-o", str(step)], capture_output=True, encoding="utf-8",
                         timeout=300)
    assert run.returncode == 0, run.stderr
    out = tmp_path / "parts"
    run = subprocess.run([*sar, "parts", str(step), "-o", str(out), "--format", "stl", "--json",
                          "--cutlist-format", "cutlistoptimizer,opencutlist"], capture_output=True,
                         encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert sorted(report["cutlists"]) == ["cutlistoptimizer", "opencutlist", "sar"]
    optimizer = list(csv.DictReader(open(report["cutlists"]["cutlistoptimizer"], encoding="utf-8")))
    boards = [p for p in report["parts"] if p["is_board"]]
    assert [(float(r["Length"]), int(r["Qty"])) for r in optimizer] == [
        (pytest.approx(p["dimensions_mm"][0], abs=0.005), p["quantity"]) for p in boards]
    # an STL part's cut list row is measured on the STEP's exact solid: the foot is 40 mm
    [foot] = [p for p in report["parts"] if p["name"] == "foot"]
    assert foot["dimensions_mm"] == pytest.approx([40, 40, 40], abs=1e-6)
    run = subprocess.run([*sar, "parts", str(step), "-o", str(tmp_path / "no"), "--cutlist-format", "maxcut"],
                         capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 2 and "unknown cut list format 'maxcut'" in run.stderr
    assert "Traceback" not in run.stderr and not (tmp_path / "no").exists()


def test_without_a_family_the_edges_that_show_are_banded():
    # two sides (18 x 300 x 700), a shelf between them touching both, standing back 20 mm at
    # the front and reaching the back; a top over all three
    lows = np.array([[0, 0, 0], [582, 0, 0], [18, 20, 300], [0, 0, 700]], dtype=float)
    highs = np.array([[18, 300, 700], [600, 300, 700], [582, 300, 318], [600, 300, 718]], dtype=float)
    records = []
    for lo, hi in zip(lows, highs):
        vertices, faces = board(tuple(hi - lo))
        records.append(cutlist.measure_part(vertices + lo, faces, "board", "oak"))
    shown = cutlist.visible_edges(lows, highs, [r.axes for r in records], [True] * 4)
    as_words = [sorted(tuple(int(v) for v in n) for n in normals) for normals in shown]
    # a side: its front shows (its top is under the top board, its back at the wall, its
    # underside on the floor)
    assert as_words[0] == [(0, -1, 0)]
    # the shelf: only its front (its ends touch the sides, its back is at the wall)
    assert as_words[2] == [(0, -1, 0)]
    # the top: its front and both ends
    assert as_words[3] == [(-1, 0, 0), (0, -1, 0), (1, 0, 0)]
    shelf = records[2]
    assert cutlist.banded_sides(shelf.axes, shown[2]) == ("L1",)
