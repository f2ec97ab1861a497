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

from .. import tol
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


#: The carcass' boards and the plinth's rails (the build fuses the carcass into one block; its
#: cut list lists the boards a workshop cuts for it), and the back panel's thickness (mm).
CARCASS_BOARD, BACK_PANEL = 18.0, 8.0
BOARD_MATERIAL, BACK_MATERIAL, KNOB_MATERIAL = "walnut veneered board", "hardboard", "brass"
#: The veneer's grain runs up the sides and the doors, across the top, the bottom and the plinth.
GRAIN = {"side": "z", "door": "z", "top": "x", "bottom": "x", "plinth front": "x", "plinth back": "x",
         "plinth end": "y"}
#: Banded edges: the doors all round, the top's front and ends, the carcass' front edges.
BANDING = {"door": ("left", "right", "top", "bottom"), "top": ("front", "left", "right"), "side": ("front",),
           "bottom": ("front",)}


def boards(p):
    """The boards a workshop cuts for the sideboard and its knobs (hardware), where they sit.

    Returns
    -------
    list of (name, material, cadquery.Solid)
    """
    w, d, h = p["width"], p["depth"], p["height"]
    n, dt, kp = int(p["doors"]), p["door_thickness"], p["knob_projection"]
    tt, ph, c = p["top_thickness"], p["plinth_height"], CARCASS_BOARD
    front, under_top = kp + dt, h - tt
    plinth_front = front + p["plinth_recess"]
    out = [("top", BOARD_MATERIAL, box((0, kp, under_top), (w, d, h))),
           ("side L", BOARD_MATERIAL, box((0, front, ph), (c, d, under_top))),
           ("side R", BOARD_MATERIAL, box((w - c, front, ph), (w, d, under_top))),
           ("bottom", BOARD_MATERIAL, box((c, front, ph), (w - c, d - BACK_PANEL, ph + c))),
           ("back", BACK_MATERIAL, box((c, d - BACK_PANEL, ph), (w - c, d, under_top))),
           ("plinth front", BOARD_MATERIAL, box((MARGIN, plinth_front, 0), (w - MARGIN, plinth_front + c, ph))),
           ("plinth back", BOARD_MATERIAL, box((MARGIN, d - c, 0), (w - MARGIN, d, ph)))]
    for side, x0 in (("L", MARGIN), ("R", w - MARGIN - c)):
        out.append((f"plinth end {side}", BOARD_MATERIAL, box((x0, plinth_front + c, 0), (x0 + c, d - c, ph))))
    door_width = (w - 2 * MARGIN - (n - 1) * GAP) / n
    z0, z1 = ph + MARGIN, under_top - MARGIN
    for k in range(n):
        x0 = MARGIN + k * (door_width + GAP)
        out.append((f"door {k + 1}", BOARD_MATERIAL, box((x0, kp, z0), (x0 + door_width, front, z1))))
    for k in range(n):
        x0 = MARGIN + k * (door_width + GAP)
        out.append((f"knob {k + 1}", KNOB_MATERIAL,
                    knob((x0 + door_width / 2, (z0 + z1) / 2), kp, p["knob_diameter"], kp)))
    return out


def build(p):
    w, d, h = p["width"], p["depth"], p["height"]
    n, dt, kp = int(p["doors"]), p["door_thickness"], p["knob_projection"]
    tt, ph = p["top_thickness"], p["plinth_height"]
    front = kp + dt  # the carcass' front face; door fronts at y = kp, knob fronts at y = 0
    under_top = h - tt
    top = fillet(box((0, kp, under_top), (w, d, h)), TOP_RADIUS, where=lambda c: abs(c.y - kp) < tol.ON_PLANE_MM)
    carcass = fillet(box((0, front, ph), (w, d, under_top + OVERLAP)), CARCASS_RADIUS, along="z")
    plinth_front = front + p["plinth_recess"]
    plinth = fillet(box((MARGIN, plinth_front, 0), (w - MARGIN, d, ph + OVERLAP)), DOOR_RADIUS, along="z")
    parts = [top, carcass, plinth]
    door_width = (w - 2 * MARGIN - (n - 1) * GAP) / n
    z0, z1 = ph + MARGIN, under_top - MARGIN
    for k in range(n):
        x0 = MARGIN + k * (door_width + GAP)
        door = fillet(box((x0, kp, z0), (x0 + door_width, front + OVERLAP, z1)), DOOR_RADIUS,
                      where=lambda c: abs(c.y - kp) < tol.ON_PLANE_MM)
        parts.append(door)
        parts.append(knob((x0 + door_width / 2, (z0 + z1) / 2), kp, p["knob_diameter"], kp))
    return place_at_origin(fuse(*parts), (w, d, h))


FAMILY = Family("sideboard", "a sideboard with doors, a knob centred on each, on a recessed plinth",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].strip(), boards=boards, grain=GRAIN,
                banding=BANDING)
