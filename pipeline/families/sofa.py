"""Sofa: rolled, slightly flared arms, seat and back cushions, a back with a rounded top, on
tapered feet.

What a size change does (the rule that makes the rebuilt sofa the truth for a resize):

- width: every seat cushion and the back cushion behind it grow by the same amount (each
  cushion's flat top stretches, its rounded edges do not); the arms keep their width and
  roll, the gaps between cushions and the feet keep their size.
- depth: the seat cushions, the platform under them and the arms grow in depth; the back,
  the back cushions, every rounded edge and the feet keep their size and their distance from
  the front and the back.
- height: the back and the back cushions grow above the arms; everything up to the top of
  the arms (feet, platform, seat cushions, arms: their outer faces lean outwards a little,
  so they are features along the height) and the rounded tops keep their size.
"""

import math

import cadquery as cq

from .. import tol
from ..params import Family, Parameter
from .parts import fillet, fuse, place_at_origin, prism_xz, rounded_box, tapered_foot

#: Parts reach this far into their neighbours, so fusing never meets faces that only touch.
OVERLAP = 1.0
#: Outward lean of the arms' outer faces (degrees): a flared arm, and a feature along z.
ARM_FLARE_DEG = 4.0
#: Radius of the rounded front edges of the arms and of the platform (mm).
FRONT_RADIUS, PLATFORM_RADIUS = 20.0, 15.0
#: Gap between neighbouring cushions and between cushions and arms (mm).
GAP = 4.0
#: Depth of the back cushions (mm); their top edges are rounded by nearly half of it.
BACK_CUSHION_DEPTH = 130.0
#: Front of the platform behind the front of the arms (mm).
PLATFORM_SETBACK = 20.0
#: Feet: centre distance from the front and the back (mm), diameters at top and at the floor.
FOOT_OFFSET, FOOT_TOP, FOOT_BOTTOM = 60.0, 50.0, 35.0

PARAMETERS = (
    Parameter("width", 2200, 1800, 3000, "overall width, arm to arm"),
    Parameter("depth", 900, 800, 1100, "overall depth, front of the arms to the back"),
    Parameter("height", 850, 780, 1000, "overall height: floor to top of the back"),
    Parameter("cushions", 3, 2, 4, "seats: seat cushions side by side, a back cushion behind each", "count"),
    Parameter("arm_width", 160, 120, 200, "width of each arm at its top"),
    Parameter("arm_height", 600, 550, 620, "floor to top of the arms"),
    Parameter("seat_height", 440, 400, 480, "floor to top of the seat cushions"),
    Parameter("cushion_thickness", 130, 100, 150, "thickness of the seat cushions"),
    Parameter("cushion_radius", 30, 20, 40, "radius of the seat cushions' rounded edges"),
    Parameter("back_thickness", 160, 120, 200, "thickness of the back"),
    Parameter("foot_height", 100, 60, 150, "height of the tapered feet"),
)


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    n = int(p["cushions"])
    arm, arm_top, fh = p["arm_width"], p["arm_height"], p["foot_height"]
    bt, rc = p["back_thickness"], p["cushion_radius"]
    platform_top = p["seat_height"] - p["cushion_thickness"]
    back_front = d - bt
    back_radius = 0.3 * bt
    back_cushion_top = h - back_radius - 5.0
    back_cushion_radius = 0.45 * BACK_CUSHION_DEPTH

    parts = [_arm(arm, arm_top, fh, back_front + OVERLAP)]
    parts.append(parts[0].mirror("YZ", cq.Vector(w / 2, 0, 0)))

    back = rounded_box((0, back_front, fh), (w, d, h), back_radius, along="x",
                       where=lambda c: abs(c.z - h) < tol.ON_PLANE_MM)
    parts.append(back)

    platform = rounded_box((arm - OVERLAP, PLATFORM_SETBACK, fh), (w - arm + OVERLAP, back_front + OVERLAP, platform_top),
                           PLATFORM_RADIUS, along="x", where=lambda c: abs(c.y - PLATFORM_SETBACK) < tol.ON_PLANE_MM)
    parts.append(platform)

    seat_front = PLATFORM_SETBACK - 10.0
    seat_back = back_front - BACK_CUSHION_DEPTH - GAP
    cushion_width = (w - 2 * arm - (n + 1) * GAP) / n
    bottom = platform_top - OVERLAP
    for k in range(n):
        x0 = arm + GAP + k * (cushion_width + GAP)
        x1 = x0 + cushion_width
        seat = rounded_box((x0, seat_front, bottom), (x1, seat_back, p["seat_height"]), rc,
                           where=lambda c: c.z > bottom + tol.ON_PLANE_MM)
        parts.append(seat)
        y1 = back_front + OVERLAP
        cushion = fillet(rounded_box((x0, seat_back + GAP, bottom), (x1, y1, back_cushion_top), rc, along="z",
                                     where=lambda c: c.y < y1 - tol.ON_PLANE_MM),
                         back_cushion_radius, where=lambda c: abs(c.z - back_cushion_top) < tol.ON_PLANE_MM and c.y < y1 - tol.ON_PLANE_MM)
        parts.append(cushion)

    for x in (arm / 2, w - arm / 2):
        for y in (FOOT_OFFSET, d - FOOT_OFFSET):
            parts.append(tapered_foot((x, y), 0.0, fh + OVERLAP, FOOT_BOTTOM, FOOT_TOP))
    return place_at_origin(fuse(*parts), (w, d, h))


def _arm(width, top, bottom, length):
    """The left arm: flared outer face, rolled top, rounded front; from y = 0 to length."""
    flare = (top - bottom) * math.tan(math.radians(ARM_FLARE_DEG))
    solid = prism_xz([(flare, bottom), (width, bottom), (width, top), (0.0, top)], 0.0, length)
    solid = fillet(solid, 0.45 * width, along="y", where=lambda c: abs(c.z - top) < tol.ON_PLANE_MM)
    return fillet(solid, FRONT_RADIUS, where=lambda c: abs(c.y) < tol.ON_PLANE_MM)


FAMILY = Family("sofa", "a sofa with seat and back cushions, rolled arms and tapered feet",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip())
