"""Bed: a mattress with rounded edges on a frame with leaning sides, on four square legs,
with a headboard at the back that stands on the floor.

What a size change does (the rule that makes the rebuilt bed the truth for a resize):

- width and depth: the mattress, the frame and the headboard grow between the legs; the legs
  keep their section and place at the corners, every rounded edge its radius.
- height: the headboard grows above the mattress; the sleeping height, the mattress, the
  frame and the legs keep their size.
- sleeping height (a named dimension): the legs grow; the frame and the mattress move up
  unchanged, the headboard grows below them (the overall height rises by as much).
"""

from .. import tol
from ..params import Family, Parameter
from .parts import box, fillet, fuse, place_at_origin, square_leg, tapered_box

#: Parts reach this far into their neighbours, so fusing never meets faces that only touch.
OVERLAP = 1.0
#: How far the frame's sides lean in at the bottom, and the mattress' inset from its edges (mm).
FRAME_LEAN, MATTRESS_INSET = 10.0, 20.0
#: Radius of the mattress' vertical edges (its upper and lower edges round by 0.45 of its
#: thickness, so its sides are features along the height: a mattress keeps its thickness).
MATTRESS_CORNER = 50.0
#: Legs: side, inset from the frame's edges, radius of the vertical edges, foot chamfer (mm).
LEG_SIZE, LEG_INSET, LEG_RADIUS, FOOT_CHAMFER = 60.0, 30.0, 5.0, 3.0
#: Radius of the headboard's rounded top edges, as a share of its thickness.
HEADBOARD_ROUND = 0.3

PARAMETERS = (
    Parameter("width", 1600, 900, 2000, "overall width, side to side"),
    Parameter("depth", 2100, 2000, 2300, "overall depth, foot end to the back of the headboard"),
    Parameter("height", 1000, 850, 1200, "overall height: floor to the top of the headboard"),
    Parameter("sleeping_height", 500, 400, 600, "floor to the top of the mattress"),
    Parameter("mattress_thickness", 200, 150, 250, "thickness of the mattress"),
    Parameter("frame_height", 150, 100, 200, "height of the frame under the mattress"),
    Parameter("headboard_thickness", 50, 30, 70, "thickness of the headboard"),
)


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    top, mt, fh, hb = p["sleeping_height"], p["mattress_thickness"], p["frame_height"], p["headboard_thickness"]
    frame_top = top - mt
    leg_top = frame_top - fh
    front = d - hb
    parts = [tapered_box((0, 0, leg_top), (w, front + OVERLAP, frame_top), FRAME_LEAN)]
    mattress = box((MATTRESS_INSET, MATTRESS_INSET, frame_top - OVERLAP), (w - MATTRESS_INSET, front + OVERLAP, top))
    mattress = fillet(mattress, MATTRESS_CORNER, along="z", where=lambda c: c.y < front - tol.ON_PLANE_MM)
    bottom = frame_top - OVERLAP
    mattress = fillet(mattress, 0.45 * mt, where=lambda c: (abs(c.z - top) < tol.ON_PLANE_MM or abs(c.z - bottom) < tol.ON_PLANE_MM)
                      and c.y < front - tol.ON_PLANE_MM)
    parts.append(mattress)
    headboard = box((0, front, 0), (w, d, h))
    parts.append(fillet(headboard, HEADBOARD_ROUND * hb, along="x", where=lambda c: abs(c.z - h) < tol.ON_PLANE_MM))
    for x in (LEG_INSET, w - LEG_INSET - LEG_SIZE):
        for y in (LEG_INSET, front - LEG_INSET - LEG_SIZE):
            parts.append(square_leg(x, y, LEG_SIZE, leg_top + OVERLAP, LEG_RADIUS, FOOT_CHAMFER))
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("bed", "a bed: a mattress on a frame and four legs, a headboard standing on the floor",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip())
