"""Table: a top with rounded corners, a rounded upper edge and a chamfered lower edge, on four
square legs with chamfered feet, joined under the top by an apron.

What a size change does (the rule that makes the rebuilt table the truth for a resize):

- width and depth: the top and the apron grow between the legs; the legs keep their section,
  the top its corner radius, edge profile and overhang past the legs.
- height: the legs grow below the apron; the top's thickness, the apron's height and the
  chamfered feet keep their size.
"""

from .. import tol
from ..params import Family, Parameter
from .parts import box, chamfer, fillet, fuse, place_at_origin

#: Parts reach this far into the top or the legs, so fusing never meets faces that only touch.
OVERLAP = 1.0
#: Apron boards: thickness, setback from the legs' outer faces, radius of their lower edges.
APRON_THICKNESS, APRON_SETBACK, APRON_RADIUS = 20.0, 10.0, 3.0
#: Radius of the legs' vertical edges and size of the chamfer round their feet (mm).
LEG_RADIUS, FOOT_CHAMFER = 6.0, 4.0  # OCC chamfers a rounded corner only when smaller
#: Chamfer of the top's lower edge (mm).
TOP_CHAMFER = 3.0

PARAMETERS = (
    Parameter("width", 1600, 1000, 2400, "overall width: length of the top along x"),
    Parameter("depth", 900, 700, 1200, "overall depth: the top along y"),
    Parameter("height", 750, 650, 800, "overall height: floor to top surface"),
    Parameter("top_thickness", 30, 20, 40, "thickness of the top"),
    Parameter("corner_radius", 40, 10, 60, "radius of the top's corners seen from above"),
    Parameter("edge_radius", 5, 3, 8, "radius of the top's rounded upper edge"),
    Parameter("leg_size", 60, 45, 80, "side of each square leg"),
    Parameter("leg_inset", 40, 25, 80, "from the top's edge to the outer faces of the legs"),
    Parameter("apron_height", 80, 60, 100, "height of the apron boards under the top"),
)


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    t, leg, inset, apron = p["top_thickness"], p["leg_size"], p["leg_inset"], p["apron_height"]
    under = h - t
    top = fillet(box((0, 0, under), (w, d, h)), p["corner_radius"], along="z")
    top = fillet(top, p["edge_radius"], where=lambda c: abs(c.z - h) < tol.ON_PLANE_MM)
    top = chamfer(top, TOP_CHAMFER, where=lambda c: abs(c.z - under) < tol.ON_PLANE_MM)
    parts = [top]
    xs = (inset, w - inset - leg)
    ys = (inset, d - inset - leg)
    for x in xs:
        for y in ys:
            post = fillet(box((x, y, 0), (x + leg, y + leg, under + OVERLAP)), LEG_RADIUS, along="z")
            parts.append(chamfer(post, FOOT_CHAMFER, where=lambda c: abs(c.z) < tol.ON_PLANE_MM))
    z0, z1 = under - apron, under + OVERLAP
    for y, outer in ((ys[0], ys[0] + APRON_SETBACK), (ys[1], ys[1] + leg - APRON_SETBACK - APRON_THICKNESS)):
        board = box((xs[0] + leg / 2, outer, z0), (xs[1] + leg / 2, outer + APRON_THICKNESS, z1))
        parts.append(fillet(board, APRON_RADIUS, along="x", where=lambda c: c.z < z0 + tol.ON_PLANE_MM))
    for x, outer in ((xs[0], xs[0] + APRON_SETBACK), (xs[1], xs[1] + leg - APRON_SETBACK - APRON_THICKNESS)):
        board = box((outer, ys[0] + leg / 2, z0), (outer + APRON_THICKNESS, ys[1] + leg / 2, z1))
        parts.append(fillet(board, APRON_RADIUS, along="y", where=lambda c: c.z < z0 + tol.ON_PLANE_MM))
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("table", "a top with rounded corners on four square legs joined by an apron",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip())
