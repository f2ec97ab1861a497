"""Slatted bench: slats laid across two end frames and two rails, separate parts, the slats
evenly spaced from the front edge to the back edge.

What a size change does (the rule that makes the rebuilt bench the truth for a resize):

- width: the slats and the rails grow in length; the end frames keep their thickness and the
  slats their overhang past them.
- depth: the slats keep their number and their size, the first stays at the front edge and the
  last at the back edge, and the gaps between them change all alike; the end frames grow in
  depth, the rails keep their section and their setback from the front and the back.
- height: the end frames grow below the rails; the rails and the slats keep their section.

Every part is its own solid (not fused): the slats are a row of congruent parts at one pitch.
"""

import cadquery as cq

from ..params import Family, Parameter
from .parts import box

#: End frames' thickness along x, rails' width (y) and height (z), slats' width (y) (mm).
FRAME, RAIL_WIDTH, RAIL_HEIGHT, SLAT_WIDTH = 40.0, 40.0, 60.0, 50.0
#: The slats overhang the end frames by this much, and the rails are set back from the frames'
#: front and back edges by RAIL_SETBACK (mm): no part's corner meets another's, so every part
#: stays its own for readers that merge vertices by position.
OVERHANG = 50.0
RAIL_SETBACK = 10.0

PARAMETERS = (
    Parameter("width", 1200, 800, 1800, "overall width: the slats' length along x"),
    Parameter("depth", 400, 350, 600, "overall depth: front edge of the first slat to the back of the last"),
    Parameter("height", 450, 380, 550, "overall height: floor to the top of the slats"),
    Parameter("slats", 6, 4, 6, "slats across the depth, evenly spaced", "count"),
    Parameter("slat_thickness", 25, 20, 30, "thickness of each slat"),
)


def parts(p):
    """The bench's parts: (name, material, cadquery.Solid), minimum corner at the origin."""
    w, d, h, n, t = p["width"], p["depth"], p["height"], int(p["slats"]), p["slat_thickness"]
    under = h - t
    inner = (OVERHANG + FRAME, w - OVERHANG - FRAME)
    out = [("frame L", "oak", box((OVERHANG, 0, 0), inner[0:1] + (d, under))),
           ("frame R", "oak", box((inner[1], 0, 0), (w - OVERHANG, d, under))),
           ("rail front", "oak", box((inner[0], RAIL_SETBACK, under - RAIL_HEIGHT),
                                     (inner[1], RAIL_SETBACK + RAIL_WIDTH, under))),
           ("rail back", "oak", box((inner[0], d - RAIL_SETBACK - RAIL_WIDTH, under - RAIL_HEIGHT),
                                    (inner[1], d - RAIL_SETBACK, under)))]
    pitch = (d - SLAT_WIDTH) / (n - 1)
    for k in range(n):
        out.append((f"slat {k + 1}", "oak", box((0, k * pitch, under), (w, k * pitch + SLAT_WIDTH, h))))
    return out


def build(p):
    return cq.Compound.makeCompound([solid for _, _, solid in parts(p)])


FAMILY = Family("slatted_bench", "slats on two end frames and two rails, separate parts: a row of slats",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].split("\n\nEvery part")[0].strip(), parts=parts)
