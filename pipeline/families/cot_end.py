"""Cot end: two square posts joined by a top and a bottom rail, round spindles between the
rails, evenly spaced; separate parts.

What a size change does (the rule that makes the rebuilt cot end the truth for a resize):

- width: the rails grow between the posts; the spindles keep their number and their section
  and every gap (post to spindle, spindle to spindle) changes alike. Kept at their pitch
  instead (``sar resize --patterns pitch``), the spindles are as many as fit at the base
  build's spacing (:func:`pitch_count`), the gaps again all alike.
- depth: the posts and the rails grow in depth; the spindles keep their round section, centred.
- height: the posts grow below and above the bottom rail in proportion (``rail_position``), the
  spindles grow between the rails; the rails keep their section, and the posts' tops above the
  top rail (``POST_TOP``) their length.

Every part is its own solid (not fused): the spindles are a row of congruent parts at one pitch.
"""

import cadquery as cq

from ..params import Family, Parameter
from .parts import box

#: The posts' side along x, the rails' height, the spindles' diameter (mm).
POST, RAIL, SPINDLE = 50.0, 60.0, 24.0
#: The posts rise this far above the top rail (mm): no rail's corner meets a post's, so every
#: part stays its own (and closed) for readers that merge vertices by position.
POST_TOP = 30.0

PARAMETERS = (
    Parameter("width", 1200, 900, 1600, "overall width: post to post along x"),
    Parameter("depth", 50, 40, 70, "overall depth: the posts' and the rails' depth along y"),
    Parameter("height", 900, 700, 1100, "overall height: floor to the top of the posts"),
    Parameter("spindles", 9, 3, 15, "spindles between the posts, evenly spaced", "count"),
    Parameter("rail_position", 0.3, 0.2, 0.4,
              "height of the bottom rail as a share of the posts' length outside the rails", "ratio"),
)


def gap(p):
    """The free space between neighbouring spindles (and between a post and a spindle), mm."""
    n = int(p["spindles"])
    return (p["width"] - 2 * POST - n * SPINDLE) / (n + 1)


def pitch_count(width, base):
    """How many spindles a cot end of this width holds at the base build's spacing: the count
    whose equal gaps come nearest the base's (the rule of ``patterns="pitch"``)."""
    spacing = gap(base)
    return max(1, int(round((width - 2 * POST - spacing) / (SPINDLE + spacing))))


def parts(p):
    """The cot end's parts: (name, material, cadquery.Solid), minimum corner at the origin."""
    w, d, h, n = p["width"], p["depth"], p["height"], int(p["spindles"])
    free = h - POST_TOP - 2 * RAIL
    bottom = p["rail_position"] * free
    top = h - POST_TOP - RAIL  # the top rail's underside
    out = [("post L", "beech", box((0, 0, 0), (POST, d, h))),
           ("post R", "beech", box((w - POST, 0, 0), (w, d, h))),
           ("rail top", "beech", box((POST, 0, top), (w - POST, d, top + RAIL))),
           ("rail bottom", "beech", box((POST, 0, bottom), (w - POST, d, bottom + RAIL)))]
    space = gap(p)
    for k in range(n):
        x = POST + space * (k + 1) + SPINDLE * (k + 0.5)
        out.append((f"spindle {k + 1}", "beech",
                    cq.Solid.makeCylinder(SPINDLE / 2, top - (bottom + RAIL),
                                          cq.Vector(x, d / 2, bottom + RAIL), cq.Vector(0, 0, 1))))
    return out


def build(p):
    return cq.Compound.makeCompound([solid for _, _, solid in parts(p)])


FAMILY = Family("cot_end", "a cot end: posts, rails and round spindles, separate parts: a row of spindles",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].split("\n\nEvery part")[0].strip(), parts=parts)
