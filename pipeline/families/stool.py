"""Stool: a square seat with rounded corners and edges on four legs joined by stretchers.

What a size change does (the rule that makes the rebuilt stool the truth for a resize):

- width and depth: the seat and the stretchers grow between the legs; the legs keep their
  section and rounded edges, the seat its corner radius and its overhang past the legs.
- height: the legs grow above and below the stretchers in proportion to their lengths, so
  the stretchers stay at the same share of the leg's free length (``stretcher_position``);
  the seat's thickness, the stretchers' section and the legs' rounded feet keep their size.
"""

from .. import tol
from ..params import Family, Parameter
from .parts import box, fillet, fuse, place_at_origin, rounded_box

#: Parts reach this far into the seat or the legs, so fusing never meets faces that only touch.
OVERLAP = 1.0

PARAMETERS = (
    Parameter("width", 400, 300, 600, "overall width: seat size along x"),
    Parameter("depth", 400, 300, 600, "overall depth: seat size along y"),
    Parameter("height", 450, 350, 800, "overall height: floor to top of the seat (800 is a bar stool)"),
    Parameter("seat_thickness", 30, 20, 40, "thickness of the seat"),
    Parameter("corner_radius", 20, 10, 30, "radius of the seat's corners seen from above"),
    Parameter("edge_radius", 5, 3, 8, "radius of the seat's rounded top and bottom edges"),
    Parameter("leg_size", 35, 25, 40, "side of each square leg"),
    Parameter("leg_inset", 25, 15, 35, "from the seat's edge to the outer faces of the legs"),
    Parameter("stretcher_size", 20, 15, 25, "side of the square stretchers between the legs"),
    Parameter("stretcher_position", 0.35, 0.25, 0.6,
              "height of the stretchers as a share of the leg below the seat", "ratio"),
)

#: Radius of the legs' and stretchers' rounded edges (mm).
LEG_RADIUS = 4.0


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    t, leg, inset = p["seat_thickness"], p["leg_size"], p["leg_inset"]
    s = p["stretcher_size"]
    seat_bottom = h - t
    seat = rounded_box((0, 0, seat_bottom), (w, d, h), p["corner_radius"], along="z")
    seat = fillet(seat, p["edge_radius"], where=lambda c: abs(c.z - h) < tol.ON_PLANE_MM or abs(c.z - seat_bottom) < tol.ON_PLANE_MM)
    parts = [seat]
    # the stretchers sit at a share of the leg between its rounded foot and the seat
    foot = LEG_RADIUS
    free = seat_bottom - foot - s
    z0 = foot + p["stretcher_position"] * free
    xs = (inset, w - inset - leg)
    ys = (inset, d - inset - leg)
    for x in xs:
        for y in ys:
            post = box((x, y, 0), (x + leg, y + leg, seat_bottom + OVERLAP))
            post = fillet(post, LEG_RADIUS, along="z")
            parts.append(fillet(post, LEG_RADIUS, where=lambda c: abs(c.z) < tol.ON_PLANE_MM))
    centre = leg / 2 - s / 2
    for y in ys:  # along x, between the legs
        bar = box((xs[0] + leg / 2, y + centre, z0), (xs[1] + leg / 2, y + centre + s, z0 + s))
        parts.append(fillet(bar, LEG_RADIUS, along="x"))
    for x in xs:  # along y
        bar = box((x + centre, ys[0] + leg / 2, z0), (x + centre + s, ys[1] + leg / 2, z0 + s))
        parts.append(fillet(bar, LEG_RADIUS, along="y"))
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("stool", "a square seat with rounded corners on four legs with stretchers",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip())
