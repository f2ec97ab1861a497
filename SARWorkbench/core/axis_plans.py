"""The plans of one axis' tiers: the clean runs (:func:`clean_plan`, tier ``slabs``) and the
graded ones (:func:`graded_plan`, tiers ``soft`` and ``spread``), with the folds they avoid."""


import numpy as np

from . import tol
from .distribution import (distribute, grid_edges, mean_change, overlap_sums,
                           spread_length, symmetrise)
from .folds import fold_deltas, fold_limits
from .smooth import smooth_stretch
from .ranges import free_gaps, inside, merge_ranges, mirrored, safe_knots, union
from .slabs import AXES, AxisAnalysis, Slab, make_slabs
from .axis_combine import merge_runs
from .axis_context import Plan

def fold_range(ctx, i, axis, bent):
    """(low, high): the size changes between which no bent triangle folds."""
    if not len(bent):
        return -np.inf, np.inf

    def limits(direction):
        return fold_limits(fold_deltas(ctx.points, ctx.faces, ctx.normals, bent, i,
                                       lambda x: axis.share_coordinate(x, direction)))

    high = limits("grow")[1] if axis.can_grow else np.inf
    low = limits("shrink")[0] if axis.can_shrink else -np.inf
    if axis.deep_from is not None and low <= axis.deep_from:
        # the first stage folds nothing: the second stage's folds count from where it starts
        # (measured on the unshrunk part: the first stage only shortened runs the second holds)
        low = axis.deep_from + limits("deep")[0]
    return low, high


def covered(tri_lo, tri_hi, ranges):
    """(m,) bool: triangles lying inside one of the merged ranges (they cannot bend)."""
    if not len(ranges):
        return np.zeros(len(tri_lo), bool)
    k = np.searchsorted(ranges[:, 0], tri_lo, side="right") - 1
    ok = k >= 0
    k = np.maximum(k, 0)
    return ok & (tri_lo >= ranges[k, 0]) & (tri_hi <= ranges[k, 1])


def clean_plan(ctx, i, options, hard, manual, bendable, tri_range, lo, hi, strategy, notes):
    """The clean runs with the short-run rule and the fold check; None when none is active."""
    extent = hi - lo
    min_gap = tol.MIN_SLAB * extent
    gaps = free_gaps(hard, lo, hi, min_gap)
    slabs = make_slabs(gaps, options.short_run, manual, min_gap)
    dropped = False
    spread = False
    if options.fold_check and not len(manual) and any(s.active for s in slabs):
        had_active = True

        def early_folds(slabs):
            """Triangles that would fold before the reference growth."""
            axis = AxisAnalysis(AXES[i], lo, hi, 0.0, (), tuple(slabs), "")
            if not axis.can_grow:
                return np.empty(0, np.int64)
            knots = axis.share_knots()[0][1:-1]
            index = ctx.bent(i, bendable, knots)
            deltas = fold_deltas(ctx.points, ctx.faces, ctx.normals, index, i, axis.share_coordinate)
            return index[(deltas > 0) & (deltas <= (options.growth - 1.0) * extent)]

        early = early_folds(slabs)
        if len(early) and options.short_run > 0:
            # stretching the short runs too makes the map closer to uniform across triangles
            # that span several runs, which is what keeps them from folding
            everything = make_slabs(gaps, 0.0, manual, min_gap)
            if not len(early_folds(everything)):
                slabs, early, spread = everything, early[:0], True
        tri_lo, tri_hi = tri_range
        for _ in range(8):
            if not len(early):
                break
            # move slab ends off the triangles that would fold
            forbidden = merge_ranges(tri_lo[early], tri_hi[early], 0.0)
            gaps = safe_knots(gaps, forbidden)
            gaps = gaps[gaps[:, 1] - gaps[:, 0] > min_gap]
            slabs = make_slabs(gaps, options.short_run, manual, min_gap)
            early = early_folds(slabs)
        dropped = had_active and not any(s.active for s in slabs)
    active = [s for s in slabs if s.active]
    if not active:
        return None, dropped
    if spread:
        notes.append("short runs stretch too: with the long runs alone, triangles spanning "
                     f"several runs would fold before {options.growth:g}x")
    runs = [(s.lo, s.hi, s.ratio, s.kind) for s in active]
    inactive = [(s.lo, s.hi) for s in slabs if not s.active]
    return Plan(strategy, runs, hard, inactive=inactive), dropped


