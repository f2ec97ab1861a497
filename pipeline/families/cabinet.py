"""Cabinet: a carcass of separate boards (two sides, a top, a bottom, shelves, a back panel),
two overlay doors, on four round feet. Not fused: every board is its own solid, as a workshop
cuts it, so the cut list of a resized cabinet is the list of its boards.

What a size change does (the rule that makes the rebuilt cabinet the truth for a resize):

- width: the top, the bottom, the shelves and the back grow by the change, each door by half of
  it; the sides, the door gaps, the overhangs and the feet (a fixed distance from the sides)
  keep their size, and every board keeps its thickness.
- depth: the sides, the top, the bottom and the shelves grow in depth; doors, feet, the back
  panel and the top's overhang keep theirs.
- height: the sides, the back and the doors grow and the shelves stay evenly spaced; the feet,
  the top and the bottom keep their size.

Boards meet face to face, never corner on corner: readers that merge vertices by position
(trimesh, FreeCAD) still see each board as its own closed part.
"""

import cadquery as cq

from ..params import Family, Parameter
from .parts import box, exact_bounds, tapered_foot

#: The doors' thickness and the top's overhang over the doors' front and the sides (mm).
DOOR_THICKNESS, OVERHANG = 16.0, 20.0
#: The back panel's thickness and its clearance to the sides (cut a little narrow to fit, mm).
BACK_THICKNESS, BACK_CLEARANCE = 8.0, 2.0
#: The bottom and the shelves stand back this far behind the sides' front (mm).
SETBACK = 2.0
#: The gap around the doors (mm).
DOOR_GAP = 3.0
#: Round feet: height, diameter, centre's distance from the sides' inner faces and from the
#: bottom board's front and back (mm).
FOOT_HEIGHT, FOOT_DIAMETER, FOOT_INSET = 40.0, 40.0, 40.0
#: The feet narrow to the floor to this diameter (mm).
FOOT_BOTTOM = 30.0

BOARD_MATERIAL, BACK_MATERIAL, FOOT_MATERIAL = "oak veneered board", "hardboard", "beech"

#: The materials' colours (r, g, b in 0..1), written with each part's product in a STEP.
COLORS = {BOARD_MATERIAL: (0.78, 0.62, 0.42), BACK_MATERIAL: (0.45, 0.33, 0.22), FOOT_MATERIAL: (0.85, 0.72, 0.55)}

#: The veneer's grain: up the sides and the doors (however wide a door gets), across the
#: top, the bottom and the shelves. The hardboard back has none.
GRAIN = {"side": "z", "door": "z", "top": "x", "bottom": "x", "shelf": "x"}
#: Edges banded with veneer: what shows once the cabinet stands (the top's front and ends, the
#: boards' front edges, a door all round).
BANDING = {"side": ("front",), "top": ("front", "left", "right"), "bottom": ("front",), "shelf": ("front",),
           "door": ("left", "right", "top", "bottom")}

PARAMETERS = (
    Parameter("width", 900, 600, 1600, "overall width: the top, end to end"),
    Parameter("depth", 450, 350, 600, "overall depth: the top, front to back"),
    Parameter("height", 800, 600, 1400, "overall height: floor to top"),
    Parameter("shelves", 1, 0, 3, "shelves between the bottom and the top, evenly spaced", "count"),
    Parameter("board", 18, 16, 25, "thickness of the sides, top, bottom and shelves"),
)


def parts(p):
    """The cabinet's parts, in a fixed order.

    Returns
    -------
    list of (name, material, cadquery.Solid)
        Minimum corner of the whole at the origin, sizes in mm.
    """
    w, d, h, b, n = p["width"], p["depth"], p["height"], p["board"], int(p["shelves"])
    front = OVERHANG                              # the sides' front face; doors before it
    inner = (OVERHANG + b, w - OVERHANG - b)      # x between the sides
    base = FOOT_HEIGHT                            # underside of the sides and the bottom
    out = [
        ("side L", BOARD_MATERIAL, box((OVERHANG, front, base), (OVERHANG + b, d, h - b))),
        ("side R", BOARD_MATERIAL, box((w - OVERHANG - b, front, base), (w - OVERHANG, d, h - b))),
        ("top", BOARD_MATERIAL, box((0, 0, h - b), (w, d, h))),
    ]
    # the openings are equal up to the doors' top edge (the gap under the top keeps its size)
    opening = (h - b - DOOR_GAP - (base + b) - n * b) / (n + 1)
    shelf_y = (front + SETBACK, d - BACK_THICKNESS)
    for k in range(n + 1):  # the bottom, then the shelves
        z0 = base + k * (opening + b)
        out.append(("bottom" if k == 0 else f"shelf {k}", BOARD_MATERIAL,
                    box((inner[0], shelf_y[0], z0), (inner[1], shelf_y[1], z0 + b))))
    out.append(("back", BACK_MATERIAL, box((inner[0] + BACK_CLEARANCE, d - BACK_THICKNESS, base),
                                           (inner[1] - BACK_CLEARANCE, d, h - b))))
    middle = w / 2
    for side, x0, x1 in (("L", OVERHANG + DOOR_GAP, middle - DOOR_GAP / 2),
                         ("R", middle + DOOR_GAP / 2, w - OVERHANG - DOOR_GAP)):
        out.append((f"door {side}", BOARD_MATERIAL,
                    box((x0, front - DOOR_THICKNESS, base), (x1, front, h - b - DOOR_GAP))))
    for x, turn in ((inner[0] + FOOT_INSET, 0.0), (inner[1] - FOOT_INSET, 180.0)):
        for y in (shelf_y[0] + FOOT_INSET, shelf_y[1] - FOOT_INSET):
            number = sum(name.startswith("foot") for name, _, _ in out) + 1
            foot = tapered_foot((x, y), 0.0, base, FOOT_BOTTOM, FOOT_DIAMETER)
            # the right feet turned half round: their circles' seam, where the mesher always
            # puts a vertex, faces the middle as the left feet's does, so a tessellation's
            # slab ends are mirror images to the last digit
            foot = foot.rotate(cq.Vector(x, y, 0), cq.Vector(x, y, 1), turn) if turn else foot
            out.append((f"foot {number}", FOOT_MATERIAL, foot))
    _check_size(out, (w, d, h))
    return out


def _check_size(named, size):
    lo, hi = exact_bounds(cq.Compound.makeCompound([s for _, _, s in named]))
    for name, want, low, high in zip(("width", "depth", "height"), size, lo, hi):
        if abs(low) > 1e-6 or abs(high - low - want) > 1e-3:
            raise ValueError(f"built {name} {high - low:.4f} mm from {low:.4f}, expected {want:.4f} mm from 0")


def build(p):
    """The cabinet as one compound of its parts' solids (not fused: boards stay boards)."""
    return cq.Compound.makeCompound([solid for _, _, solid in parts(p)])


FAMILY = Family("cabinet", "a cabinet of separate boards with two doors and shelves: parts and cut lists",
                PARAMETERS, build, __doc__.split("\n\n", 1)[1].split("\n\nBoards meet")[0].strip(),
                parts=parts, grain=GRAIN, banding=BANDING, colors=COLORS)
