"""Armrest: the arm of a modular sofa (the paper's Figure 9), a block with a rolled top and
rounded ends.

What a size change does (the rule that makes the rebuilt armrest the truth for a resize):

- width: the flat strip on top between the two rolled edges grows; the rolls keep their
  radius.
- depth: the straight run between the rounded front and back ends grows; the ends keep their
  radius.
- height: the straight sides grow between the rounded bottom edges and the rolled top, which
  keep their radius.
"""

from .. import tol
from ..params import Family, Parameter
from .parts import box, fillet, place_at_origin

PARAMETERS = (
    Parameter("width", 180, 140, 260, "overall width: thickness of the arm along x"),
    Parameter("depth", 850, 600, 1100, "overall depth, front to back"),
    Parameter("height", 620, 500, 750, "overall height: floor to top of the roll"),
    Parameter("roll_radius", 60, 40, 65, "radius of the two rolled edges along the top"),
    Parameter("end_radius", 25, 15, 30, "radius of the rounded edges of the front and back ends"),
)


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    solid = fillet(box((0, 0, 0), (w, d, h)), p["roll_radius"], along="y", where=lambda c: abs(c.z - h) < tol.ON_PLANE_MM)
    solid = fillet(solid, p["end_radius"], where=lambda c: abs(c.y) < tol.ON_PLANE_MM or abs(c.y - d) < tol.ON_PLANE_MM)
    return place_at_origin(solid, (w, d, h))


FAMILY = Family("armrest", "the arm of a modular sofa: a rolled top and rounded ends",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip())
