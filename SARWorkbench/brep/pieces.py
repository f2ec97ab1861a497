"""The pieces of a solid's exact resize when it is cut: cut at planes across an axis, a piece
inside a slab extruded at its new length (a prism), the pieces fused, the faces the cuts split
merged again except along the source's own seams; and how a source face is found in the result.
"""

import numpy as np

from ..core import axismap
from ..core import AXES, ResizeError
from . import tol
from .analysis import FreeCAD, Part, axis_vector, cut_plane, face_kind


def slab_prisms(piece, inside, bases, axis, i, delta, offset):
    """A piece inside a slab at its new length: the prisms of its low faces, with where they start
    and their length."""
    u, v = inside
    start = axismap.mapped(axis, delta, offset, u)
    length = axismap.mapped(axis, delta, offset, v) - start
    own = piece.Faces
    out = []
    for k in bases:
        base = own[k].copy()
        if start != u:
            base.translate(axis_vector(i) * (start - u))
        out.append((base.extrude(axis_vector(i) * length), start, length))
    return out


def lo_of(shape, i):
    box = shape.BoundBox
    return (box.XMin, box.YMin, box.ZMin)[i]


def hi_of(shape, i):
    box = shape.BoundBox
    return (box.XMax, box.YMax, box.ZMax)[i]


def flat_across(face, i):
    box = face.BoundBox
    return ((box.XLength, box.YLength, box.ZLength)[i]) <= tol.PLANE_MM


def check_prisms(solid, axis, i, crossed):
    """Every face of the solid inside a slab it crosses must be a side of a prism along the axis
    (its normal across the axis everywhere); a ResizeError naming the slab otherwise."""
    name = axis.name
    for face in solid.Faces:
        box = face.BoundBox
        low, high = ((box.XMin, box.YMin, box.ZMin)[i], (box.XMax, box.YMax, box.ZMax)[i])
        for slab, u, v in crossed:
            if high <= u + tol.PLANE_MM or low >= v - tol.PLANE_MM:
                continue
            if face_kind(face, i) != "side":
                raise ResizeError(
                    f"cannot resize {name} exactly: between {name} = {slab.lo:.6g} and "
                    f"{slab.hi:.6g} the solid is not a prism along {name} (a "
                    f"{type(face.Surface).__name__.lower()} face that is not parallel to {name}); "
                    f"switch that slab off (DisabledSlabs) or lower epsilon", axis=AXES.index(name))


def matching_faces(source_faces, faces, mapping):
    """For each source face, the index of the result face it became, or None when they do not
    pair up one to one.

    The map is increasing on every axis, and a face is either moved or stretched along an axis
    as a whole, so a source face's bounding box through the map is its result's bounding box:
    faces pair up by surface type and mapped box (nearest, since boxes of curved faces carry
    OCC's small padding).
    """
    def boxes(items):
        out = np.empty((len(items), 2, 3))
        for k, face in enumerate(items):
            b = face.BoundBox
            out[k] = ((b.XMin, b.YMin, b.ZMin), (b.XMax, b.YMax, b.ZMax))
        return out

    wanted = np.array([mapping(b) for b in boxes(source_faces)]).reshape(len(source_faces), 6)
    found = boxes(faces).reshape(len(faces), 6)
    kinds = [type(f.Surface).__name__ for f in faces]
    cost = np.abs(wanted[:, None, :] - found[None, :, :]).sum(axis=2)
    own_kinds = [type(f.Surface).__name__ for f in source_faces]
    cost[np.array(own_kinds)[:, None] != np.array(kinds)[None, :]] = np.inf
    order = [int(k) for k in np.argmin(cost, axis=1)]
    if len(set(order)) != len(order) or not np.isfinite(cost[np.arange(len(order)), order]).all():
        return None
    return order


def translated(shape, i, distance):
    out = shape.copy()
    if distance:
        out.translate(axis_vector(i) * distance)
    return out


