"""How one axis is analysed: where the size change goes along it.

A triangle whose normal leans on the axis (gamma = |n . a| > epsilon) would be distorted by a
stretch along it, so its extent along the axis is protected. The gaps between merged protected
ranges are clean runs (the paper's Scale Rectangles). Beyond the paper, each run takes a *share*
of the size change, and the analysis chooses the shares in tiers, separately for growing and for
shrinking (``docs/method.md`` has the equations):

``slabs``
    The clean runs, with the short-run rule: runs shorter than ``short_run`` times the longest
    keep their size, the others share the change in proportion to their length. Parts under
    ``tol.SMALL_PART`` of the axis never stretch (their range is protected). Used for growing
    when the runs cover at least ``tol.THIN_STRETCH`` of the axis, and not nearly all at its
    ends; for shrinking as far as they go (down to a slope of ``tol.SHRINK_MIN_SLOPE``), the
    next tier taking the rest of a deeper shrink (a second stage, ``deep``).
``soft``
    Otherwise, the change spreads over clean and gently curved runs (every triangle there leans
    at most ``tol.SOFT_GAMMA``): as evenly as the distortion budget allows, leaning on the
    flatter runs (:mod:`.distribution`). Small parts, and separate parts with no run of their
    own (a cushion, an ornament), move rigidly when they sit on a part that stretches; they keep
    the stretch out of their range when they touch a stretching part across the axis.
``spread``
    When nothing gently curved is left, the change spreads over every run that no rigid part
    holds, leaning on the flatter ones, and the predicted distortion is reported.
``rigid-parts``
    The clean runs with small parts moving rigidly instead of protecting their range (knobs
    side by side that cover an axis).

A model that looks mirror-symmetric along the axis gets a mirror-symmetric distribution. The
map of a size change delta is x -> x + delta * (w(x) - w(anchor)) with w the share of the change
below x: piecewise linear, strictly increasing while every run keeps a positive length, so a
watertight mesh stays watertight and protected triangles only translate.
"""

from dataclasses import replace

import numpy as np

from . import tol
from .errors import ResizeError
from .patterns import find_patterns, regular_slabs
from .ranges import free_gaps, merge_ranges, mirrored, union
from .shrink_tiers import low_tier_rest, low_tier_shrink, part_room, three_stages
from .slabs import AXES, DIRECTIONS, AxisAnalysis, switch_off
from .axis_combine import combine, explain, rigid_sample_points
from .axis_context import Plan
from .axis_layout import PartLayout
from .axis_plans import clean_plan, fold_range, graded_plan


