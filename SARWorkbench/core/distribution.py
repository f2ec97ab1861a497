"""Where an axis takes its size change: a share for each bin along it, by predicted distortion.

The axis is cut into bins at the ends of its protected ranges (exactly) and on a uniform grid.
Bin j has a length L_j, is free or fixed, and has a normal-change rate r_j: the area-weighted
mean change of the surface normals, per unit of stretch inside the bin and per unit length.
A triangle whose normal leans on the axis by gamma = |n . a| turns by about
gamma * sqrt(1 - gamma^2) radians per unit stretch c (a stretch s = 1 + c takes tan(phi) to
tan(phi) / s); its share of that, area-weighted and spread over its extent along the axis, is
its contribution to the bins it covers.

With c_j the stretch in bin j (slope 1 + c_j), a size change D = sum_j L_j c_j is distributed
by minimising the spread sum_j L_j c_j^2 (a stretch as even as possible) plus nu times the
predicted mean normal change sum_j L_j r_j |c_j|. The minimiser is closed-form up to one
number (Lagrange): c_j = clip(Lambda - nu r_j, 0, cap_j) on free bins, with Lambda fixed by the
target, so a solve is a sort of the bins' breakpoints. nu = 0 spreads evenly; a larger nu
leans on the flatter bins. :func:`distribute` picks nu by the budget: the least nu whose
predicted mean normal change stays within it (``within_budget``), or the largest nu that keeps
at least a share of the even spread (``keep_spread``).
"""

import numpy as np

from . import tol


def grid_edges(lo, hi, knots, cells, symmetric=False):
    """Bin edges along [lo, hi]: the knots (exactly) and a uniform grid between them.

    Parameters
    ----------
    lo, hi : float
    knots : (k,) float
        Positions that must be edges (ends of protected ranges); those outside (lo, hi) drop.
    cells : int
        Cells of the uniform grid.
    symmetric : bool
        Edges mirror-symmetric about the middle: bin j and bin B - 1 - j are mirror images.

    Returns
    -------
    (B + 1,) float
        Sorted, from lo to hi.
    """
    extent = hi - lo
    knots = np.asarray(knots, dtype=np.float64)
    knots = knots[(knots > lo) & (knots < hi)]
    grid = np.linspace(lo, hi, int(cells) + 1)[1:-1]
    close = tol.MIN_SLAB * extent
    if len(knots):
        # grid points next to a knot go: the knot keeps the exact position
        near = np.abs(grid[:, None] - knots[None, :]).min(axis=1) <= tol.GRID_SNAP * extent \
            if len(grid) * len(knots) <= 4_000_000 else _near_sorted(grid, np.sort(knots), tol.GRID_SNAP * extent)
        grid = grid[~near]
    points = np.r_[knots, grid]
    if symmetric:
        middle = 0.5 * (lo + hi)
        d = np.unique(np.abs(points - middle))
        d = d[(d > close) & (d < 0.5 * extent - close)]
        d = d[np.r_[True, np.diff(d) > close]] if len(d) else d  # one of near-equal distances
        edges = np.r_[lo, middle - d[::-1], middle, middle + d, hi]
    else:
        points = np.unique(points)
        edges = np.r_[lo, points, hi]
    keep = np.r_[True, np.diff(edges) > close]
    keep[-1] = True
    edges = edges[keep]
    if len(edges) > 2 and edges[-1] - edges[-2] <= close:
        edges = np.r_[edges[:-2], edges[-1]]
    return edges


def _near_sorted(values, sorted_knots, distance):
    k = np.clip(np.searchsorted(sorted_knots, values), 1, len(sorted_knots) - 1) if len(sorted_knots) > 1 \
        else np.zeros(len(values), np.int64)
    left = np.abs(values - sorted_knots[np.maximum(k - 1, 0)])
    right = np.abs(values - sorted_knots[np.minimum(k, len(sorted_knots) - 1)])
    return np.minimum(left, right) <= distance


