"""Where the slabs are drawn: their boxes in the result's frame, moved by the maps, and how densely
each stretches (what the view provider colours)."""

import numpy as np

import FreeCAD

from ..core import axismap
from .names import SLAB_ACTIVE, SLAB_OFF, SLAB_SHORT


def frame_placement(frame):
    """The rotation taking analysis-frame coordinates to the object's (rows of frame are the
    analysis axes, so it is frame transposed), as a Placement; identity for None."""
    if frame is None:
        return FreeCAD.Placement()
    r = np.asarray(frame, dtype=np.float64).T
    matrix = FreeCAD.Matrix(r[0, 0], r[0, 1], r[0, 2], 0.0, r[1, 0], r[1, 1], r[1, 2], 0.0,
                            r[2, 0], r[2, 1], r[2, 2], 0.0, 0.0, 0.0, 0.0, 1.0)
    return FreeCAD.Placement(matrix)


def frame_bounds(points, frame):
    """(2, 3) float: bounding box of points in the analysis frame."""
    points = np.asarray(points, dtype=np.float64)
    if frame is not None:
        points = points @ np.asarray(frame).T
    return np.array([points.min(axis=0), points.max(axis=0)])


def mapped_bounds(axes, deltas, offsets, bounds):
    """(2, 3) float: a box's corners through the per-axis maps."""
    out = np.array(bounds, dtype=np.float64)
    for i, axis in enumerate(axes):
        out[:, i] = axismap.mapped(axis, deltas[i], offsets[i], out[:, i])
    return out


def stretch_density(slab, axis):
    """How much a slab stretches compared with naive scaling of its axis: ratio * extent /
    length (1 like naive scaling, 0 keeps its size; more than 1 takes more than its share)."""
    if not slab.active or slab.length <= 0:
        return 0.0
    return float(slab.ratio * axis.extent / slab.length)


def slab_boxes(axes, deltas, offsets, bounds, disabled=None, margin_share=0.03):
    """Boxes around each slab of the resized result, for display.

    Parameters
    ----------
    axes : sequence of 3 AxisAnalysis
    deltas, offsets : (3,) float
        Each axis' size change and anchor offset, mm.
    bounds : (2, 3) float
        The result's bounding box, which each box surrounds across its axis.
    disabled : dict of str to list of int, optional
        Slabs switched off by hand (see :func:`disabled_slabs`).
    margin_share : float
        How far a box reaches beyond the part, as a share of its diagonal.

    Returns
    -------
    corners : list of (min, max) tuples of 3 floats
    flags : list of int
        axis * 4 + (SLAB_ACTIVE, SLAB_SHORT or SLAB_OFF).
    densities : list of float
        :func:`stretch_density` of each box's slab.
    """
    lo, hi = np.asarray(bounds[0], float), np.asarray(bounds[1], float)
    margin = margin_share * float(np.linalg.norm(hi - lo))
    corners, flags, densities = [], [], []
    for i, axis in enumerate(axes):
        off = set((disabled or {}).get(axis.name, ()))
        for k, slab in enumerate(axis.slabs):
            a, b = lo - margin, hi + margin
            a[i], b[i] = axismap.mapped(axis, deltas[i], offsets[i], np.array([slab.lo, slab.hi]))
            corners.append((tuple(map(float, a)), tuple(map(float, b))))
            state = SLAB_ACTIVE if slab.active else SLAB_OFF if k in off else SLAB_SHORT
            flags.append(i * 4 + state)
            densities.append(stretch_density(slab, axis))
    return corners, flags, densities