def analyze_axis(ctx, i, options, disabled, manual, kept=None, fallback=True, kept_low=None):
    """The runs and shares of axis i (see the module docstring).

    ``kept`` are ranges (k, 2) that keep their size (the seat and arms of a chair along its
    height, :mod:`.function`): each direction is planned outside them first, and where that
    finds nothing (a stool's seat is at its top), as if there were none; with ``fallback``
    False it then keeps its size (a named dimension's runs: :mod:`.dimensions`). ``kept_low``
    (the seat alone, below the arms) is what a shrink too large for above them keeps next: its
    rest goes between them (:mod:`.shrink_tiers`) where that reaches as far as going below.
    """
    name = AXES[i]
    lo, hi = float(ctx.lo[i]), float(ctx.hi[i])
    extent = hi - lo
    eps = options.epsilon
    if extent <= 0:
        return AxisAnalysis(name, lo, hi, eps, (), (), "none",
                            notes=(f"the part is flat along {name}: nothing to stretch",))
    manual = _checked_manual(manual, name, lo, hi)
    gamma = np.abs(ctx.normals[:, i])
    tri_lo, tri_hi = tri_range = ctx.tri_range(i)
    notes = []
    strategies = () if len(manual) else options.strategies  # the user steers this axis by hand
    symmetric = bool(strategies) and ctx.symmetric(i, eps)
    layout = PartLayout.of(ctx, i, gamma, tri_lo, tri_hi) if "rigid-parts" in strategies else None

    def protect(ranges):
        merged = union(ranges)
        return union(merged, mirrored(merged, lo, hi)) if symmetric else merged

    kept = np.empty((0, 2)) if kept is None else np.asarray(kept, dtype=np.float64).reshape(-1, 2)
    free_layout = layout
    if len(kept):
        # a seat's height has no mirror image: a plan around kept ranges is not mirrored
        if layout is not None:
            layout = PartLayout.of(ctx, i, gamma, tri_lo, tri_hi, above=float(kept[:, 1].max()))
        plans = _plan_directions(ctx, i, options, layout, strategies, False, union, manual, gamma,
                                 tri_range, lo, hi, notes, kept)
    else:
        plans = _plan_directions(ctx, i, options, layout, strategies, symmetric, protect, manual, gamma,
                                 tri_range, lo, hi, notes, kept)
    free_plans = None
    free = None
    wanted = (1.0 - options.shrink) * extent
    reach = (plans[7] if plans[7] is not None else _shrink_reach(*plans[3:6])) if plans[3] is not None else 0.0
    if fallback and len(kept) and plans[3] is not None and reach < wanted:
        # above the seat is too short for the shrink: it gives way first, down to a quarter of
        # its length, and the rest goes where it would without the seat (a second stage)
        free = _plan_directions(ctx, i, options, free_layout, strategies, symmetric, protect, manual, gamma,
                                tri_range, lo, hi, notes, np.empty((0, 2)))
        above = plans[3]
        # no deeper than leaves a part above the seat, arms or sleeping surface squashed flat
        first = min(reach, above.length * (1.0 - tol.SHRINK_MIN_SLOPE), part_room(ctx, i, above, float(kept[:, 1].max())))
        plans = list(plans)
        # the rest: planned around the first stage's runs, else the plain plan's first stage;
        # never less reach than the plain plan (a shrink it allows stays allowed)
        candidates = []
        if plans[4] is None and first > 0:
            # with the kept plan's layout first (not mirrored, as the kept plan): both stages then
            # move the same parts rigidly
            tries = ([] if layout is free_layout else [(layout, False, union)]) + [(free_layout, symmetric, protect)]
            candidates = [_plan_directions(ctx, i, options, here, strategies, mirror, ranges, manual, gamma, tri_range,
                                           lo, hi, [], np.empty((0, 2)), stage_one=(above, first))[4]
                          for here, mirror, ranges in tries] + [free[3]]
        rest = next((r for r in candidates if r is not None and (
            above.rigid is None or r.rigid is None or above.rigid is r.rigid) and
            first + _shrink_reach(r, None, None) >= min(wanted, _shrink_reach(*free[3:6]))), None)
        between = False
        staged = None
        if kept_low is not None and plans[4] is None and first > 0:
            # the seat kept too, where that reaches as far as the plan it replaces (any size)
            low, low_wanted = low_tier_rest(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi,
                                            kept_low, (above, first), _plan_directions)
            reach_else = first + _shrink_reach(rest, None, None) if rest is not None else \
                _shrink_reach(*free[3:6]) if free[3] is not None else 0.0
            same_rigid = low is not None and (above.rigid is None or low.rigid is None or above.rigid is low.rigid)
            # alone only when planned for all the rest: it must reach as far as the plan it replaces
            between = same_rigid and low_wanted >= wanted - first and first + _shrink_reach(low, None, None) >= reach_else
            if same_rigid and not between:
                # between the seat and the arms cannot reach as far alone: below it for what is left
                staged = three_stages(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, wanted,
                                      above, first, low, low_wanted, reach_else, _plan_directions, _shrink_reach)
            rest = low if between else rest
        if staged is not None:
            plans[3:6] = staged
            notes.append(f"shrinking: above the seat, arms or sleeping surface and between the seat and the arms "
                         f"give way first ({-staged[2] / extent:.1%} of {name}: the seat keeps its height, the "
                         "arms get lower); beyond, the rest goes below the seat")
        elif rest is not None:
            plans[4], plans[5] = rest, -first
            notes.append(f"shrinking: above the seat, arms or sleeping surface gives way first, down to "
                         f"{tol.SHRINK_MIN_SLOPE:.0%} of its length ({first / extent:.1%} of {name}); "
                         + ("beyond, the rest goes between the seat and the arms (the seat keeps its height, "
                            "the arms get lower)" if between else "beyond, the rest goes below them too"))
        else:
            plans[3:6] = None, None, None
    if fallback and kept_low is not None and plans[3] is None:
        # nothing above the arms can give way: between the seat and the arms, before below
        low = low_tier_shrink(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, kept_low,
                              _plan_directions)
        staged = None
        if low is not None:
            # never less reach than the plain plan: a shrink it allows stays allowed
            free = _plan_directions(ctx, i, options, free_layout, strategies, symmetric, protect, manual, gamma,
                                    tri_range, lo, hi, notes, np.empty((0, 2))) if free is None else free
            low, planned_low = low[:3], low[3]
            if free[3] is not None and _shrink_reach(*low) < _shrink_reach(*free[3:6]):
                if low[1] is None:
                    # between the seat and the arms as far as it gives, then below the seat
                    staged = three_stages(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi,
                                          wanted, None, 0.0, low[0], wanted if planned_low is None else planned_low,
                                          _shrink_reach(*free[3:6]), _plan_directions, _shrink_reach)
                low = None
        if staged is not None:
            plans = list(plans)
            plans[3:6] = staged
            notes.append(f"shrinking: nothing above the arms can take the change of {name}; it goes between the "
                         f"seat and the arms first ({-staged[2] / extent:.1%} of {name}: the seat keeps its "
                         "height, the arms get lower), beyond it below the seat")
        elif low is not None:
            plans = list(plans)
            plans[3:6] = low
            notes.append(f"shrinking: nothing above the arms can take the change of {name}; it goes between the "
                         "seat and the arms (the seat keeps its height, the arms get lower)")
    if fallback and len(kept) and (plans[2] is None or plans[3] is None):
        if free is None:
            free = _plan_directions(ctx, i, options, free_layout, strategies, symmetric, protect, manual,
                                    gamma, tri_range, lo, hi, notes, np.empty((0, 2)))
        below = [verb for verb, k in (("growing", 2), ("shrinking", 3)) if plans[k] is None and free[k] is not None]
        if plans[2] is None and plans[3] is None:
            plans = free_plans = free
            layout = free_layout
        else:
            plans = list(plans)
            if plans[2] is None:
                plans[2] = free[2]
            if plans[3] is None:
                plans[3:6] = free[3:6]
        if below:
            notes.append(f"{' and '.join(below)}: nothing above the seat, arms or sleeping surface can take "
                         f"the change of {name}, so it goes below them")
    plan0, fold_dropped, grow, shrink, deep, deep_from, hard0, _ = plans
    if len(kept) and plans is not free_plans:
        symmetric = False
    if grow is None and shrink is None:
        if fold_dropped:
            notes.append(f"slabs along {name} were dropped: triangles spanning them would fold "
                         f"over before {options.growth:g}x")
        notes.append(f"no stretchable region along {name}: every run is protected or too short")
        return AxisAnalysis(name, lo, hi, eps, tuple(map(tuple, hard0.tolist())), (), "none",
                            notes=tuple(notes), symmetric=symmetric)

    plans = {"grow": grow, "shrink": shrink, "deep": deep}
    slabs = combine(plans, extent)
    patterns = ()
    if strategies:
        slabs, patterns = _patterns(ctx, i, layout, hard0, kept, slabs, options.patterns,
                                    (1.0 - options.shrink) * extent, deep_from)
    if len(disabled):
        # numbered as the finished analysis shows them, whatever produced them
        slabs = switch_off(slabs, disabled)
        if not any(s.active for s in slabs):
            notes.append(f"every slab along {name} is switched off: it keeps its size")
    if deep is not None and not any(s.active and s.deep_ratio > 0 for s in slabs):
        deep, deep_from = None, None
    axis = AxisAnalysis(name, lo, hi, eps, (), slabs, grow.strategy if grow else "none",
                        symmetric=symmetric, shrink_strategy=shrink.strategy if shrink else "none",
                        deep_from=deep_from, deep_strategy=deep.strategy if deep else None)

    # rigid parts: the free groups of the plans in use, each at its sample point
    rigid_vertices, rigid_samples, room, count = rigid_sample_points(ctx, layout, axis, plans, lo, hi)
    protected = union(*[p.protected for p in plans.values() if p is not None])
    fold = (-np.inf, np.inf)
    bent = np.empty(0, np.int64)
    if options.fold_check and axis.can_resize:
        rigid_face = np.zeros(len(ctx.faces), bool)
        if rigid_vertices is not None and len(rigid_vertices):
            moving = np.zeros(len(ctx.points), bool)
            moving[rigid_vertices] = True
            rigid_face = moving[ctx.faces[:, 0]]
        candidates = ctx.solid & ~rigid_face
        knots = np.unique(np.concatenate([axis.share_knots(d)[0][1:-1] for d in DIRECTIONS]))
        bent = ctx.bent(i, candidates, knots)
        fold = fold_range(ctx, i, axis, bent)

    explain(notes, name, extent, options, plans, symmetric, count, plan0, deep_from)
    if layout is not None and len(layout.setbacks):
        notes.append(f"{len(layout.setbacks)} setback(s) keep their size (from a panel's edge to the hardware or "
                     "holes nearest it): " + ", ".join(f"{a:.6g}..{b:.6g}" for a, b in layout.setbacks[:6])
                     + (" ..." if len(layout.setbacks) > 6 else ""))
    share = axis.active_length / extent
    if axis.can_grow and share < tol.THIN_STRETCH:
        slope = 1 + (options.growth - 1) / share
        notes.append(f"only {share:.1%} of {name} stretches: at {options.growth:g}x those runs grow "
                     f"{slope:.0f}-fold, so gaps between parts may open or bands show; check the result")
    shrink_distortion = (deep or shrink).distortion if (deep or shrink) else 0.0
    return replace(axis, protected=tuple(map(tuple, protected.tolist())), num_rigid_parts=count,
                   distortion_deg=float(np.degrees(grow.distortion)) if grow else 0.0,
                   shrink_distortion_deg=float(np.degrees(shrink_distortion)),
                   fold_low=fold[0], fold_high=fold[1], rigid_room=room, notes=tuple(notes),
                   rigid_vertices=rigid_vertices, rigid_samples=rigid_samples, bent=bent,
                   patterns=patterns)


