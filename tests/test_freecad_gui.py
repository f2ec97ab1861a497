"""The workbench in a real FreeCAD window under Xvfb: activate it, run its commands on a
selection, drag the task panel's slider, and check the screenshots for content."""

import json

import numpy as np
import pytest
from PIL import Image

from tests.freecad_scripts import support

pytestmark = [pytest.mark.freecad, pytest.mark.gui]


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    home = support.install_workbench(tmp_path_factory.mktemp("home"))
    out = tmp_path_factory.mktemp("gui")
    result = out / "result.json"
    run = support.run_freecad([str(support.SCRIPTS / "gui_session.py")], home, timeout=300, gui=True,
                              env={"SAR_OUT": str(out), "SAR_RESULT": str(result)})
    assert result.exists(), f"the GUI session wrote no result: {run.stdout[-2000:]} {run.stderr[-2000:]}"
    data = json.loads(result.read_text())
    assert data["ok"], data.get("error")
    return data, out


def pixels(path):
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def share_not_white(image):
    return float((image.min(axis=2) < 235).mean())


def share_yellow(image):
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return float(((r > 180) & (g > 140) & (b < 110) & (r - b > 100)).mean())


def test_the_workbench_activates_with_its_commands(session):
    data, _ = session
    assert data["workbench"]["active"] == "SARWorkbench"
    assert "SAR" in data["workbench"]["toolbars"]
    tips = data["workbench"]["commands"]
    assert set(tips) == {"SAR_MakeResizable", "SAR_ToggleSlabs", "SAR_Export", "SAR_Variants"}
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
        assert share_yellow(image) > 0.02, f"{name}: no yellow slab pixels"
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
    assert share_yellow(pixels(during["screenshot"])) > 0.02
    assert panel["width"] == pytest.approx(panel["expected"], abs=1e-6)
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
    assert share_yellow(pixels(again["screenshot"])) > 0.02


def test_a_failing_command_reports_and_changes_nothing(session):
    data, _ = session
    failure = data["failure"]
    assert failure["objects_added"] == 0
    assert failure["messages"] and "no triangles" in failure["messages"][0]
    assert failure["undo_steps_added"] == 0  # the transaction was aborted
    assert data["dialogs"] == failure["messages"]  # no other dialog came up in the session
