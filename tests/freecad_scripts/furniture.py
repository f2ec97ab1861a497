"""Test furniture built with FreeCAD's Part module: filleted boxes and legs, fused into solids.

Used by the pytest tests (FreeCAD imported into the venv) and by the scripts FreeCAD runs
itself (GUI and installed-workbench tests), so it imports nothing but FreeCAD and Part.
"""

import math

import FreeCAD
import Part

V = FreeCAD.Vector


def rounded_box(x, y, z, radius, at=(0.0, 0.0, 0.0)):
    """A box with every edge rounded."""
    box = Part.makeBox(x, y, z, V(*at))
    return box.makeFillet(radius, box.Edges)


def rounded_box_cross_section(y, z, radius):
    """Area of a rounded box's cross-section across x (a rounded rectangle), mm^2."""
    return y * z - (4.0 - math.pi) * radius * radius


def bench(width=1200.0, depth=400.0, height=440.0, seat=40.0, radius=8.0, leg_radius=25.0, inset=60.0):
    """A bench: a rounded seat on four round legs, one solid."""
    top = rounded_box(width, depth, seat, radius, (0.0, 0.0, height - seat))
    legs = [Part.makeCylinder(leg_radius, height - seat + radius, V(x, y, 0.0))
            for x in (inset, width - inset) for y in (inset, depth - inset)]
    return _one_solid(top.fuse(legs))


def sofa(width=1800.0, depth=850.0, height=800.0, leg=140.0):
    """A sofa: rounded base, back and arms on four legs, one solid."""
    arm, back, base = 180.0, 200.0, 260.0
    parts = [
        rounded_box(width, depth, base, 30.0, (0.0, 0.0, leg)),
        rounded_box(width, back, height - leg, 40.0, (0.0, depth - back, leg)),
        rounded_box(arm, depth, 620.0 - leg, 40.0, (0.0, 0.0, leg)),
        rounded_box(arm, depth, 620.0 - leg, 40.0, (width - arm, 0.0, leg)),
    ]
    legs = [Part.makeCylinder(28.0, leg + 30.0, V(x, y, 0.0))
            for x in (90.0, width - 90.0) for y in (90.0, depth - 90.0)]
    return _one_solid(parts[0].fuse(parts[1:] + legs))


def _one_solid(shape):
    shape = shape.removeSplitter()
    solids = shape.Solids
    if len(solids) != 1:
        raise ValueError(f"expected one solid, got {len(solids)}")
    return solids[0]
