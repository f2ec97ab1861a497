"""The workbench in a real FreeCAD window under Xvfb: activate it, run its commands on a
selection, drag the task panel's slider, and check the screenshots for content."""

import numpy as np
import pytest

from SARWorkbench.ops.cutlist import read_cutlist
from tests.freecad_scripts import support
from tests.freecad_scripts.support import pixels, share_not_white, share_yellow

pytestmark = [pytest.mark.freecad, pytest.mark.gui]


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    return support.gui_session("gui_session.py", tmp_path_factory, "gui", timeout=300)


def test_the_workbench_activates_with_its_commands(session):
    data, _ = session
    assert data["workbench"]["active"] == "SARWorkbench"
    assert "SAR" in data["workbench"]["toolbars"]
    tips = data["workbench"]["commands"]
    assert set(tips) == {"SAR_MakeResizable", "SAR_ToggleSlabs", "SAR_KeepSize", "SAR_ToggleGhost", "SAR_Export",
                         "SAR_Variants"}
    assert all(len(tip) > 40 for tip in tips.values())


def test_make_resizable_on_the_selection(session):
    data, _ = session
    assert data["make"]["names"] == ["Resizable"]
    assert data["make"]["source_visible"] is False
    assert data["make"]["width"] == pytest.approx(1800.0)
    assert data["width"]["extents"] == pytest.approx([2600.0, 850.0, 800.0], abs=1e-9)
    assert data["width"]["valid"]


def test_slabs_toggle_per_axis_and_show_yellow(session):
    data, _ = session
    assert data["toggle"]["mode"] == "X" and data["z"]["mode"] == "Z" and data["all"]["mode"] == "All"
    for name in ("before", "after"):
        image = pixels(data["toggle" if name == "before" else "width"]["screenshot"])
        assert share_not_white(image) > 0.15, f"{name}: the picture is (nearly) blank"
        assert share_yellow(image) > 0.01, f"{name}: no slab pixels"
    before, after = (pixels(data[k]["screenshot"]) for k in ("toggle", "width"))
    assert before.shape == after.shape and not np.array_equal(before, after)


def test_task_panel_slider_resizes_live(session):
    data, _ = session
    panel = data["panel"]
    assert panel["open"]
    # while the solid's slider is held, a preview of the tessellation follows it and the exact
    # solid waits; when it is let go, the exact solid is made at the slider's size
    during = panel["during"]
    assert during["preview"]
    assert during["shape_width"] == pytest.approx(panel["width_before"], abs=1e-9)
    assert share_yellow(pixels(during["screenshot"])) > 0.01
    assert panel["width"] == pytest.approx(panel["expected"], abs=1e-6)
    # a round size near the slider's place, not 2250.40 mm: whole mm on a sofa's slider
    assert panel["expected"] == round(panel["expected"]) and abs(panel["expected"] - panel["unrounded"]) <= 0.5
    assert panel["spin"] == pytest.approx(panel["expected"], abs=0.01)
    assert panel["status"].startswith("OK")
    window = pixels(panel["screenshot"])
    assert share_yellow(window) > 0.01 and share_not_white(window) > 0.2
    # OK committed one transaction; undo takes the panel's change back
    assert data["undo"]["width"] == pytest.approx(2600.0)
    assert data["undo"]["extent"] == pytest.approx(2600.0, abs=1e-9)


def test_export_and_variants_commands(session):
    data, out = session
    report = data["export"]["report"]
    assert report["format"] == "STEP" and report["is_watertight"]
    assert (out / "sofa.step").stat().st_size > 10_000
    assert data["variants"]["ok"]
    assert data["variants"]["labels"] == ["Sofa_resizable_grand", "Sofa_resizable_loveseat"]
    # side by side along x, not on top of each other
    ranges = data["variants"]["x_ranges"]
    assert len(ranges) == 3 and all(a[1] < b[0] for a, b in zip(ranges, ranges[1:]))


def test_deleting_a_resizable_shows_its_source_when_no_other_uses_it(session):
    data, _ = session
    assert data["delete_variant"]["deleted"]
    assert data["delete_variant"]["source_visible"] is False  # the sofa's other Resizables remain
    assert data["mesh"]["source_visible"] is False
    assert data["delete_mesh"]["source_visible"] is True  # removed by a script, not the GUI


def test_mesh_resizable_in_the_window(session):
    data, out = session
    assert data["mesh"]["type"] == "Mesh::FeaturePython"
    assert data["mesh"]["width"] == pytest.approx(1800.0, abs=1e-3)
    assert (out / "gui-session.FCStd").exists()


def test_a_reopened_document_keeps_its_view_provider_and_slabs(session):
    data, _ = session
    again = data["reopened"]
    assert again["view_provider"] == "ViewProviderResizable"
    assert again["slab_nodes"] >= 1  # the slab boxes are drawn again
    assert again["width"] == pytest.approx(2200.0, abs=1e-9) and "Invalid" not in again["state"]
    assert share_yellow(pixels(again["screenshot"])) > 0.01


def test_a_failing_command_reports_and_changes_nothing(session):
    data, _ = session
    failure = data["failure"]
    assert failure["objects_added"] == 0
    assert failure["messages"] and "no triangles" in failure["messages"][0]
    assert failure["undo_steps_added"] == 0  # the transaction was aborted
    assert data["dialogs"] == failure["messages"]  # no other dialog came up in the session