def graded_plan(ctx, i, options, layout, tier, sign, amount, symmetric, gamma, tri_lo, tri_hi, lo, hi,
                 extra=None, limit=None):
    """A distribution over bins for one sign (tier "soft" or "spread"); None when it fails.

    ``extra`` are ranges it must keep out of as well (a first stage's runs); triangles leaning
    more than ``limit`` on the axis keep their range out (``tol.SOFT_GAMMA`` for "soft").

    Triangles that the distribution bends so far that they would fold before the reference
    size keep their range out of it (they translate), and the distribution is solved again, a
    few times at most.
    """
    extent = hi - lo
    groups = layout.groups
    deform = layout.deform("rigid")
    limit = tol.SOFT_GAMMA if limit is None else limit
    steep = layout.steep_ranges("rigid", limit) if limit < 1.0 else np.empty((0, 2))
    hard = union(steep, layout.group_ranges(groups, anchored_only=True), layout.setbacks,
                 np.empty((0, 2)) if extra is None else extra)
    clean_hard = union(layout.steep_ranges("rigid", options.epsilon), hard)
    weight = ctx.areas * (ctx.solid & deform & (gamma > options.epsilon)) * gamma * np.sqrt(
        np.clip(1.0 - gamma * gamma, 0.0, 1.0))
    total_area = float((ctx.areas * ctx.solid).sum())
    caps_value = np.inf if sign == "grow" else 1.0 - tol.SHRINK_MIN_SLOPE
    plan = None
    for _ in range(tol.FOLD_ROUNDS):
        if symmetric:
            hard = union(hard, mirrored(hard, lo, hi))
            clean_hard = union(clean_hard, mirrored(clean_hard, lo, hi))
        edges = grid_edges(lo, hi, np.r_[hard.ravel(), clean_hard.ravel()], tol.GRID_CELLS, symmetric)
        lengths = np.diff(edges)
        middles = 0.5 * (edges[:-1] + edges[1:])
        free = ~inside(middles, hard)
        clean = ~inside(middles, clean_hard)
        with np.errstate(invalid="ignore", divide="ignore"):
            rates = np.where(lengths > 0, overlap_sums(edges, tri_lo, tri_hi, weight) / (total_area * lengths), 0.0)
        rates[clean] = 0.0
        caps = np.full(len(lengths), caps_value)
        if symmetric:
            free, rates, caps = symmetrise(free, rates, caps)
        shrinking = sign == "shrink"
        if tier == "soft":
            c = distribute(lengths, rates, free, caps, amount, extent, budget=options.budget_rad,
                           shrinking=shrinking)
            if c is None or spread_length(lengths, c) < tol.SOFT_SPREAD * extent:
                return None
        else:
            c = distribute(lengths, rates, free, caps, amount, extent, keep_spread=tol.SPREAD_KEEP,
                           shrinking=shrinking)
            if (c is None or mean_change(lengths, rates, c, shrinking) > np.radians(tol.SPREAD_BUDGET_DEG)
                    or spread_length(lengths, c) < tol.SOFT_SPREAD * extent):
                return None
        # one stretch along each straight member, and no crease: the slope ramps (:mod:`.smooth`)
        smoothed = smooth_stretch(c, lengths, middles, free, caps, amount, extent,
                                  layout.members(symmetric, lo, hi))
        c = c if smoothed is None else smoothed
        shares = lengths * c / float(np.dot(lengths, c))
        kinds = np.where(clean, "clean", tier)
        runs = [(float(edges[j]), float(edges[j + 1]), float(shares[j]), str(kinds[j]))
                for j in np.flatnonzero(shares > 0)]
        strategy = tier + ("+rigid" if np.any(~groups.anchored) else "")
        plan = Plan(strategy, merge_runs(runs), hard, rigid=groups,
                     distortion=mean_change(lengths, rates, c, shrinking))
        if not options.fold_check:
            break
        early = early_folds(ctx, i, plan, deform & ~covered(tri_lo, tri_hi, hard), amount, sign, lo, hi)
        if not len(early):
            break
        hard = union(hard, np.column_stack([tri_lo[early], tri_hi[early]]))
        clean_hard = union(clean_hard, hard)
    return plan


def early_folds(ctx, i, plan, bendable, amount, sign, lo, hi):
    """Triangles a plan bends that would fold before the reference change (of the given sign)."""
    slabs = tuple(Slab(a, b, True, r, kind=k) for a, b, r, k in plan.runs)
    axis = AxisAnalysis(AXES[i], lo, hi, 0.0, (), slabs, "")
    knots = axis.share_knots()[0][1:-1]
    index = ctx.bent(i, bendable & ctx.solid, knots)
    deltas = fold_deltas(ctx.points, ctx.faces, ctx.normals, index, i, axis.share_coordinate)
    # the plan's shares sit in the "grow" slot of the throwaway axis: a shrink is delta < 0
    early = (deltas > 0) & (deltas <= amount) if sign == "grow" else (deltas < 0) & (deltas >= -amount)
    return index[early]
