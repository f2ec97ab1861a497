"""Rows of repeated elements in the Patterns group, in a real FreeCAD window under Xvfb (one
session: tests/freecad_scripts/patterns_session.py): a bench of Part boxes whose row of slats
keeps its count (Regular) or its pitch (Pitch) when made deeper or shallower, undone, redone,
saved and reopened, and exported with its cut list; a Draft array's row at its pitch counted in
the cut list; a PartDesign panel's row of 32 mm holes widened, with more holes at 32 mm as the
panel rebuilt at that width has them."""

import numpy as np
import pytest

from tests.freecad_scripts import support
from tests.freecad_scripts.support import pixels, share_not_white

pytestmark = [pytest.mark.freecad, pytest.mark.gui]

SLATS, PITCH, SLAT = 8, 50.0, 40.0   # the session's bench: 8 slats 40 mm wide at a 50 mm pitch
LENGTH, THICKNESS = 1200.0, 20.0
SIDES = 2


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    data, _ = support.gui_session("patterns_session.py", tmp_path_factory, "patterns", timeout=900)
    for name in ("bench", "draft_array", "hole_panel"):
        assert name in data and "error" not in data[name], data.get(name)
    for bad in ("Traceback", "Recompute failed", "Bnd_Box is void"):
        assert bad not in data["report"], data["report"]
    return data


def starts(step):
    return np.array([s[0] for s in step["slats"]])


def assert_row(step, count, depth):
    """The slats: ``count`` of them, each the source's size and a valid solid, at one pitch,
    the first and last where the regular resize puts the row's ends."""
    slats = step["slats"]
    assert len(slats) == count == step["count"], step
    assert all(valid for *_, valid in slats) and step["valid"]
    assert np.allclose([s[1] for s in slats], SLAT, atol=1e-6)
    assert np.allclose([s[2] for s in slats], LENGTH, atol=1e-6)
    pitches = np.diff(starts(step))
    assert np.ptp(pitches) < 1e-6, pitches
    assert step["pitch"] == pytest.approx(pitches.mean(), abs=1e-6)
    assert step["solids"] == count + SIDES and step["parts"] == count + SIDES
    assert step["depth"] == pytest.approx(depth)


def test_a_row_of_slats_is_a_property_of_the_patterns_group(session):
    start = session["bench"]["start"]
    assert start["group"] == ["DepthRow1", "DepthRow1Count", "DepthRow1Pitch"]
    assert start["modes"] == ["Regular", "Pitch"] and start["mode"] == "Regular"
    assert_row(start, SLATS, 400.0)
    assert start["pitch"] == pytest.approx(PITCH)


def test_regular_keeps_the_count_and_spreads_the_gaps_equally(session):
    regular = session["bench"]["regular"]
    assert regular["status"].startswith("OK")
    assert_row(regular, SLATS, 600.0)
    assert regular["pitch"] > PITCH


def test_pitch_adds_slats_at_about_the_pitch_deeper_and_removes_them_shallower(session):
    bench = session["bench"]
    regular, pitch, shallow = bench["regular"], bench["pitch"], bench["shallow"]
    assert_row(pitch, pitch["count"], 600.0)
    assert pitch["count"] > SLATS and "DepthRow1 8 -> " in pitch["status"]
    # the row fills the span the regular resize gave it: the same first and last slat
    assert starts(pitch)[[0, -1]] == pytest.approx(starts(regular)[[0, -1]], abs=1e-6)
    # the gaps come nearest the source's: one slat more or fewer would be further off
    gap = pitch["pitch"] - SLAT
    span = starts(pitch)[-1] - starts(pitch)[0] + SLAT
    for other in (pitch["count"] - 1, pitch["count"] + 1):
        assert abs(gap - (PITCH - SLAT)) <= abs((span - other * SLAT) / (other - 1) - (PITCH - SLAT))
    assert_row(shallow, shallow["count"], 330.0)
    assert shallow["count"] < SLATS
    dropped = SLATS - shallow["count"]
    assert len(shallow["hidden"]) == dropped  # the elements the row no longer has are hidden
    assert session["bench"]["undo_depth"]["hidden"] == []
    rows = dict(pitch["rows"])
    assert rows.get("Depth Row1") == "Pitch" and rows.get("Depth Row1 Count") == str(pitch["count"])


def test_undo_redo_save_and_reopen_keep_the_choice(session):
    bench = session["bench"]
    undone, unmoded, redone = bench["undo_depth"], bench["undo_mode"], bench["redone"]
    assert undone["depth"] == pytest.approx(600.0) and undone["count"] == bench["pitch"]["count"]
    assert unmoded["mode"] == "Regular" and unmoded["count"] == SLATS
    assert starts(unmoded) == pytest.approx(starts(bench["regular"]), abs=1e-6)
    assert redone["mode"] == "Pitch" and redone["slats"] == bench["pitch"]["slats"]
    reopened, deeper = bench["reopened"], bench["deeper"]
    assert reopened["mode"] == "Pitch" and reopened["count"] == bench["pitch"]["count"]
    assert starts(reopened) == pytest.approx(starts(bench["pitch"]), abs=1e-6)
    assert_row(deeper, deeper["count"], 700.0)
    assert deeper["count"] > reopened["count"]


def test_the_cut_list_counts_the_row_at_its_new_count(session):
    bench = session["bench"]
    rows = {name: (quantity, dims) for name, quantity, dims in bench["exported"]["cutlist"]}
    quantity, dims = rows["Slat"]
    assert quantity == bench["redone"]["count"]
    assert dims == pytest.approx([LENGTH, SLAT, THICKNESS], abs=0.01)
    assert rows["SideL / SideR"][0] == SIDES
    assert len(bench["exported"]["files"]) == SIDES + SLATS  # the copies in the slats' files


def test_a_draft_array_at_its_pitch_in_the_cut_list(session):
    arrays = session["draft_array"]
    assert arrays["rows"] == ["DepthRow1"] and arrays["valid"]
    assert arrays["status"].startswith("OK") and "DepthRow1 10 -> " in arrays["status"]
    assert arrays["count"] > 10 and arrays["pitch"] == pytest.approx(100.0, rel=0.05)
    rows = {name: quantity for name, quantity, _ in arrays["cutlist"]}
    assert rows["Slats"] == arrays["count"] and rows["Bearer"] == 2
    assert share_not_white(pixels(arrays["screenshot"])) > 0.03


def test_a_row_of_holes_in_a_partdesign_panel_gets_more_holes_at_its_pitch(session):
    panel = session["hole_panel"]
    assert panel["rows"] == ["WidthRow1"], panel
    assert panel["status"].startswith("OK") and "WidthRow1 10 -> " in panel["status"], panel["status"]
    # 1000 mm wide, the first and last holes' setbacks kept (216 mm to the centres): 18 at 32 mm
    assert panel["count"] == 18 and panel["pitch"] == pytest.approx(32.0)
    assert panel["valid"] and panel["bop"] == "ok" and "Invalid" not in panel["state"]
    assert panel["centres"] == pytest.approx([228.0 + 32.0 * k for k in range(18)], abs=1e-6)
    assert panel["volume_after"] == pytest.approx(panel["truth_volume"], rel=1e-9)
    assert panel["difference"] <= 1e-6 * panel["truth_volume"]


def test_screenshots_show_the_row_at_its_pitch(session):
    shots = {k: pixels(v) for k, v in session["bench"]["screenshots"].items()}
    for name, image in shots.items():
        assert share_not_white(image) > 0.03, f"{name}: the view is (nearly) empty"
    assert not np.array_equal(shots["view_before"], shots["view_after"])
