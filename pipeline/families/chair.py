"""Dining chair: a seat board on four square legs; the back legs rise as posts to a top rail.

What a size change does (the rule that makes the rebuilt chair the truth for a resize):

- width and depth: the seat grows between the legs, the top rail between the posts; the legs
  keep their section and rounded edges.
- height: the posts grow between the seat and the top rail; the seat height, the seat's
  thickness and the rail keep their size.
- seat height (a named dimension): the legs grow below the seat; everything above it moves up
  unchanged (the overall height grows by as much).
"""

from ..params import Family, Parameter
from .parts import box, fillet, fuse, place_at_origin, rounded_box, square_leg

#: Parts reach this far into their neighbours, so fusing never meets faces that only touch.
OVERLAP = 1.0
#: Radius of the legs' vertical edges, chamfer of their feet, radius of the seat's edges (mm).
LEG_RADIUS, FOOT_CHAMFER, SEAT_RADIUS = 5.0, 3.0, 5.0
#: The top rail: its thickness (y) and the radius of its rounded upper and lower edges (mm).
RAIL_THICKNESS, RAIL_RADIUS = 25.0, 10.0

PARAMETERS = (
    Parameter("width", 450, 380, 560, "overall width, outer faces of the legs"),
    Parameter("depth", 500, 420, 600, "overall depth, front legs to the back of the posts"),
    Parameter("height", 900, 800, 1050, "overall height: floor to the top of the back"),
    Parameter("seat_height", 460, 420, 500, "floor to the top of the seat"),
    Parameter("seat_thickness", 30, 20, 40, "thickness of the seat board"),
    Parameter("leg_size", 40, 30, 50, "side of each square leg and post"),
    Parameter("rail_height", 70, 60, 80, "height of the top rail between the posts"),
)


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    seat, t, leg, rail = p["seat_height"], p["seat_thickness"], p["leg_size"], p["rail_height"]
    under = seat - t
    parts = [rounded_box((0, 0, under), (w, d - leg + OVERLAP, seat), SEAT_RADIUS)]
    for x in (0.0, w - leg):
        for y, top in ((0.0, under + OVERLAP), (d - leg, h)):
            parts.append(square_leg(x, y, leg, top, LEG_RADIUS, FOOT_CHAMFER))
    y0 = d - leg / 2 - RAIL_THICKNESS / 2
    top_rail = box((leg - OVERLAP, y0, h - rail), (w - leg + OVERLAP, y0 + RAIL_THICKNESS, h))
    parts.append(fillet(top_rail, RAIL_RADIUS, along="x"))
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("chair", "a dining chair: a seat on four legs, the back legs rising to a top rail",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip())
