"""One axis' map as the exact resize and the FreeCAD view use it: (delta, offset) of an axis.

The B-rep pieces, the slab boxes and the previews carry an axis' map as its size change
``delta`` and the anchor's translation ``offset``; this is the core's map
(:class:`SARWorkbench.core.AxisMap`) in that form: a point moves by the map's displacement with
the low end held, plus ``offset`` (-0.5 delta for the centre, -delta for the high end). Every
share, a shrink's own runs and its second stage, is the core's.

Numpy only: used by :mod:`SARWorkbench.brep` and :mod:`SARWorkbench.freecad`.
"""

import numpy as np

from .resizing import AxisMap, axis_maps


def steps(analysis, size, anchor="min"):
    """Per axis (delta, offset) for target sizes, refusing the unreachable ones like the core.

    Returns
    -------
    deltas, offsets : (3,) float
    """
    maps = axis_maps(analysis, size, anchor)
    return (np.array([m.delta for m in maps]), np.array([m.offset for m in maps]))


def axis_delta(axis, target):
    """The size change of an axis for a target extent (0 for None)."""
    return 0.0 if target is None else float(target) - float(axis.extent)


def _held_low(axis, delta):
    return AxisMap(axis, float(delta), "min")


def new_length(axis, slab, delta):
    """A run's length after the axis changes size by ``delta`` (mm)."""
    return float(_held_low(axis, delta).slab_length(slab))


def displacement(axis, delta, offset, x):
    """How far the map moves coordinates along the axis: the core's displacement with the low
    end held, plus ``offset``.

    Parameters
    ----------
    axis : AxisAnalysis
    delta : float
        The axis' size change, mm.
    offset : float
        The anchor's translation, mm (:attr:`SARWorkbench.core.AxisMap.offset`).
    x : float or (n,) float
        Coordinates along the axis, mm.
    """
    values = np.asarray(x, dtype=np.float64)
    out = _held_low(axis, delta).displacement(values.reshape(-1)) + float(offset)
    return float(out[0]) if values.ndim == 0 else out.reshape(values.shape)


def mapped(axis, delta, offset, x):
    """Where the map takes coordinates: x + :func:`displacement`."""
    values = np.asarray(x, dtype=np.float64)
    out = values + displacement(axis, delta, offset, values)
    return float(out) if out.ndim == 0 else out


def knots(axis, delta, offset):
    """The map's breakpoints before and after: (2, k) float, increasing, from the axis' low end
    through the ends of every run the change uses to its high end."""
    directions = [d for _, d in _held_low(axis, delta).terms] or ["grow"]
    xs = np.unique(np.concatenate([[axis.lo, axis.hi]] + [axis.share_knots(d)[0] for d in directions]))
    return np.vstack([xs, xs + displacement(axis, delta, offset, xs)])


def inverse(axis, delta, offset, y):
    """Coordinates before the map of coordinates after it (the map is increasing, so this is
    exact linear interpolation between its breakpoints; beyond them it translates)."""
    before, after = knots(axis, delta, offset)
    y = np.asarray(y, dtype=np.float64)
    out = np.interp(y, after, before)
    low, high = y < after[0], y > after[-1]
    out = np.where(low, y - (after[0] - before[0]), out)
    out = np.where(high, y - (after[-1] - before[-1]), out)
    return float(out) if out.ndim == 0 else out


__all__ = ["axis_delta", "displacement", "inverse", "knots", "mapped", "new_length", "steps"]
