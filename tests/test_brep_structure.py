"""Exact solids keep their hardware and setbacks (real FreeCAD, imported into the venv)."""

import pytest

from tests.freecad_scripts.support import require_freecad

FreeCAD = require_freecad()
import Part  # noqa: E402

from SARWorkbench.brep import analyze_shape, resize_shape  # noqa: E402

pytestmark = pytest.mark.freecad
V = FreeCAD.Vector

#: Shelf-pin holes on the 32 mm system: diameter, depth, setback from the edges (mm).
PIN, DEPTH, SETBACK = 5.0, 12.0, 37.0


def cabinet_side(depth=400.0, thickness=18.0, height=700.0):
    """A side (x thickness, y depth, z height) with blind holes 37 mm from its front and back
    edges and midway, in rows of 16 on 32 mm centres."""
    side = Part.makeBox(thickness, depth, height)
    holes = [Part.makeCylinder(PIN / 2, DEPTH, V(thickness - DEPTH, y, 100 + 32 * k), V(1, 0, 0))
             for y in (SETBACK, depth / 2, depth - SETBACK) for k in range(16)]
    return side.cut(Part.makeCompound(holes)).removeSplitter()


def hole_centres_y(shape):
    """The y of each hole's axis (its cylindrical faces' centres), rounded to 1e-6 mm."""
    return sorted({round(face.Surface.Center.y, 6) for face in shape.Faces
                   if type(face.Surface).__name__ == "Cylinder"})


@pytest.mark.parametrize("depth", [300.0, 560.0])
def test_shelf_pin_rows_keep_their_setback_in_an_exact_solid(depth):
    shape = cabinet_side()
    assert hole_centres_y(shape) == [SETBACK, 200.0, 400.0 - SETBACK]
    out = resize_shape(shape, analyze_shape(shape), (None, depth, None))
    assert out.isValid() and len(out.Solids) == 1
    assert out.BoundBox.YLength == pytest.approx(depth, abs=1e-9)
    # the rows keep 37 mm from the front and the back edge; the middle row stays in the middle
    assert hole_centres_y(out) == pytest.approx([SETBACK, depth / 2, depth - SETBACK], abs=1e-6)
