"""A dining chair's seat height set in its Dimensions group, in a real FreeCAD window under Xvfb
(one session: tests/freecad_scripts/dimensions_session.py): the property editor shows the
group, the seat rises with the legs alone, undo brings it back, a length out of reach is refused
in one line, and Kind = Other drops the group."""

import numpy as np
import pytest

from tests.freecad_scripts import support
from tests.freecad_scripts.support import pixels, share_not_white

from .test_core_function import family_stl

pytestmark = [pytest.mark.freecad, pytest.mark.gui]

SEAT = 460.0      # the chair family's seat height, mm
RAISED = 560.0


@pytest.fixture(scope="module")
def chair(tmp_path_factory):
    path = family_stl("chair", tmp_path_factory.mktemp("chair-stl"))
    data, out = support.gui_session("dimensions_session.py", tmp_path_factory, "dimensions", timeout=600,
                                    env={"SAR_CHAIR": str(path)})
    assert "chair" in data, data["steps"]
    assert "error" not in data["chair"], data["chair"]["error"]
    return data, data["chair"]


def test_the_property_editor_shows_a_dimensions_group(chair):
    _, step = chair
    start = step["start"]
    assert start["dims"]["SeatHeight"] == pytest.approx(SEAT, abs=1e-6)
    assert {"SeatHeight", "LegHeight", "BackHeight"} <= set(start["dims"])
    shown = dict(start["rows"])
    assert "Seat Height" in shown or "SeatHeight" in shown, start["rows"]
    assert "460" in (shown.get("Seat Height") or shown.get("SeatHeight"))
    assert start["kind"] == "Auto" and start["status"].startswith("OK")


def test_a_higher_seat_lengthens_the_legs_alone(chair):
    _, step = chair
    before, raised = step["start"], step["raised"]
    assert raised["status"].startswith("OK") and "SeatHeight 460 -> 560 mm" in raised["status"]
    assert raised["zlength"] == pytest.approx(before["zlength"] + RAISED - SEAT, abs=1e-3)
    assert raised["height"] == pytest.approx(before["height"] + RAISED - SEAT, abs=1e-6)
    # every level at and above the seat moved up by the change, rigidly: seat, back, its rails
    above = [z for z in before["levels"] if z >= SEAT - 1e-3]
    after = set(raised["levels"])
    assert all(round(z + RAISED - SEAT, 3) in after for z in above), (above, raised["levels"])
    assert SEAT not in after and RAISED in after
    shown = dict(raised["rows"])
    assert "560" in (shown.get("Seat Height") or shown.get("SeatHeight"))


def test_undo_puts_the_seat_back_and_a_refusal_is_one_line(chair):
    data, step = chair
    undone, refused = step["undone"], step["refused"]
    assert undone["seat_height"] == pytest.approx(SEAT)
    assert undone["levels"] == step["start"]["levels"]
    assert refused["status"].startswith("Refused: cannot make the seat height 5 mm: it must stay above")
    assert refused["seat_height"] == pytest.approx(SEAT) and "Invalid" not in refused["state"]
    assert refused["zlength"] == pytest.approx(step["start"]["zlength"], abs=1e-3)
    lines = [line for line in refused["report"].splitlines() if line.strip()]
    assert len(lines) == 1 and "seat height" in lines[0], refused["report"]
    for bad in ("Traceback", "Recompute failed"):
        assert bad not in data["report"]


def test_kind_other_has_no_dimensions(chair):
    _, step = chair
    assert step["other"]["dims"] == [] and step["other"]["status"].startswith("OK")


def test_screenshots_show_the_seat_height_being_changed(chair):
    _, step = chair
    shots = {k: pixels(v) for k, v in step["screenshots"].items()}
    for name, image in shots.items():
        assert share_not_white(image) > 0.03, f"{name}: the view is (nearly) empty"
    assert not np.array_equal(shots["view_before"], shots["view_after"])
    assert not np.array_equal(shots["before"], shots["after"])