def _patterns(ctx, i, layout, protected, kept, slabs, mode, reach, deep_from=None):
    """The patterns along axis i (:func:`.patterns.find_patterns`) and the runs with them made
    regular, unless the mode is "stretch", as long as the axis can still shrink by ``reach``;
    patterns reaching into kept ranges are left alone."""
    lo, hi = float(ctx.lo[i]), float(ctx.hi[i])
    found = find_patterns(i, ctx.parts if layout is not None else None, protected,
                          float((ctx.hi - ctx.lo).max()), layout.rigid if layout is not None else None, (lo, hi))
    found = tuple(p for p in found if not len(kept) or np.all((p.hi <= kept[:, 0]) | (p.lo >= kept[:, 1])))
    if mode == "stretch" or not found:
        return slabs, found
    slabs, made = regular_slabs(slabs, lo, hi, AXES[i], found, tol.MIN_SLAB * (hi - lo), reach, deep_from)
    made_at = {(p.lo, p.hi) for p in made}
    return slabs, tuple(next((m for m in made if (m.lo, m.hi) == (p.lo, p.hi)), p) if (p.lo, p.hi) in made_at
                        else p for p in found)


def _plan_directions(ctx, i, options, layout, strategies, symmetric, protect, manual, gamma, tri_range,
                     lo, hi, notes, kept, stage_one=None):
    """(plan0, fold_dropped, grow, shrink, deep, deep_from, hard0, planned): the clean runs and
    the plans of each direction, outside the ranges ``kept`` (which may be empty), the protected
    ranges of the clean runs, and the shrink the shrink plan was made for when it could not be
    made for the reference shrink (else None). ``stage_one`` (plan, amount) is a first stage
    of the shrink made elsewhere (above a seat): the second stage is planned around its runs."""
    extent = hi - lo
    eps = options.epsilon
    tri_lo, tri_hi = tri_range
    # tier 0: the clean runs; every small part's range protected
    if layout:
        deform0 = layout.deform("small")
        steep0 = union(layout.steep_ranges("small", eps), layout.setbacks)
        if len(layout.setbacks) and not len(free_gaps(protect(union(steep0, layout.group_ranges(layout.groups0),
                                                                      kept)), lo, hi, tol.MIN_SLAB * extent)):
            layout.setbacks = np.empty((0, 2))  # they would leave nothing free: the plain rule
            steep0 = layout.steep_ranges("small", eps)
    else:
        deform0 = np.ones(len(ctx.faces), bool)
        steep0 = merge_ranges(tri_lo[ctx.solid & (gamma > eps)], tri_hi[ctx.solid & (gamma > eps)])
    riding = layout.riding() if layout else None  # accessories ride on the part under them
    held = layout.group_ranges(layout.groups0, riding=riding) if layout else np.empty((0, 2))
    hard0 = protect(union(steep0, held, kept))
    # (a triangle inside a protected range cannot span a clean run's end: no need to exclude it)
    plan0, fold_dropped = clean_plan(ctx, i, options, hard0, manual, deform0, tri_range, lo, hi, "slabs", notes)
    if plan0 is not None and riding is not None and riding.any():
        plan0.rigid = layout.groups0  # (the small parts' groups it protects stay where the map is flat)
    if plan0 is None and layout and layout.groups0.count:
        # small parts ride along instead of protecting their range (knobs covering an axis)
        free0 = layout.groups0
        hard0r = protect(union(steep0, layout.group_ranges(free0, anchored_only=True), kept))
        plan0, _ = clean_plan(ctx, i, options, hard0r, manual, deform0, tri_range, lo, hi, "rigid-parts", notes)
        if plan0 is not None:
            plan0.rigid = free0

    tiers = [t for t in ("soft", "spread") if t in strategies] if layout is not None else []
    # (outside kept ranges a plan lies where it must: at the ends is no fault then)
    ends_only = not len(kept) and plan0 is not None and plan0.outer_share(lo, hi) > tol.OUTER_SHARE

    def graded(sign, amount, extra=None):
        if len(kept):
            extra = kept if extra is None else union(extra, kept)
        # the spread tier keeps faces that face the axis, whose texture would turn; an untextured
        # model lets them tilt too when that leaves too little (a tufted back, a draped cloth)
        attempts = [(t, tol.SOFT_GAMMA) if t == "soft" else (t, tol.FACING_GAMMA) for t in tiers]
        if "spread" in tiers and not ctx.textured:
            attempts.append(("spread", 1.0))
        # a plan whose stretch cannot be kept free of creases (:mod:`.smooth`) is still taken
        # before a later tier: that one bends more of the surface (a soft seat would spread over
        # its curved frame; on a textured model, faces facing the axis would tilt, which DESIGN.md's
        # texture contract forbids), which reads worse than a ramp steeper than the bound
        for tier, limit in attempts:
            plan = graded_plan(ctx, i, options, layout, tier, sign, amount, symmetric,
                                gamma, tri_lo, tri_hi, lo, hi, extra, limit)
            if plan is not None and ends_only and plan.outer_share(lo, hi) > tol.OUTER_SHARE:
                plan = None  # no better than the clean runs at the ends: keep those
            if plan is not None:
                return plan
        return None

    def boards_plan(held=None):
        """The clean runs inside boards (a board's thickness), outside ``held``: the last to give."""
        if layout is None or not len(layout.boards):
            return None
        hard = protect(union(steep0, layout.group_ranges(layout.groups0, boards=False),
                             np.empty((0, 2)) if held is None else held, kept))
        gaps = free_gaps(hard, lo, hi, tol.MIN_SLAB * extent)
        if not len(gaps):
            return None
        total = float((gaps[:, 1] - gaps[:, 0]).sum())
        runs = [(float(a), float(b), float((b - a) / total), "clean") for a, b in gaps]
        return Plan("slabs", runs, hard)

    # growing: the clean runs when they are up to it, else the first graded tier that works, and
    # boards' thickness only when nothing else can
    grow = plan0
    if tiers and (plan0 is None or plan0.length < tol.THIN_STRETCH * extent or ends_only):
        grow = graded("grow", (options.growth - 1.0) * extent) or plan0
    if grow is None:
        grow = boards_plan()
    # shrinking: the clean runs as far as they go, then a second stage for the rest: a graded
    # tier, else the boards' thickness
    shrink, deep, deep_from = plan0, None, None
    wanted = (1.0 - options.shrink) * extent
    planned = None   # the shrink a graded plan was made for, when it is less than the reference
    if stage_one is not None:
        shrink, first = stage_one
        held = np.array([(a, b) for a, b, share, _ in shrink.runs if share > 0])
        deep = (graded("shrink", wanted - first, held) if tiers else None) or boards_plan(held)
        deep_from = -first if deep is not None else None
    elif layout is not None and wanted > 0:
        if plan0 is None or ends_only:
            shrink = (graded("shrink", wanted) if tiers else None) or plan0 or boards_plan()
            # outside kept ranges there may be room for part of it only: plan for that part
            for fraction in (tol.KEPT_SHRINK_FRACTIONS if len(kept) and tiers and shrink is None else ()):
                shrink = graded("shrink", fraction * wanted)
                if shrink is not None:
                    planned = fraction * wanted
                    break
        else:
            first = plan0.length * (1.0 - tol.SHRINK_MIN_SLOPE)
            if first < wanted:
                held = np.array([(a, b) for a, b, share, _ in plan0.runs if share > 0])
                deep = (graded("shrink", wanted - first, held) if tiers else None) or boards_plan(held)
                deep_from = -first if deep is not None else None

    return plan0, fold_dropped, grow, shrink, deep, deep_from, hard0, planned


