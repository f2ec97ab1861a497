"""Named dimensions and user ranges in a resize: more constraints on the same per-axis map.

A dimension D on axis a spans ranges R_1 .. R_n (an arm's width is both arms). Setting its
length from L to L' changes each range by L' - L: the change n (L' - L) is distributed inside
the ranges only, by the analysis' own tiers run with everything outside them kept
(:func:`dimension_axis`), so its share function w_D rises from 0 to 1 inside the ranges and is
flat outside: what lies outside moves rigidly. Sizes and dimensions combine: the rest of an
axis' size change, delta - sum_D n_D (L'_D - L_D), goes by the axis' own shares with the
dimensions' ranges taken out (w_rest, renormalised). Per axis the map stays one piecewise-linear
function

    f(x) = x + sum_k c_k (w_k(x) - w_k(anchor))

strictly increasing (checked: every piece keeps a positive slope), so a watertight mesh stays
watertight and protected triangles only translate. The run time evaluates one more column per
dimension: ``docs/method.md``.
"""

from dataclasses import dataclass

import numpy as np

from . import tol
from .analysis import ANCHOR_SHARE
from .axis import analyze_axis
from .function import Dimension
from .errors import ResizeError
from .ranges import free_gaps, merge_ranges
from .slabs import AXES


@dataclass(frozen=True)
class Term:
    """One contribution to an axis' map: ``coefficient * (w(x) - w(anchor))``.

    coefficient : float
        The size change it carries, in the mesh's unit.
    knots, shares : (k,) float
        w as a piecewise-linear function: ascending knots, non-decreasing shares from 0 to 1.
    source : AxisAnalysis
        Whose rigidly moving parts' sample points it is evaluated at.
    """

    coefficient: float
    knots: np.ndarray
    shares: np.ndarray
    source: object

    def shares_at(self, x):
        return np.interp(x, self.knots, self.shares)


def user_range(axis, lo, hi, analysis):
    """A :class:`~.function.Dimension` for a run of an axis the user names by its two ends
    (``--range z:0:430``), clipped to the extent; nonsense is refused."""
    if isinstance(axis, str):
        if axis not in AXES:
            raise ResizeError(f"a range's axis is x, y or z, got {axis!r}")
        axis = AXES.index(axis)
    try:
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        raise ResizeError(f"a range is two numbers lo < hi, got {lo!r}, {hi!r}") from None
    extent = analysis.axes[axis]
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo >= hi:
        raise ResizeError(f"a range along {AXES[axis]} needs finite lo < hi, got {lo:g}, {hi:g}")
    if hi <= extent.lo or lo >= extent.hi:
        raise ResizeError(f"the range {lo:g}..{hi:g} lies outside {AXES[axis]}'s extent "
                          f"[{extent.lo:.6g}, {extent.hi:.6g}]")
    lo, hi = max(lo, extent.lo), min(hi, extent.hi)
    return Dimension(f"{AXES[axis]}:{lo:g}:{hi:g}", axis, ((lo, hi),))


def dimension_axis(analysis, dimension):
    """The runs of a dimension: the axis analysed with everything outside its ranges kept (an
    :class:`~.slabs.AxisAnalysis` whose shares lie inside the ranges only). Cached."""
    key = (dimension.axis, tuple(map(tuple, dimension.ranges)))
    if key not in analysis._dimension_axes:
        axis = analysis.axes[dimension.axis]
        ranges = merge_ranges(*np.array(dimension.ranges, dtype=np.float64).T)
        outside = free_gaps(ranges, axis.lo, axis.hi, 0.0)
        analysis._dimension_axes[key] = analyze_axis(analysis.context(), dimension.axis, analysis.options(), (),
                                                     (), kept=outside, fallback=False)
    return analysis._dimension_axes[key]


def dimension_limits(analysis, dimension):
    """(min, max): the lengths a dimension must stay between (max may be inf)."""
    axis = dimension_axis(analysis, dimension)
    count = len(dimension.ranges)
    low = dimension.length - (axis.extent - axis.min_extent) / count if axis.can_shrink else dimension.length
    high = dimension.length + (axis.max_extent - axis.extent) / count if axis.can_grow else dimension.length
    return low, high


