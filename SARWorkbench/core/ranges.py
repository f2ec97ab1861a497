"""Ranges along an axis: merging them, the gaps between them, mirroring them."""

import numpy as np


def merge_ranges(lo, hi, min_gap=0.0):
    """Merge closed ranges into disjoint ones.

    Works on the sorted starts and the sorted ends separately (two sorts, no argsort): after the
    k-th smallest end, k+1 ranges have ended, and if the (k+1)-th smallest start lies beyond it,
    all k+1 that started have ended, so the gap between them is free.

    Parameters
    ----------
    lo, hi : (k,) float
        Range ends, lo <= hi.
    min_gap : float
        Gaps no longer than this are closed.

    Returns
    -------
    (r, 2) float
        Disjoint ranges sorted along the axis.
    """
    if len(lo) == 0:
        return np.empty((0, 2))
    if min_gap == 0.0:
        lo, hi = _join_neighbours(lo, hi)
    starts, ends = np.sort(lo), np.sort(hi)
    gap = starts[1:] - ends[:-1] > min_gap
    return np.column_stack([np.r_[starts[:1], starts[1:][gap]], np.r_[ends[:-1][gap], ends[-1:]]])


def _join_neighbours(lo, hi):
    """Fewer ranges with the same union: each run of consecutive ranges in which every range
    overlaps or touches the next becomes one, from the run's lowest start to its highest end
    (such a chain's union has no gap), over again while that halves them. The triangles of a
    mesh come in neighbourhoods (strips, fans, the faces of a file one after the other), so
    the runs are long and the sorts after it have little to do."""
    while len(lo) > 1:
        apart = (lo[1:] > hi[:-1]) | (lo[:-1] > hi[1:])
        starts = np.flatnonzero(np.r_[True, apart])
        joined = 2 * len(starts) <= len(lo)
        lo, hi = np.minimum.reduceat(lo, starts), np.maximum.reduceat(hi, starts)
        if not joined:
            break
    return lo, hi


def free_gaps(ranges, lo, hi, min_gap):
    """(g, 2) float: the parts of [lo, hi] no range covers, longer than min_gap."""
    ranges = np.asarray(ranges, dtype=np.float64).reshape(-1, 2)
    edges_lo = np.r_[lo, ranges[:, 1]]
    edges_hi = np.r_[ranges[:, 0], hi]
    edges_lo = np.maximum(edges_lo, lo)
    edges_hi = np.minimum(edges_hi, hi)
    keep = edges_hi - edges_lo > min_gap
    return np.column_stack([edges_lo[keep], edges_hi[keep]])


def union(*range_sets):
    """(r, 2) float: the merged union of several sets of ranges."""
    stacked = np.vstack([np.asarray(r, dtype=np.float64).reshape(-1, 2) for r in range_sets])
    return merge_ranges(stacked[:, 0], stacked[:, 1])


def mirrored(ranges, lo, hi):
    """(r, 2) float: ranges reflected across the middle of [lo, hi]."""
    ranges = np.asarray(ranges, dtype=np.float64).reshape(-1, 2)
    return np.column_stack([lo + hi - ranges[:, 1], lo + hi - ranges[:, 0]])[::-1]


def inside(points, ranges):
    """(p,) bool: which points lie strictly inside one of the disjoint sorted ranges."""
    ranges = np.asarray(ranges, dtype=np.float64).reshape(-1, 2)
    if not len(ranges):
        return np.zeros(len(points), bool)
    k = np.searchsorted(ranges[:, 0], points, side="left") - 1
    valid = k >= 0
    k = np.maximum(k, 0)
    return valid & (points > ranges[k, 0]) & (points < ranges[k, 1])


def safe_knots(gaps, forbidden):
    """Shrink gaps so that their ends lie in no forbidden open range.

    Parameters
    ----------
    gaps : (g, 2) float
    forbidden : (f, 2) float
        Merged ranges where no slab end may lie, sorted.

    Returns
    -------
    (g, 2) float
        Each gap's ends moved inwards past any forbidden range; emptied gaps have lo >= hi.
    """
    if not len(forbidden) or not len(gaps):
        return gaps
    lo, hi = gaps[:, 0].copy(), gaps[:, 1].copy()
    # the forbidden range holding each end, if any: the last one starting before it
    k = np.searchsorted(forbidden[:, 0], lo, side="left") - 1
    within = (k >= 0) & (lo < forbidden[np.maximum(k, 0), 1])
    lo[within] = forbidden[k[within], 1]
    k = np.searchsorted(forbidden[:, 0], hi, side="left") - 1
    within = (k >= 0) & (hi < forbidden[np.maximum(k, 0), 1])
    hi[within] = forbidden[k[within], 0]
    return np.column_stack([lo, hi])
