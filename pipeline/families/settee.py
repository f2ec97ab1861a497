"""Settee: a sofa with box arms, a seat cushion with a rounded front and a plain back, on a
plinth with leaning sides and four square legs.

What a size change does (the rule that makes the rebuilt settee the truth for a resize):

- width: the seat cushion, the back and the plinth grow between the arms; the arms keep their
  width and rounded tops, the legs their section.
- depth: the seat cushion, the arms and the plinth grow between the front and the back; the
  back keeps its thickness, every rounded edge its radius.
- height: the back grows above the arms; the seat and arm heights, the cushion, the plinth and
  the legs keep their size.
- seat height (a named dimension): the legs grow; everything above them moves up unchanged
  (the arms and the overall height rise by as much).
"""

from .. import tol
from ..params import Family, Parameter
from .parts import box, fillet, fuse, place_at_origin, square_leg, tapered_box

#: Parts reach this far into their neighbours, so fusing never meets faces that only touch.
OVERLAP = 1.0
#: Height of the plinth under the cushion and how far its sides lean in at the bottom (mm).
PLINTH_HEIGHT, PLINTH_LEAN = 120.0, 8.0
#: Legs: side, inset from the plinth's edges, radius of the vertical edges, foot chamfer (mm).
LEG_SIZE, LEG_INSET, LEG_RADIUS, FOOT_CHAMFER = 50.0, 30.0, 5.0, 3.0
#: Radius of the back's rounded top edges (mm).
BACK_RADIUS = 40.0

PARAMETERS = (
    Parameter("width", 2000, 1600, 2600, "overall width, arm to arm"),
    Parameter("depth", 850, 750, 1000, "overall depth, front to the back"),
    Parameter("height", 850, 750, 1000, "overall height: floor to the top of the back"),
    Parameter("seat_height", 440, 400, 480, "floor to the top of the seat cushion"),
    Parameter("arm_rise", 180, 150, 220, "from the seat to the top of the arms"),
    Parameter("arm_width", 150, 120, 200, "width of each arm"),
    Parameter("back_thickness", 180, 150, 220, "thickness of the back"),
    Parameter("cushion_thickness", 150, 120, 180, "thickness of the seat cushion"),
)


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    seat, arm, bt, ct = p["seat_height"], p["arm_width"], p["back_thickness"], p["cushion_thickness"]
    plinth_top = seat - ct
    leg_top = plinth_top - PLINTH_HEIGHT
    arm_top = seat + p["arm_rise"]
    parts = [tapered_box((0, 0, leg_top), (w, d, plinth_top), PLINTH_LEAN)]
    for x0 in (0.0, w - arm):
        block = box((x0, 0, plinth_top - OVERLAP), (x0 + arm, d, arm_top))
        parts.append(fillet(block, 0.3 * arm, along="y", where=lambda c: abs(c.z - arm_top) < tol.ON_PLANE_MM))
    back = box((arm - OVERLAP, d - bt, plinth_top - OVERLAP), (w - arm + OVERLAP, d, h))
    parts.append(fillet(back, BACK_RADIUS, along="x", where=lambda c: abs(c.z - h) < tol.ON_PLANE_MM))
    cushion = box((arm - OVERLAP, 0, plinth_top - OVERLAP), (w - arm + OVERLAP, d - bt + OVERLAP, seat))
    parts.append(fillet(cushion, 0.45 * ct, along="x", where=lambda c: abs(c.y) < tol.ON_PLANE_MM))
    for x in (LEG_INSET, w - LEG_INSET - LEG_SIZE):
        for y in (LEG_INSET, d - LEG_INSET - LEG_SIZE):
            parts.append(square_leg(x, y, LEG_SIZE, leg_top + OVERLAP, LEG_RADIUS, FOOT_CHAMFER))
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("settee", "a sofa with box arms, a seat cushion and a plain back, on a plinth and legs",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip())
