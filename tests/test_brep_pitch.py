"""Rows of features inside an exact solid laid out at their pitch: a panel's 32 mm shelf-pin
holes widened or narrowed get more or fewer holes at 32 mm, inside the setbacks the first and
last keep, as the panel rebuilt at that width has them (real FreeCAD, imported into the venv)."""

import pytest

from tests.freecad_scripts.support import require_freecad

FreeCAD = require_freecad()
import Part  # noqa: E402

from SARWorkbench.brep import analyze_shape, resize_shape  # noqa: E402
from SARWorkbench.brep.pitch import feature_rows, pitch_count  # noqa: E402
from SARWorkbench.core import axis_maps  # noqa: E402

pytestmark = pytest.mark.freecad
V = FreeCAD.Vector

#: The panel: 720 x 400 x 18, two rows of ten blind holes (radius 2.5, 12 deep) at 32 mm,
#: centred along its width, 37 mm in from its front and back.
WIDTH, HOLES, PITCH, RADIUS, DEPTH, THICKNESS, INSET = 720.0, 10, 32.0, 2.5, 12.0, 18.0, 37.0
#: Within this share of the size change the result is the panel rebuilt.
WITHIN = 0.005


def panel(width=WIDTH, holes=HOLES, knobs=False):
    """The panel rebuilt at a width with a number of holes (or knobs standing on its top)."""
    board = Part.makeBox(width, 400.0, THICKNESS)
    start = (width - (holes - 1) * PITCH) / 2
    if knobs:
        pegs = [Part.makeCylinder(RADIUS, DEPTH, V(start + k * PITCH, y, THICKNESS)) for y in (INSET, 400.0 - INSET)
                for k in range(holes)]
        return board.fuse(pegs).removeSplitter()
    holes = [Part.makeCylinder(RADIUS, DEPTH, V(start + k * PITCH, y, THICKNESS - DEPTH))
             for y in (INSET, 400.0 - INSET) for k in range(holes)]
    return board.cut(Part.makeCompound(holes)).removeSplitter()


def fitting(width):
    """How many holes fit at 32 mm between the source's first and last hole's setbacks."""
    setback = (WIDTH - (HOLES - 1) * PITCH) / 2 - RADIUS
    return int((width - 2 * setback - 2 * RADIUS) // PITCH) + 1


def centres_x(shape):
    return sorted({round(f.Surface.Center.x, 6) for f in shape.Faces
                   if type(f.Surface).__name__ == "Cylinder" and f.Surface.Center.y < 200.0})


def lay_out(shape, width):
    analysis = analyze_shape(shape)
    (row,) = [p for p in analysis.analysis.patterns if p.source == "ranges"]
    assert row.count == HOLES and row.pitch == pytest.approx(PITCH)
    regular = resize_shape(shape, analysis, (width, None, None))
    replaced, laid = feature_rows(shape, regular, analysis.analysis, axis_maps(analysis.analysis, (width, None, None)),
                                  [row])
    return regular, replaced, laid


@pytest.mark.parametrize("width", [1000.0, 600.0, 740.0])
def test_holes_at_their_pitch_match_the_panel_rebuilt(width):
    regular, replaced, ((_, count, pitch),) = lay_out(panel(), width)
    assert count == fitting(width) and pitch == PITCH
    (out,) = replaced.values()
    assert out.isValid()
    out.check(True)  # FreeCAD's BOP check raises on a fault
    truth = panel(width, count)
    assert centres_x(out) == pytest.approx(centres_x(truth), abs=1e-6)
    assert out.BoundBox.XLength == pytest.approx(width, abs=1e-9)
    difference = truth.cut(out).Volume + out.cut(truth).Volume
    # as a slab of the size change across the panel's section: far below the 0.5% bar
    assert difference / (400.0 * THICKNESS) <= WITHIN * abs(width - WIDTH)
    assert out.Volume == pytest.approx(truth.Volume, rel=1e-9)
    # the regular resize kept ten holes
    assert len(centres_x(regular)) == HOLES


def test_knobs_standing_on_a_panel_are_added_as_well():
    regular, replaced, ((_, count, _),) = lay_out(panel(knobs=True), 1000.0)
    (out,) = replaced.values()
    truth = panel(1000.0, count, knobs=True)
    assert count == fitting(1000.0) and out.isValid()
    assert out.Volume == pytest.approx(truth.Volume, rel=1e-9)
    assert truth.cut(out).Volume + out.cut(truth).Volume <= 1e-6 * truth.Volume


def test_the_count_keeps_the_pitch_and_centres_the_row():
    assert pitch_count(5.0, 5.0, 32.0) == (1, 0.0)
    count, offset = pitch_count(100.0, 5.0, 32.0)
    assert count == 3 and offset == pytest.approx((100.0 - 64.0 - 5.0) / 2)
    # a span a float's noise short of one more element still takes it
    assert pitch_count(69.0 - 1e-9, 5.0, 32.0)[0] == 3


def test_features_that_are_not_copies_are_left_regular():
    board = Part.makeBox(WIDTH, 400.0, THICKNESS)
    # ten holes at 32 mm, every other one deeper: one pitch, two features
    holes = [Part.makeCylinder(RADIUS, DEPTH if k % 2 else DEPTH / 2, V(216.0 + 32.0 * k, 200.0, 0.0))
             for k in range(HOLES)]
    shape = board.cut(Part.makeCompound(holes)).removeSplitter()
    analysis = analyze_shape(shape)
    rows = [p for p in analysis.analysis.patterns if p.source == "ranges"]
    assert len(rows) == 1 and rows[0].count == HOLES  # one pitch, one length along x: one row
    regular = resize_shape(shape, analysis, (1000.0, None, None))
    replaced, laid = feature_rows(shape, regular, analysis.analysis,
                                  axis_maps(analysis.analysis, (1000.0, None, None)), rows)
    assert replaced == {} and laid[0][1] is None and "not copies of one feature" in laid[0][2]
