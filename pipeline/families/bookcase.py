"""Bookcase: two sides, a top, a bottom board and evenly spaced shelves with chamfered front
edges, a back panel, on four tapered feet.

What a size change does (the rule that makes the rebuilt bookcase the truth for a resize):

- width: the top, the shelves, the bottom board and the back panel grow between the sides;
  the sides, the feet and every rounded or chamfered edge keep their size.
- depth: the sides, top and shelves grow in depth; the shelves' setback from the front, the
  back panel, the chamfered back edges and the feet keep their size and their distance from the
  front and the back.
- height: the openings between the boards grow, all by the same amount, so the shelves stay
  evenly spaced; the boards' thickness, the feet and the edge profiles keep their size.
"""

from .. import tol
from ..params import Family, Parameter
from .parts import box, chamfer, fillet, fuse, place_at_origin, tapered_foot

#: Parts reach this far into their neighbours, so fusing never meets faces that only touch.
OVERLAP = 1.0
#: Radius of the rounded front edges of the sides and the top; chamfer of the shelves' front
#: edges (mm).
FRONT_RADIUS, SHELF_CHAMFER = 3.0, 3.0
#: Thickness of the back panel, and the chamfer of the back edges of sides and top, which
#: takes in the back panel so that it is a feature along the depth (mm).
BACK_PANEL = 8.0
BACK_CHAMFER = BACK_PANEL + 2.0
#: Feet: centre distance from the sides' outer faces and from front and back, diameters at
#: the top and at the floor (mm).
FOOT_X, FOOT_Y, FOOT_TOP, FOOT_BOTTOM = 25.0, 55.0, 40.0, 30.0

PARAMETERS = (
    Parameter("width", 800, 400, 1200, "overall width, side to side"),
    Parameter("depth", 300, 250, 450, "overall depth, front to back"),
    Parameter("height", 1800, 900, 2200, "overall height: floor to top"),
    Parameter("shelves", 4, 1, 6, "shelves between the bottom board and the top, evenly spaced", "count"),
    Parameter("board", 18, 16, 25, "thickness of the sides, top, bottom board and shelves"),
    Parameter("shelf_setback", 20, 10, 30, "shelves and bottom board behind the front of the sides"),
    Parameter("foot_height", 60, 40, 100, "height of the tapered feet"),
)


#: What the boards are cut from (the fused build is one solid; its cut list lists these).
BOARD_MATERIAL, BACK_MATERIAL, FOOT_MATERIAL = "oak veneered board", "hardboard", "beech"
#: The veneer's grain runs up the sides and across the top, the bottom board and the shelves.
GRAIN = {"side": "z", "top": "x", "bottom": "x", "shelf": "x"}
#: Banded edges: the sides' and the top's fronts, the shelves' chamfered fronts.
BANDING = {"side": ("front",), "top": ("front", "left", "right"), "bottom": ("front",), "shelf": ("front",)}


def boards(p):
    """The boards a workshop cuts for the bookcase, at their finished size before the edges are
    profiled, where they sit in the build (the fuse overlaps them by :data:`OVERLAP`).

    Returns
    -------
    list of (name, material, cadquery.Solid)
    """
    w, d, h = p["width"], p["depth"], p["height"]
    b, n, fh, setback = p["board"], int(p["shelves"]), p["foot_height"], p["shelf_setback"]
    under_top, inner_back = h - b, d - BACK_PANEL
    out = [("side L", BOARD_MATERIAL, box((0, 0, fh), (b, d, under_top))),
           ("side R", BOARD_MATERIAL, box((w - b, 0, fh), (w, d, under_top))),
           ("top", BOARD_MATERIAL, box((0, 0, under_top), (w, d, h)))]
    opening = (under_top - (fh + b) - n * b) / (n + 1)
    for k in range(n + 1):
        z0 = fh + k * (opening + b)
        out.append(("bottom" if k == 0 else "shelf", BOARD_MATERIAL, box((b, setback, z0), (w - b, inner_back, z0 + b))))
    out.append(("back", BACK_MATERIAL, box((b, inner_back, fh), (w - b, d, under_top))))
    for x in (FOOT_X, w - FOOT_X):
        for y in (FOOT_Y, d - FOOT_Y):
            out.append(("foot", FOOT_MATERIAL, tapered_foot((x, y), 0.0, fh, FOOT_BOTTOM, FOOT_TOP)))
    return out


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    b, n, fh, setback = p["board"], int(p["shelves"]), p["foot_height"], p["shelf_setback"]
    under_top = h - b
    inner_back = d - BACK_PANEL
    parts = []
    for x0, x1, outer in ((0.0, b, 0.0), (w - b, w, w)):
        side = box((x0, 0, fh), (x1, d, under_top + OVERLAP))
        side = fillet(side, FRONT_RADIUS, along="z", where=lambda c: abs(c.y) < tol.ON_PLANE_MM)
        side = chamfer(side, BACK_CHAMFER, along="z", where=lambda c, x=outer: abs(c.y - d) < tol.ON_PLANE_MM and abs(c.x - x) < tol.ON_PLANE_MM)
        parts.append(side)
    top = box((0, 0, under_top), (w, d, h))
    top = fillet(top, FRONT_RADIUS, where=lambda c: abs(c.y) < tol.ON_PLANE_MM)
    top = chamfer(top, BACK_CHAMFER, along="x", where=lambda c: abs(c.y - d) < tol.ON_PLANE_MM and abs(c.z - h) < tol.ON_PLANE_MM)
    parts.append(top)
    opening = (under_top - (fh + b) - n * b) / (n + 1)
    for k in range(n + 1):  # the bottom board, then the shelves
        z0 = fh + k * (opening + b)
        shelf = box((b - OVERLAP, setback, z0), (w - b + OVERLAP, inner_back + OVERLAP, z0 + b))
        parts.append(chamfer(shelf, SHELF_CHAMFER, along="x",
                             where=lambda c, z=z0 + b: abs(c.y - setback) < tol.ON_PLANE_MM and abs(c.z - z) < tol.ON_PLANE_MM))
    parts.append(box((b - OVERLAP, inner_back, fh), (w - b + OVERLAP, d, under_top + OVERLAP)))
    for x in (FOOT_X, w - FOOT_X):
        for y in (FOOT_Y, d - FOOT_Y):
            parts.append(tapered_foot((x, y), 0.0, fh + OVERLAP, FOOT_BOTTOM, FOOT_TOP))
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("bookcase", "an open bookcase with evenly spaced shelves on tapered feet",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip(), boards=boards, grain=GRAIN,
                banding=BANDING)