def overlap_sums(edges, tri_lo, tri_hi, weights):
    """Per bin, the sum of each triangle's weight times the share of its extent inside the bin.

    With rho_t = w_t / (hi_t - lo_t), F(e) = sum_t rho_t (clip(e, lo_t, hi_t) - lo_t) at every
    edge comes from two prefix sums over the triangles' ends; a bin's sum is F(e_j+1) - F(e_j).
    Triangles of no extent along the axis add nothing.

    Parameters
    ----------
    edges : (B + 1,) float
    tri_lo, tri_hi : (m,) float
    weights : (m,) float

    Returns
    -------
    (B,) float
    """
    span = tri_hi - tri_lo
    keep = (span > 0) & (weights != 0)
    lo, hi, rho = tri_lo[keep], tri_hi[keep], weights[keep] / span[keep]
    count = len(edges)

    def ramp(start):
        # sum over triangles with start < e of rho (e - start), at every edge e
        k = np.searchsorted(edges, start, side="right")
        slope = np.cumsum(np.bincount(k, weights=rho, minlength=count + 1)[:count])
        offset = np.cumsum(np.bincount(k, weights=rho * start, minlength=count + 1)[:count])
        return edges * slope - offset

    f = ramp(lo) - ramp(hi)
    return np.maximum(np.diff(f), 0.0)


def solve(lengths, rates, free, caps, amount, nu):
    """The stretch magnitudes c_j = clip(Lambda - nu r_j, 0, cap_j) on free bins that sum to
    ``amount`` (sum_j L_j c_j), exactly; None when the caps cannot hold that much.

    Parameters
    ----------
    lengths, rates, caps : (B,) float
        Caps may be inf.
    free : (B,) bool
    amount : float
        |size change|, > 0.
    nu : float
        Weight of the normal change against the spread (length units), >= 0.

    Returns
    -------
    (B,) float or None
    """
    index = np.flatnonzero(free & (lengths > 0))
    if not len(index):
        return None
    L, start = lengths[index], nu * rates[index]
    end = start + caps[index]
    capped = np.isfinite(end)
    if not np.isinf(caps[index]).any() and float(np.dot(L, caps[index])) < amount * (1.0 - 1e-12):
        return None
    points = np.r_[start, end[capped]]
    dslope = np.r_[L, -L[capped]]
    order = np.argsort(points, kind="stable")
    points, dslope = points[order], dslope[order]
    slope = np.cumsum(dslope)
    reached = np.r_[0.0, np.cumsum(slope[:-1] * np.diff(points))]
    k = int(np.searchsorted(reached, amount, side="left")) - 1
    k = max(k, 0)
    if slope[k] <= 0:
        # the amount is reached exactly at a breakpoint where the slope drops to zero
        lam = points[k]
    else:
        lam = points[k] + (amount - reached[k]) / slope[k]
    c = np.zeros(len(lengths))
    c[index] = np.clip(lam - start, 0.0, caps[index])
    total = float(np.dot(lengths, c))
    if total <= 0:
        return None
    return c * (amount / total)  # the last rounding off the target goes into every bin alike


def mean_change(lengths, rates, c, shrinking=False):
    """Predicted area-weighted mean normal change, radians.

    A face leaning by a small angle phi on the axis turns by phi - atan(tan(phi) / s) ~
    phi |c| / s under a stretch s = 1 + c: first order rate times |c| / s, which saturates
    where the linear estimate would grow without bound.
    """
    c = np.asarray(c, dtype=np.float64)
    slope = 1.0 - c if shrinking else 1.0 + c
    return float(np.dot(lengths * rates, c / np.maximum(slope, 1e-12)))


def spread_length(lengths, c):
    """Effective stretched length (sum L c)^2 / sum L c^2: the length an even stretch of the
    same spread would take."""
    energy = float(np.dot(lengths, c * c))
    return float(np.dot(lengths, c)) ** 2 / energy if energy > 0 else 0.0


def distribute(lengths, rates, free, caps, amount, extent, *, budget=None, keep_spread=None,
               shrinking=False):
    """Stretch magnitudes per bin for a size change, with nu chosen by one of two rules.

    Parameters
    ----------
    lengths, rates, caps : (B,) float
    free : (B,) bool
    amount : float
        |size change|, > 0.
    extent : float
        The axis' extent (scales nu).
    budget : float, optional
        ``within_budget``: the least nu whose predicted mean normal change (radians) is at most
        this; None when no nu gets there.
    shrinking : bool
        The change is a shrink (the magnitudes c are taken off the bins).
    keep_spread : float, optional
        ``keep_spread``: the largest nu whose spread length is at least this share of the even
        spread's (nu = 0).

    Returns
    -------
    (B,) float or None
    """
    even = solve(lengths, rates, free, caps, amount, 0.0)
    if even is None:
        return None
    if not np.any(rates[free] > 0):
        return even

    def at(t):
        return solve(lengths, rates, free, caps, amount, t * extent)

    if budget is not None:
        if mean_change(lengths, rates, even, shrinking) <= budget:
            return even
        lo, hi = -6.0, 9.0  # log10 of nu / extent
        best = at(10.0 ** hi)
        if best is None or mean_change(lengths, rates, best, shrinking) > budget:
            return None
        for _ in range(tol.DISTRIBUTION_STEPS):
            middle = 0.5 * (lo + hi)
            c = at(10.0 ** middle)
            if c is not None and mean_change(lengths, rates, c, shrinking) <= budget:
                hi, best = middle, c
            else:
                lo = middle
        return best
    goal = keep_spread * spread_length(lengths, even)
    lo, hi = -6.0, 9.0
    best = even
    if spread_length(lengths, at(10.0 ** lo)) < goal:
        return even
    for _ in range(tol.DISTRIBUTION_STEPS):
        middle = 0.5 * (lo + hi)
        c = at(10.0 ** middle)
        if c is not None and spread_length(lengths, c) >= goal:
            lo, best = middle, c
        else:
            hi = middle
    return best


