"""Bench: a seat board with rounded edges on panel legs, a beam under the seat.

What a size change does (the rule that makes the rebuilt bench the truth for a resize):

- width: the runs of seat and beam between the legs grow, all by the same amount; the legs
  (their thickness, rounded edges) and the seat's overhang past the end legs keep their size,
  the middle legs stay evenly spaced.
- depth: the seat and the leg panels grow in depth, half in front of and half behind the beam,
  which keeps its rounded section and stays centred; the legs' inset from the seat's front and
  back edges and every rounded edge keep their size.
- height: the legs grow below the beam; the seat board, the beam and the rounded feet keep
  their thickness.
"""

from .. import tol
from ..params import Family, Parameter
from .parts import box, fillet, fuse, place_at_origin, rounded_box

#: Distance of the leg panels from the seat's front and back edges (mm).
LEG_INSET_DEPTH = 20.0
#: The beam under the seat: width (y), height (z), and the radius of its rounded underside.
BEAM_WIDTH, BEAM_HEIGHT, BEAM_RADIUS = 40.0, 50.0, 15.0
#: Parts reach this far into the seat so that fusing never meets faces that merely touch.
OVERLAP = 1.0

PARAMETERS = (
    Parameter("width", 1200, 800, 2400, "overall width: seat length along x"),
    Parameter("depth", 380, 300, 500, "overall depth: seat depth along y"),
    Parameter("height", 450, 380, 550, "overall height: floor to top of the seat"),
    Parameter("seat_thickness", 40, 30, 60, "thickness of the seat board"),
    Parameter("leg_thickness", 40, 30, 60, "thickness of each leg panel along x"),
    Parameter("leg_inset", 60, 30, 70, "from each end of the seat to the outer face of the end leg"),
    Parameter("middle_legs", 1, 0, 1, "leg panels between the two end legs, evenly spaced", "count"),
    Parameter("edge_radius", 6, 3, 10, "radius of the rounded edges of seat and legs"),
)


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    t, lt, r = p["seat_thickness"], p["leg_thickness"], p["edge_radius"]
    seat_bottom = h - t
    parts = [rounded_box((0, 0, seat_bottom), (w, d, h), r)]
    n = 2 + int(p["middle_legs"])
    first, last = p["leg_inset"], w - p["leg_inset"] - lt
    for k in range(n):
        x0 = first + (last - first) * k / (n - 1)
        leg = box((x0, LEG_INSET_DEPTH, 0), (x0 + lt, d - LEG_INSET_DEPTH, seat_bottom + OVERLAP))
        leg = fillet(leg, r, along="z")
        leg = fillet(leg, r, where=lambda c: abs(c.z) < tol.ON_PLANE_MM)  # rounded feet
        parts.append(leg)
    y0 = d / 2 - BEAM_WIDTH / 2
    beam = box((first + lt / 2, y0, seat_bottom - BEAM_HEIGHT),
               (last + lt / 2, y0 + BEAM_WIDTH, seat_bottom + OVERLAP))
    beam = fillet(beam, BEAM_RADIUS, along="x", where=lambda c: c.z < seat_bottom - BEAM_HEIGHT + tol.ON_PLANE_MM)
    parts.append(beam)
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("bench", "a seat board on panel legs with a beam under the seat", PARAMETERS, build,
                __doc__.split("\n\n", 1)[1].strip())