def split(solid, i, cuts):
    """The solid cut by planes across axis i at the given positions, as solids."""
    box = solid.BoundBox
    margin = tol.PLANE_MARGIN * max(box.DiagonalLength, 1.0)
    lows, highs = [box.XMin, box.YMin, box.ZMin], [box.XMax, box.YMax, box.ZMax]
    planes = [cut_plane(i, position, lows, highs, margin) for position in cuts]
    try:  # on a copy: the cut writes its curves into the edges it is given, the source's else
        result, _ = solid.copy().generalFuse(planes)
    except Part.OCCError as error:
        raise ResizeError(f"cannot cut the solid across {AXES[i]}: {error}") from None
    pieces = list(result.Solids)
    total = sum(p.Volume for p in pieces)
    if not pieces or abs(total - solid.Volume) > tol.PRISM_VOLUME * abs(solid.Volume) + 1e3 * tol.PLANE_MM:
        raise ResizeError(f"cutting the solid across {AXES[i]} lost volume ({solid.Volume:.6g} -> "
                          f"{total:.6g} mm^3); the solid may not be closed")
    return pieces


def fuse(pieces, name):
    """Fuse pieces that touch along cut planes into one solid (the split faces stay split)."""
    if len(pieces) == 1:
        return pieces[0]
    try:
        fused = pieces[0].fuse(pieces[1:])
    except Part.OCCError as error:
        raise ResizeError(f"cannot fuse the resized pieces along {name}: {error}") from None
    solids = fused.Solids
    if len(solids) != 1:
        raise ResizeError(f"the resized pieces along {name} did not join into one solid "
                          f"({len(solids)} solids); the part may touch a cut plane only along an edge")
    return solids[0]


def unify_cut_faces(solid, seams, name):
    """Merge the faces a cut split, and only those: every face on one surface is merged with its
    neighbours on it unless a seam the source has (``seams``) lies between them.

    Parameters
    ----------
    solid : Part.Solid
        Fused pieces.
    seams : sequence of Part.Edge
        Edges of ``solid`` to keep (see :func:`carried_seams`).
    name : str
        The axis, for messages.
    """
    unify = Part.ShapeUpgrade.UnifySameDomain(solid)
    unify.setSafeInputMode(False)  # the fused or sewn solid is ours: no copy of it first
    for edge in seams:
        unify.keepShape(edge)
    unify.build()
    solids = unify.shape().Solids
    if len(solids) != 1:
        raise ResizeError(f"merging the faces cut along {name} gave {len(solids)} solids")
    return solids[0]


def seam_edges(solid):
    """The solid's edges between two faces of one surface (which a refine would merge: two
    coplanar pads' faces, a face split by a sketch): a resize keeps them.

    Returns
    -------
    list of Part.Edge
    """
    unify = Part.ShapeUpgrade.UnifySameDomain(solid)
    unify.build()
    merged = unify.shape()
    if len(merged.Faces) == len(solid.Faces):
        return []
    edges = solid.Edges
    on = edges_on(np.array([tuple(edge_middle(e)) for e in edges]), merged.Edges)
    return [e for e, kept in zip(edges, on) if not kept]


def carried_seams(solid, seams, axis, i, delta, offset):
    """The edges of a resized solid that lie on the source's seams (mapped back along axis i)."""
    if not seams:
        return []
    edges = solid.Edges
    points = np.array([tuple(edge_middle(e)) for e in edges])
    points[:, i] = axismap.inverse(axis, delta, offset, points[:, i])
    return [e for e, on in zip(edges, edges_on(points, seams)) if on]


def edges_on(points, edges):
    """(n,) bool: which points lie on one of the edges (within ``tol.SEAM_MM``)."""
    boxes = np.array([[(b.XMin, b.YMin, b.ZMin), (b.XMax, b.YMax, b.ZMax)]
                      for b in (e.BoundBox for e in edges)]).reshape(len(edges), 2, 3)
    near = np.all((points[:, None, :] >= boxes[None, :, 0] - tol.SEAM_MM)
                  & (points[:, None, :] <= boxes[None, :, 1] + tol.SEAM_MM), axis=2)
    out = np.zeros(len(points), dtype=bool)
    for k, m in zip(*np.nonzero(near)):
        if not out[k] and edges[m].distToShape(Part.Vertex(FreeCAD.Vector(*points[k])))[0] <= tol.SEAM_MM:
            out[k] = True
    return out


def edge_middle(edge):
    return edge.valueAt(0.5 * (edge.FirstParameter + edge.LastParameter))