def symmetrise(free, rates, caps):
    """Make bin properties mirror-symmetric (bin j and B - 1 - j): a bin stays free only when
    its mirror is, and takes the higher rate and the lower cap of the two."""
    return free & free[::-1], np.maximum(rates, rates[::-1]), np.minimum(caps, caps[::-1])


def is_mirror_symmetric(tri_lo, tri_hi, areas, classes, lo, hi, cells=tol.SYMMETRY_CELLS):
    """Whether a surface looks the same mirrored across the middle of [lo, hi].

    The area of the triangles, per class (how steeply they lean on the axis), spread over each
    triangle's extent along the axis as the distribution spreads its costs (triangles across the
    axis count where they stand), is profiled on a grid and compared with its mirror image; the
    model counts as symmetric when the two differ by at most ``tol.SYMMETRY_MISMATCH`` of the
    area. Neighbouring cells are blurred together first, so a part a little off its mirror place
    (by under a cell) still matches. A cheap test of the property the distribution needs (the
    same cost at mirrored places), not a proof of geometric symmetry.

    Parameters
    ----------
    tri_lo, tri_hi : (m,) float
        Each triangle's range along the axis.
    areas : (m,) float
    classes : (m,) int
        0..C-1 per triangle.
    lo, hi : float
    cells : int
        Cells across the extent.
    """
    extent = hi - lo
    if extent <= 0 or not len(areas) or areas.sum() <= 0:
        return False
    num_classes = int(classes.max()) + 1
    # in cell units the grid's edges are the integers 0..cells: a triangle's cell needs no search
    start = np.clip((tri_lo - lo) * (cells / extent), 0.0, cells)
    stop = np.clip((tri_hi - lo) * (cells / extent), 0.0, cells)
    span = stop - start
    flat = span <= 0
    density = np.where(flat, 0.0, areas / np.where(flat, 1.0, span))

    def ramp(at):
        # at every edge e, sum over triangles starting before e of density * (e - start), per class
        slot = (np.floor(at).astype(np.int64) + 1) * num_classes + classes
        size = (cells + 2) * num_classes
        slope = np.bincount(slot, weights=density, minlength=size).reshape(cells + 2, num_classes)
        offset = np.bincount(slot, weights=density * at, minlength=size).reshape(cells + 2, num_classes)
        edges = np.arange(cells + 1, dtype=np.float64)[:, None]
        return edges * np.cumsum(slope, axis=0)[:cells + 1] - np.cumsum(offset, axis=0)[:cells + 1]

    profile = np.maximum(np.diff(ramp(start) - ramp(stop), axis=0), 0.0)
    if flat.any():
        # across the axis: its position; one on an inner cell edge goes half to each side of it
        where = start[flat]
        cell = np.clip(np.floor(where).astype(np.int64), 0, cells - 1)
        on_edge = (where == np.floor(where)) & (where > 0) & (where < cells)
        w, k = areas[flat], classes[flat]
        size = cells * num_classes
        profile += np.bincount(cell * num_classes + k, weights=np.where(on_edge, 0.5 * w, w),
                               minlength=size).reshape(cells, num_classes)
        profile += np.bincount(np.clip(cell - 1, 0, cells - 1) * num_classes + k,
                               weights=np.where(on_edge, 0.5 * w, 0.0), minlength=size).reshape(cells, num_classes)
    blur = np.array([0.25, 0.5, 0.25])
    profile = np.apply_along_axis(np.convolve, 0, profile, blur, "same")
    mismatch = np.abs(profile - profile[::-1]).sum() / max(2.0 * float(profile.sum()), tol.TINY)
    return bool(mismatch <= tol.SYMMETRY_MISMATCH)
