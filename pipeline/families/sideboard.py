"""Sideboard: a carcass with a row of doors, a knob centred on each door, a top with rounded
front edges, on a recessed plinth.

What a size change does (the rule that makes the rebuilt sideboard the truth for a resize):

- width: every door grows by the same amount and its knob stays at its centre, keeping its
  size; the gaps between doors, the rounded edges and the margins at the ends keep theirs.
- depth: the carcass, the top and the plinth grow in depth; doors, knobs, the plinth's recess
  and the rounded edges keep their size.
- height: the doors grow and their knobs stay at their centres; the top's thickness, the
  plinth's height and the rounded edges keep their size.
"""

from ..params import Family, Parameter
from .parts import box, fillet, fuse, knob, place_at_origin

#: Parts reach this far into their neighbours, so fusing never meets faces that only touch.
OVERLAP = 1.0
#: Gap between doors, and margin between the doors and the carcass' outline (mm).
GAP, MARGIN = 3.0, 3.0
#: Radius of the doors' and the plinth's rounded edges (the same, so that a plinth corner
#: lines up with the outer doors' rounded edge), of the carcass' vertical edges and of the
#: top's front edges (mm).
DOOR_RADIUS, CARCASS_RADIUS, TOP_RADIUS = 3.0, 3.0, 5.0

PARAMETERS = (
    Parameter("width", 1600, 1000, 2400, "overall width"),
    Parameter("depth", 450, 380, 550, "overall depth, knobs included"),
    Parameter("height", 800, 650, 1000, "overall height: floor to top"),
    Parameter("doors", 3, 2, 4, "doors side by side across the front", "count"),
    Parameter("door_thickness", 19, 16, 22, "thickness of the doors, which sit on the carcass' front"),
    Parameter("knob_diameter", 30, 20, 40, "diameter of each knob"),
    Parameter("knob_projection", 25, 20, 35, "how far each knob stands out of its door"),
    Parameter("top_thickness", 25, 18, 30, "thickness of the top"),
    Parameter("plinth_height", 50, 40, 60, "height of the plinth under the carcass"),
    Parameter("plinth_recess", 40, 20, 60, "plinth set back behind the carcass' front"),
)


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    n, dt, kp = int(p["doors"]), p["door_thickness"], p["knob_projection"]
    tt, ph = p["top_thickness"], p["plinth_height"]
    front = kp + dt  # the carcass' front face; door fronts at y = kp, knob fronts at y = 0
    under_top = h - tt
    top = fillet(box((0, kp, under_top), (w, d, h)), TOP_RADIUS, where=lambda c: abs(c.y - kp) < 1e-6)
    carcass = fillet(box((0, front, ph), (w, d, under_top + OVERLAP)), CARCASS_RADIUS, along="z")
    plinth_front = front + p["plinth_recess"]
    plinth = fillet(box((MARGIN, plinth_front, 0), (w - MARGIN, d, ph + OVERLAP)), DOOR_RADIUS, along="z")
    parts = [top, carcass, plinth]
    door_width = (w - 2 * MARGIN - (n - 1) * GAP) / n
    z0, z1 = ph + MARGIN, under_top - MARGIN
    for k in range(n):
        x0 = MARGIN + k * (door_width + GAP)
        door = fillet(box((x0, kp, z0), (x0 + door_width, front + OVERLAP, z1)), DOOR_RADIUS,
                      where=lambda c: abs(c.y - kp) < 1e-6)
        parts.append(door)
        parts.append(knob((x0 + door_width / 2, (z0 + z1) / 2), kp, p["knob_diameter"], kp))
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("sideboard", "a sideboard with doors, a knob centred on each, on a recessed plinth",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip())
