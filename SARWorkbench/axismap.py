"""One axis' map as the exact resize and the FreeCAD view use it, from the slabs' shares.

Each active slab takes the share ``ratio`` of an axis' size change ``delta`` (the shares sum to
1 over the active slabs), so it grows to ``length + delta * ratio``: inside it the slope is
1 + delta * ratio / length, outside every active slab it is 1. A point moves by the map's
displacement at it, the sum of what the active slabs below it grew, plus the anchor's offset.
With equal slopes (ratio = length / active length, the short-run rule) this is the core's
``x + (s - 1) * u(x) + offset``; with the distributions of DESIGN.md it is the same formula,
so the B-rep pieces, the slab boxes and the previews need nothing else to follow them.

Numpy only: used by :mod:`SARWorkbench.brep` and :mod:`SARWorkbench.freecad`.
"""

import numpy as np


def axis_delta(axis, target):
    """The size change of an axis for a target extent (0 for None)."""
    return 0.0 if target is None else float(target) - float(axis.extent)


def new_length(slab, delta):
    """A slab's length after the axis changes size by ``delta`` (mm)."""
    return float(slab.length + delta * slab.ratio) if slab.active else float(slab.length)


def displacement(axis, delta, offset, x):
    """How far the map moves coordinates along the axis.

    Parameters
    ----------
    axis : AxisAnalysis
        Its active slabs' ``lo``, ``hi`` and ``ratio``.
    delta : float
        The axis' size change, mm.
    offset : float
        The anchor's translation, mm (:func:`SARWorkbench.core.resize.axis_maps`).
    x : float or (n,) float
        Coordinates along the axis, mm.

    Returns
    -------
    float or (n,) float
        offset + delta * sum over active slabs of ratio * clip((x - lo) / length, 0, 1).
    """
    values = np.asarray(x, dtype=np.float64)
    flat = values.reshape(-1)
    out = np.full(flat.shape, float(offset))
    if delta:
        for slab in axis.slabs:
            if slab.active and slab.length > 0:
                out += delta * slab.ratio * np.clip((flat - slab.lo) / slab.length, 0.0, 1.0)
    return float(out[0]) if values.ndim == 0 else out.reshape(values.shape)


def mapped(axis, delta, offset, x):
    """Where the map takes coordinates: x + :func:`displacement`."""
    values = np.asarray(x, dtype=np.float64)
    out = values + displacement(axis, delta, offset, values)
    return float(out) if out.ndim == 0 else out


def knots(axis, delta, offset):
    """The map's breakpoints before and after: (2, k) float, increasing, from the axis' low end
    through both ends of every active slab to its high end."""
    xs = sorted({float(axis.lo), float(axis.hi)}
                | {float(v) for s in axis.slabs if s.active for v in (s.lo, s.hi)})
    xs = np.array(xs)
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


__all__ = ["axis_delta", "displacement", "inverse", "knots", "mapped", "new_length"]
