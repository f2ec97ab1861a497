"""The exact resize of a solid: cut at the slab planes, move, extrude, fuse.

Per axis the map is f(x) = x + delta * (w(x) - w(anchor)) (see :mod:`SARWorkbench.core.resize`).
Outside the active slabs w is constant, so a piece there only translates. Inside a slab the piece
is a prism along the axis, so the prism of its cap face extruded to the slab's new length
(length + delta * its share) is the stretched piece exactly: planes stay planes, cylinders stay
cylinders (a non-uniform scale would turn every surface into a B-spline). The pieces are fused
back and coplanar faces merged (refine), so the result has the source's topology and the exact
volume V + sum(delta * share * cap area).
"""

import numpy as np

from ..core import AXES, ResizeError
from ..core.resize import axis_maps
from . import tol
from .analysis import Part, axis_vector, cut_plane, face_kind, from_frame, solids_of, to_frame


def resize_shape(shape, shape_analysis, size=(None, None, None), anchor="min"):
    """Resize a solid to new extents, exactly.

    Parameters
    ----------
    shape : Part.Shape
        The analysed shape (same frame as the analysis).
    shape_analysis : ShapeAnalysis
        From :func:`SARWorkbench.brep.analyze_shape` on this shape.
    size : sequence of 3 (float or None)
        Target extents along x, y, z in mm; None keeps an axis.
    anchor : "min", "center", "max" or three of them
        What stays put on each axis.

    Returns
    -------
    Part.Shape
        One solid per solid of the source (a compound when there are several).

    Raises
    ------
    ResizeError
        For an unreachable size (naming the minimum), a slab that is not a prism along its
        axis, pieces that would not fuse back into one solid, a source that is not valid, or
        one that also holds faces, shells or wires outside its solids.
    RuntimeError
        When a valid source gives a result that is not valid (a fault of the resize, not of
        the input).
    """
    analysis = shape_analysis.analysis
    maps = axis_maps(analysis, size, anchor)
    framed = to_frame(shape, analysis.frame)
    solids = [solid.copy() for solid in solids_of(framed)]
    for i in range(3):
        if maps[i].is_identity:
            continue
        axis = analysis.axes[i]
        for middle in shape_analysis.not_prismatic[i]:
            raise ResizeError(
                f"cannot resize {AXES[i]} exactly: between {AXES[i]} = {middle[0]:.6g} and "
                f"{middle[1]:.6g} the solid has a face that is not parallel to {AXES[i]}, so the "
                f"piece there is not a prism; switch that slab off (DisabledSlabs) or lower epsilon",
                axis=i)
        for j, solid in enumerate(solids):
            centre = shape_analysis.rigid[i].get(j)
            if centre is not None:
                solids[j] = _translated(solid, i, _shift(maps[i], centre))
            else:
                solids[j] = _map_solid(solid, maps[i], i)
    result = solids[0] if len(solids) == 1 else Part.makeCompound(solids)
    result = from_frame(result, analysis.frame)
    if not result.isValid():
        if not shape.isValid():  # the input's fault: say so, as bad input
            raise ResizeError("the source solid is not valid (OCC's check fails on it already, "
                              "e.g. an open shell); repair it first (Part > Check geometry)")
        raise RuntimeError("the resized solid is not valid (OCC's check failed) although the "
                           "source is: please report the part with its sizes")
    return result


def stretch_planes(shape_analysis, i):
    """Axis positions of the cut planes on axis i: both ends of every active slab."""
    axis = shape_analysis.analysis.axes[i]
    return sorted({v for slab in axis.active_slabs for v in (slab.lo, slab.hi)})


def _shift(axis_map, x):
    """How far the map moves one coordinate."""
    return float(axis_map.displacement(np.array([x], dtype=np.float64))[0])


def _translated(shape, i, distance):
    out = shape.copy()
    if distance:
        out.translate(axis_vector(i) * distance)
    return out


