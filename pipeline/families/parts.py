"""Solid building blocks of the families: boxes with chosen edges rounded or chamfered, tapered
feet, knobs, extruded profiles, and a fuse that checks it got one valid solid.

Coordinates are mm with x = width, y = depth (front at y = 0), z = height (floor at z = 0).
"""

import math

import cadquery as cq

from .. import tol

#: Edges shorter than this (mm) are not straight runs worth selecting by direction.
_MIN_EDGE = 1e-6


def box(lo, hi):
    """An axis-aligned box from its minimum corner to its maximum corner (mm)."""
    lo = [float(v) for v in lo]
    size = [float(h) - l for l, h in zip(lo, hi)]
    if min(size) <= 0:
        raise ValueError(f"box needs hi > lo on every axis, got lo {lo} hi {list(hi)}")
    return cq.Solid.makeBox(*size, pnt=cq.Vector(*lo))


def edge_direction(edge):
    """"x", "y" or "z" for a straight edge along an axis, None for anything else."""
    if edge.geomType() != "LINE" or edge.Length() < _MIN_EDGE:
        return None
    d = edge.tangentAt(0.5)
    for name, value in zip("xyz", (d.x, d.y, d.z)):
        if abs(abs(value) - 1.0) < 1e-9:
            return name
    return None


def select_edges(solid, along=None, where=None):
    """Edges of a solid, filtered.

    along : str or None
        Only straight edges along this axis ("x", "y", "z"), or any axis with a string of
        several ("xz").
    where : callable or None
        ``where(centre) -> bool`` on the edge's centre (a cadquery Vector).
    """
    edges = []
    for edge in solid.Edges():
        if along is not None and (edge_direction(edge) or "-") not in along:
            continue
        if where is not None and not where(edge.Center()):
            continue
        edges.append(edge)
    return edges


def fillet(solid, radius, along=None, where=None):
    """Round the selected edges (see :func:`select_edges`); all edges when nothing is given."""
    edges = select_edges(solid, along, where)
    if not edges:
        raise ValueError(f"fillet: no edge matches along={along!r}")
    return solid.fillet(float(radius), edges)


def chamfer(solid, length, along=None, where=None):
    """Chamfer the selected edges by ``length`` mm on both faces."""
    edges = select_edges(solid, along, where)
    if not edges:
        raise ValueError(f"chamfer: no edge matches along={along!r}")
    return solid.chamfer(float(length), None, edges)


def rounded_box(lo, hi, radius, along=None, where=None):
    """A box with the selected edges rounded (every edge by default)."""
    return fillet(box(lo, hi), radius, along, where)


def tapered_foot(centre_xy, z0, z1, bottom_diameter, top_diameter):
    """A round foot standing on z0, reaching z1, narrowing to the floor (a truncated cone)."""
    x, y = centre_xy
    return cq.Solid.makeCone(bottom_diameter / 2, top_diameter / 2, z1 - z0,
                             pnt=cq.Vector(x, y, z0), dir=cq.Vector(0, 0, 1))


def knob(centre_xz, y_face, diameter, projection, stem_diameter=None):
    """A mushroom knob on a front face at y = y_face, sticking out towards -y.

    A short round stem and a head whose front is rounded; ``projection`` is how far the knob
    stands out of the face.
    """
    x, z = centre_xz
    stem_diameter = stem_diameter or 0.4 * diameter
    head = 0.55 * projection
    stem = cq.Solid.makeCylinder(stem_diameter / 2, projection - head + 1.0,
                                 pnt=cq.Vector(x, y_face + 1.0, z), dir=cq.Vector(0, -1, 0))
    cap = cq.Solid.makeCylinder(diameter / 2, head, pnt=cq.Vector(x, y_face - projection + head, z),
                                dir=cq.Vector(0, -1, 0))
    front = y_face - projection
    cap = cap.fillet(min(0.45 * head, 0.2 * diameter), select_edges(cap, where=lambda c: abs(c.y - front) < tol.ON_PLANE_MM))
    return stem.fuse(cap).clean()


def prism_xz(points, y0, y1):
    """A prism along y from a closed polygon in the x-z plane (list of (x, z))."""
    wire = cq.Wire.makePolygon([cq.Vector(x, y0, z) for x, z in points], close=True)
    face = cq.Face.makeFromWires(wire)
    solid = cq.Solid.extrudeLinear(face, cq.Vector(0, y1 - y0, 0))
    if solid.Volume() < 0:
        raise ValueError("prism_xz: the profile came out inside out")
    return solid


def fuse(*solids):
    """One solid from touching or overlapping solids.

    Raises
    ------
    ValueError
        When the parts do not join into exactly one valid solid.
    """
    first, rest = solids[0], solids[1:]
    shape = first.fuse(*rest).clean() if rest else first
    found = shape.Solids()
    if len(found) != 1:
        raise ValueError(f"the parts make {len(found)} separate solids, not one")
    solid = found[0]
    if not solid.isValid():
        raise ValueError("fusing the parts gave an invalid solid")
    return solid


def exact_bounds(shape):
    """(xmin, ymin, zmin), (xmax, ymax, zmax) of a shape from its exact geometry (mm).

    Never from a tessellation the shape may carry (cadquery's BoundingBox uses one when there
    is one, which is off by up to the chord deviation).
    """
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(getattr(shape, "wrapped", shape), box, False, False)
    x0, y0, z0, x1, y1, z1 = box.Get()
    return (x0, y0, z0), (x1, y1, z1)


def place_at_origin(solid, size):
    """Move a solid so its bounding box starts at the origin and check its size (mm).

    The families build in their own convenient coordinates; the contract is that the minimum
    corner is the origin and the extents are exactly (width, depth, height).
    """
    lo, hi = exact_bounds(solid)
    moved = solid.translate(cq.Vector(-lo[0], -lo[1], -lo[2]))
    got = tuple(h - l for l, h in zip(lo, hi))
    for name, want, have in zip(("width", "depth", "height"), size, got):
        # the optimal bounding box of curved faces is exact to well under a micrometre
        if not math.isclose(want, have, rel_tol=0, abs_tol=1e-3):
            raise ValueError(f"built {name} {have:.4f} mm, expected {want:.4f} mm")
    return moved


def tapered_box(lo, hi, inset):
    """A box whose four sides lean in towards its bottom by ``inset`` mm (a plinth, a bed's
    frame): the sides are features along the height, so the box keeps its height."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    bottom = cq.Wire.makePolygon([cq.Vector(x0 + inset, y0 + inset, z0), cq.Vector(x1 - inset, y0 + inset, z0),
                                  cq.Vector(x1 - inset, y1 - inset, z0), cq.Vector(x0 + inset, y1 - inset, z0)],
                                 close=True)
    top = cq.Wire.makePolygon([cq.Vector(x0, y0, z1), cq.Vector(x1, y0, z1), cq.Vector(x1, y1, z1),
                               cq.Vector(x0, y1, z1)], close=True)
    return cq.Solid.makeLoft([bottom, top], True)


def square_leg(x, y, size, top, radius, foot_chamfer):
    """A square leg from the floor to ``top`` at (x, y) (its low corner): rounded vertical edges
    and a chamfered foot (a prism along z between them: a leg's run grows with the height)."""
    post = fillet(box((x, y, 0), (x + size, y + size, top)), radius, along="z")
    return chamfer(post, foot_chamfer, where=lambda c: abs(c.z) < tol.ON_PLANE_MM)