def axis_terms(analysis, i, delta, changes):
    """The terms of axis i's map for a size change and dimension changes.

    Parameters
    ----------
    analysis : Analysis
    i : int
    delta : float or None
        The axis' whole size change (target - extent); None: only the dimensions change it.
    changes : list of (Dimension, float)
        Dimensions on this axis and their new lengths, in the mesh's unit.

    Returns
    -------
    list of Term
    """
    main = analysis.axes[i]
    terms, used, total = [], [], 0.0
    for dimension, length in changes:
        change = length - dimension.length
        if abs(change) <= tol.SAME_SIZE * max(main.extent, 1.0):
            continue
        axis = dimension_axis(analysis, dimension)
        low, high = dimension_limits(analysis, dimension)
        if not (low < length < high):
            verb = "stretch" if change > 0 else "give way"
            can = axis.can_grow if change > 0 else axis.can_shrink
            limit = (f"nothing in its range can {verb}" if not can else
                     f"it must stay above {low:.6g}" if length <= low else f"it must stay below {high:.6g}")
            raise ResizeError(f"cannot make {dimension.name} {length:.6g} (now {dimension.length:.6g}): {limit}",
                              axis=i, target=length, minimum=low if can and length <= low else None,
                              maximum=high if can and length >= high else None,
                              reason="below_minimum" if change < 0 else "above_maximum",
                              dimension=dimension.name)
        amount = change * len(dimension.ranges)
        for coefficient, direction in axis.terms(amount):
            knots, shares = axis.share_knots(direction)
            terms.append(Term(coefficient, knots, shares, axis))
        used.extend(dimension.ranges)
        total += amount
    _refuse_overlap(changes, i)
    rest = 0.0 if delta is None else delta - total
    if abs(rest) > tol.SAME_SIZE * max(main.extent, 1.0):
        if not (main.can_grow if rest > 0 else main.can_shrink):
            raise ResizeError(f"cannot resize {AXES[i]}: nothing along it can take the change beyond the named "
                              "dimensions", axis=i, target=main.extent + rest)
        for coefficient, direction in main.terms(rest):
            knots, shares = _outside(main, direction, used)
            if knots is None:
                names = ", ".join(d.name for d, _ in changes)
                raise ResizeError(f"cannot resize {AXES[i]} and {names} together: every run that takes a change "
                                  f"of {AXES[i]} lies inside {names}; set the size or the dimension",
                                  axis=i, target=main.extent + rest, reason="no_slab")
            terms.append(Term(coefficient, knots, shares, main))
    _refuse_crushed(main, terms, i, changes)
    return terms


def _outside(axis, direction, ranges):
    """(knots, shares) of an axis' share function with the ranges taken out and renormalised,
    or (None, None) when nothing lies outside them."""
    knots, w = axis.share_knots(direction)
    if not ranges:
        return knots, w
    ends = np.array(ranges, dtype=np.float64).reshape(-1, 2)
    x = np.unique(np.concatenate([knots, np.clip(ends.ravel(), axis.lo, axis.hi)]))
    share = np.interp(x, knots, w)
    inside = np.zeros(len(x))
    for a, b in ends:
        inside += np.interp(np.clip(x, a, b), knots, w) - np.interp(a, knots, w)
    out = share - inside
    total = out[-1]
    if total <= tol.SAME_DENSITY:
        return None, None
    return x, np.maximum.accumulate(out / total)


def _refuse_overlap(changes, i):
    spans = [(a, b, d.name) for d, _ in changes for a, b in d.ranges]
    spans.sort()
    for (a0, b0, n0), (a1, b1, n1) in zip(spans, spans[1:]):
        if a1 < b0 and n0 != n1:
            raise ResizeError(f"{n0} and {n1} overlap along {AXES[i]}: set one of them", reason="overlap",
                              dimension=n1)


def _refuse_crushed(axis, terms, i, changes):
    """Every piece of the combined map keeps a positive slope (the map stays a bijection)."""
    if not terms:
        return
    knots = np.unique(np.concatenate([t.knots for t in terms]))
    rise = sum(t.coefficient * np.diff(t.shares_at(knots)) for t in terms)
    slope = 1.0 + rise / np.diff(knots)
    bad = np.flatnonzero(slope <= tol.SHRINK_MIN_SLOPE * tol.CRUSHED)
    if len(bad):
        x = 0.5 * (knots[bad[0]] + knots[bad[0] + 1])
        inside = [d.name for d, _ in changes if any(a <= x <= b for a, b in d.ranges)]
        raise ResizeError(f"cannot resize {AXES[i]} this far: the run at {x:.6g} would be crushed"
                          + (f" (inside {inside[0]})" if inside else ""), axis=i, reason="below_minimum",
                          dimension=inside[0] if inside else None)


def displacement(analysis, i, terms, anchor, samples_of):
    """(n,) float: how far each vertex moves along axis i (analysis frame) under the terms.

    ``samples_of(source)`` gives the coordinates at which the vertices evaluate a term whose
    source axis is ``source`` (rigid parts at their sample point)."""
    out = None
    for term in terms:
        moved = (term.shares_at(samples_of(term.source)) - ANCHOR_SHARE[anchor]) * term.coefficient
        out = moved if out is None else out + moved
    return out


def dimension_changes(analysis, dims=None, ranges=None):
    """{axis: [(Dimension, length)]} from ``dims`` ({name: length}) and ``ranges`` ([(axis, lo, hi,
    length)]), checked."""
    out = {}
    for name, length in dict(dims or {}).items():
        dimension = analysis.dimension(name)
        out.setdefault(dimension.axis, []).append((dimension, _length(name, length)))
    for entry in ranges or ():
        try:
            axis, lo, hi, length = entry
        except (TypeError, ValueError):
            raise ResizeError(f"a range is (axis, lo, hi, new length), got {entry!r}") from None
        dimension = user_range(axis, lo, hi, analysis)
        out.setdefault(dimension.axis, []).append((dimension, _length(dimension.name, length)))
    return out


def _length(name, value):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ResizeError(f"{name} must be a length, got {value!r}", dimension=name) from None
    if not np.isfinite(value) or value <= 0:
        raise ResizeError(f"{name} must be a positive length, got {value:g}", dimension=name)
    return value