def _map_solid(solid, axis_map, i):
    """One solid through the map of axis i: split, move and extrude the pieces, fuse them."""
    axis = axis_map.axis
    box = solid.BoundBox
    lo, hi = ((box.XMin, box.YMin, box.ZMin)[i], (box.XMax, box.YMax, box.ZMax)[i])
    knots = sorted({v for slab in axis.active_slabs for v in (slab.lo, slab.hi)})
    cuts = [k for k in knots if lo + tol.PLANE_MM < k < hi - tol.PLANE_MM]
    pieces = _split(solid, i, cuts) if cuts else [solid]
    out = []
    for piece in pieces:
        middle = piece.CenterOfMass[i]
        slab = next((s for s in axis.active_slabs
                     if s.lo + tol.PLANE_MM < middle < s.hi - tol.PLANE_MM), None)
        if slab is None:
            out.append(_translated(piece, i, _shift(axis_map, middle)))
        else:
            out.append(_stretched_prism(piece, i, slab, axis_map.slab_length(slab), _shift(axis_map, slab.lo)))
    return _fuse(out, axis.name)


def _split(solid, i, cuts):
    """The solid cut by planes across axis i at the given positions, as solids."""
    box = solid.BoundBox
    margin = tol.PLANE_MARGIN * max(box.DiagonalLength, 1.0)
    lows, highs = [box.XMin, box.YMin, box.ZMin], [box.XMax, box.YMax, box.ZMax]
    planes = [cut_plane(i, position, lows, highs, margin) for position in cuts]
    try:
        result, _ = solid.generalFuse(planes)
    except Part.OCCError as error:
        raise ResizeError(f"cannot cut the solid across {AXES[i]}: {error}") from None
    pieces = list(result.Solids)
    total = sum(p.Volume for p in pieces)
    if not pieces or abs(total - solid.Volume) > tol.PRISM_VOLUME * abs(solid.Volume) + 1e3 * tol.PLANE_MM:
        raise ResizeError(f"cutting the solid across {AXES[i]} lost volume ({solid.Volume:.6g} -> "
                          f"{total:.6g} mm^3); the solid may not be closed")
    return pieces


def _stretched_prism(piece, i, slab, new_length, shift):
    """The piece between a slab's planes, rebuilt at its new length by extruding its cap."""
    name = AXES[i]
    caps_lo, caps_hi, bad = [], [], []
    for face in piece.Faces:
        kind = face_kind(face, i)
        if kind == "cap":
            position = face.CenterOfMass[i]
            if abs(position - slab.lo) <= tol.PLANE_MM * 10:
                caps_lo.append(face)
            elif abs(position - slab.hi) <= tol.PLANE_MM * 10:
                caps_hi.append(face)
            else:
                bad.append(face)
        elif kind == "other":
            bad.append(face)
    length = slab.hi - slab.lo
    if bad or not caps_lo:
        what = (f"a {type(bad[0].Surface).__name__.lower()} face that is not parallel to {name}"
                if bad else f"no flat cut face at {name} = {slab.lo:.6g}")
        raise ResizeError(
            f"cannot resize {name} exactly: between {name} = {slab.lo:.6g} and {slab.hi:.6g} the "
            f"solid is not a prism along {name} ({what}); switch that slab off (DisabledSlabs) "
            f"or lower epsilon", axis=AXES.index(name))
    area_lo = sum(f.Area for f in caps_lo)
    area_hi = sum(f.Area for f in caps_hi)
    volume = piece.Volume
    prism_volume = area_lo * length
    if (abs(area_lo - area_hi) > tol.PRISM_VOLUME * area_lo
            or abs(volume - prism_volume) > tol.PRISM_VOLUME * max(volume, prism_volume)):
        raise ResizeError(
            f"cannot resize {name} exactly: the piece between {name} = {slab.lo:.6g} and "
            f"{slab.hi:.6g} is not a prism (volume {volume:.6g} mm^3, cap area x length "
            f"{prism_volume:.6g} mm^3)", axis=AXES.index(name))
    direction = axis_vector(i) * new_length
    prisms = [face.extrude(direction) for face in caps_lo]
    prism = prisms[0] if len(prisms) == 1 else _fuse(prisms, name)
    if shift:
        prism.translate(axis_vector(i) * shift)
    return prism


def _fuse(pieces, name):
    """Fuse pieces that touch along cut planes into one solid and merge split faces."""
    if len(pieces) == 1:
        return pieces[0]
    try:
        fused = pieces[0].fuse(pieces[1:]).removeSplitter()
    except Part.OCCError as error:
        raise ResizeError(f"cannot fuse the resized pieces along {name}: {error}") from None
    solids = fused.Solids
    if len(solids) != 1:
        raise ResizeError(f"the resized pieces along {name} did not join into one solid "
                          f"({len(solids)} solids); the part may touch a cut plane only along an edge")
    return solids[0]