def test_the_session_reports_no_traceback(session):
    """Reopening a file saved with slabs shown, refusals and everything else: no Python
    traceback, no AttributeError (SlabColor before it is restored), no "Recompute failed"."""
    data, _ = session
    report = data["report"]
    for bad in ("Traceback", "AttributeError", "Recompute failed", "Error"):
        assert bad not in report, report


def test_a_hidden_resizable_draws_no_slabs_and_fit_all_ignores_it(session):
    data, _ = session
    hidden = data["hidden"]
    assert hidden["shown_box"] is not None  # shown, with its slabs: something to fit
    assert hidden["switch"] == -1 and hidden["hidden_box"] is None


def test_five_selected_parts_make_one_resizable_moved_by_one_map(session):
    data, _ = session
    table = data["table"]
    assert table["names"] == ["Resizable"] and table["parts"] == ["Top", "Leg1", "Leg2", "Leg3", "Leg4"]
    assert table["extents"] == pytest.approx([2000.0, 800.0, 750.0], abs=1e-9)
    # the legs stayed at the corners, 25 mm round, 70 mm in from the ends
    legs = table["legs"]
    assert np.allclose(legs, [[45.0, 95.0]] * 2 + [[1905.0, 1955.0]] * 2, rtol=0, atol=1e-9)
    assert table["colours"] == [[0.28, 0.27, 0.3], [0.72, 0.52, 0.33]]  # each part in its colour
    assert not any(table["sources_visible"])
    before, after = (pixels(p) for p in table["screenshots"])
    for image in (before, after):
        assert share_not_white(image) > 0.1 and share_yellow(image) > 0.02
    assert not np.array_equal(before, after)


def test_the_export_command_writes_parts_and_their_cut_list(session):
    data, out = session
    exported = data["export_parts"]
    assert exported["files"] == [f"table-{n}.step" for n in ("Top", "Leg1", "Leg2", "Leg3", "Leg4")]
    rows = read_cutlist((out / exported["cutlist"]).read_text(encoding="utf-8"))
    assert [(r["name"], r["quantity"], r["is_board"]) for r in rows] == [("Top", 1, True), ("Leg", 4, False)]
    assert rows[0]["dimensions_mm"] == pytest.approx((2000.0, 800.0, 40.0), abs=0.01)
    assert "cut list: table-cutlist.csv" in exported["report"]


def test_a_refusal_shows_at_the_top_of_the_task_panel(session):
    data, _ = session
    refusal = data["refusal"]
    assert refusal["visible"] and "#b00020" in refusal["style"]
    assert refusal["text"].startswith("Width allowed: more than 190")
    assert "MinWidth" in refusal["text"] and refusal["status"].startswith("Refused")
    assert refusal["kept"] == pytest.approx(2000.0, abs=1e-9) and "Invalid" not in refusal["state"]
    # the property and the panel's spin box show the real width again, not the refused 100
    assert refusal["width"] == pytest.approx(2000.0) and refusal["spin"] == pytest.approx(2000.0, abs=0.01)
    # one line in the status bar and in the Report view, no traceback
    assert "Refused: cannot make the Width 100 mm: it must stay above 190 mm" in refusal["status_bar"]
    lines = [line for line in refusal["report"].splitlines() if line.strip()]
    assert len(lines) == 1 and "must stay above 190" in lines[0], lines
    window = pixels(refusal["screenshot"])
    red = (window[..., 0] > 150) & (window[..., 1] < 60) & (window[..., 2] < 70)
    assert red.mean() > 0.0005, "no red refusal text in the window"


def test_task_panel_sizes_follow_the_unit_schema(session):
    data, _ = session
    imperial = data["imperial"]
    assert imperial["spin"] == imperial["property"] and imperial["spin"].endswith(" in")


def test_preferences_page_sets_the_defaults(session):
    data, _ = session
    prefs = data["preferences"]
    assert "error" not in prefs["seen"], prefs["seen"].get("error")
    assert prefs["seen"]["found"] == [True, True, True, True]
    assert prefs["epsilon"] == pytest.approx(0.03) and prefs["short_run"] == pytest.approx(0.25)
    assert prefs["made_epsilon"] == pytest.approx(0.03) and prefs["made_short_run"] == pytest.approx(0.25)
    assert share_not_white(pixels(prefs["seen"]["screenshot"])) > 0.05


def test_a_y_up_obj_in_cm_asks_its_unit_and_stands_up(session):
    """The corpus couch (Y up, cm), stood up with its Placement: Make resizable asks for the
    unit (cm preselected, since it reads 230 mm wide), and Height follows its own y."""
    data, _ = session
    couch = data["couch"]
    (asked,) = couch["asked"]
    assert asked["default"] == "cm" and "230" in asked["label"]
    assert couch["made"] == 1 and couch["unit"] == "cm" and couch["up"] == "Auto"
    x, y, z = couch["file_extents"]
    assert couch["sizes"] == pytest.approx([10 * x, 10 * z, 10 * y], rel=1e-6)


def test_a_container_gives_resized_parts_in_their_colours(session):
    data, _ = session
    container = data["container"]
    assert container["labels"] == [f"Held{n}_resized" for n in ("Top", "Leg1", "Leg2", "Leg3", "Leg4")]
    assert container["colours"] == container["source_colours"]
    assert container["driver_visible"] is False and container["room_visible"] is False
