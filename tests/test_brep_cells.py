"""The exact resize cut once (CellResizer): the same solids as the staged resize, without cutting
again for each size; what a catalogue's STEP variants run."""

import pytest

from tests.freecad_scripts.support import require_freecad

FreeCAD = require_freecad()

from SARWorkbench.brep import analyze_shape  # noqa: E402
from SARWorkbench.brep.cells import CellResizer  # noqa: E402
from SARWorkbench.brep.resize import ShapeResizer  # noqa: E402
from SARWorkbench.core import ResizeError  # noqa: E402
from tests.freecad_scripts import furniture  # noqa: E402

pytestmark = pytest.mark.freecad

#: As in test_brep_resize: far below what a wrong cut or a lost prism would make.
VOLUME_RTOL = 1e-9
LENGTH_TOL = 1e-9


def bounds(shape):
    box = shape.BoundBox
    return (box.XMin, box.YMin, box.ZMin, box.XMax, box.YMax, box.ZMax)


def surface_kinds(shape):
    return sorted(type(f.Surface).__name__ for f in shape.Faces)


def assert_same_solid(made, staged):
    assert made.isValid() and len(made.Solids) == len(staged.Solids)
    assert made.Volume == pytest.approx(staged.Volume, rel=VOLUME_RTOL)
    assert bounds(made) == pytest.approx(bounds(staged), abs=1e-6)
    # the source's faces, no more and no fewer: cut faces merged back, seams kept
    assert surface_kinds(made) == surface_kinds(staged)


@pytest.mark.parametrize("make, sizes", [
    (lambda: furniture.sofa(), [(2200.0, 950.0, 900.0), (1500.0, 800.0, 760.0), (2600.0, 900.0, 800.0)]),
    (lambda: furniture.bench(), [(1500.0, 450.0, 500.0), (900.0, 380.0, 400.0)]),
    (lambda: furniture.rounded_box(100.0, 60.0, 40.0, 5.0), [(140.0, 80.0, 30.0), (60.0, 30.0, 60.0)]),
])
def test_cut_once_gives_the_staged_solid_at_every_size(make, sizes):
    shape = make()
    analysis = analyze_shape(shape)
    cells, staged = CellResizer(shape, analysis), ShapeResizer(shape, analysis)
    for size in sizes:
        made = cells.resize(size)
        assert_same_solid(made, staged.resize(size))
        assert (made.BoundBox.XLength, made.BoundBox.YLength, made.BoundBox.ZLength) == pytest.approx(size, abs=LENGTH_TOL)
    assert cells.num_fallbacks == 0  # every size came from the cells, none the staged way
    # the face order is the source's, as the staged resize keeps it (references to faces hold)
    assert [type(f.Surface).__name__ for f in made.Faces] == [type(f.Surface).__name__ for f in shape.Faces]


def test_separate_solids_and_one_axis_and_refusals():
    seat = furniture.rounded_box(1200.0, 400.0, 40.0, 8.0, (0.0, 0.0, 400.0))
    legs = [furniture.rounded_box(40.0, 40.0, 400.0, 4.0, (x, y, 0.0)) for x in (0.0, 1160.0) for y in (0.0, 360.0)]
    import Part

    shape = Part.makeCompound([seat, *legs])
    analysis = analyze_shape(shape)
    cells, staged = CellResizer(shape, analysis, keep_face_order=False), ShapeResizer(shape, analysis)
    for size in [(1600.0, 500.0, 500.0), (1600.0, None, None), (900.0, 450.0, None)]:
        assert_same_solid(cells.resize(size), staged.resize(size))
    with pytest.raises(ResizeError):
        cells.resize((1.0, None, None))  # below the minimum: refused as the staged resize does