def _shrink_reach(shrink, deep, deep_from):
    """How far a shrink plan (with its second stage) can go before a run vanishes: a clean run
    at no length, a curved one at ``tol.CRUSHED`` of it (as :attr:`AxisAnalysis.deepest_shrink`)."""
    def vanish(plan):
        return min((((1.0 if kind in ("clean", "manual") else 1.0 - tol.CRUSHED) * (b - a) / share)
                    for a, b, share, kind in plan.runs if share > 0), default=0.0)

    return vanish(shrink) if deep is None else -deep_from + vanish(deep)


def _checked_manual(manual, name, lo, hi):
    """Hand-made slabs as an (k, 2) array, clipped to the extent; nonsense is refused."""
    runs = []
    for run in manual:
        try:
            a, b = (float(v) for v in run)
        except (TypeError, ValueError):
            raise ResizeError(f"a slab by hand along {name} is two numbers (lo, hi), got {run!r}") from None
        if not (np.isfinite(a) and np.isfinite(b)) or a >= b:
            raise ResizeError(f"a slab by hand along {name} needs finite lo < hi, got ({a:g}, {b:g})")
        if b <= lo or a >= hi:
            raise ResizeError(f"the slab by hand ({a:g}, {b:g}) lies outside {name}'s extent "
                              f"[{lo:.6g}, {hi:.6g}]")
        runs.append((max(a, lo), min(b, hi)))
    return np.array(runs, dtype=np.float64).reshape(-1, 2)
