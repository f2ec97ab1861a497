"""A height shrink of seating or a bed in three stages: above the arms, between the seat and
the arms, below the seat.

The height rule keeps the seat, the arms and a sleeping surface (:mod:`.function`); a shrink goes
(1) above them (the back, the headboard) as far as that can give, (2) between the seat and the
arms (the arms get lower, the seat stays), (3) below the seat only for what is left. The map of
an axis has two stages (a shrink up to ``deep_from``, then the deep shares), so stages 1 and 2
share the first one when a third is needed: each takes its own amount over the same stretch of
the shrink (:func:`joined`), and the part below the seat is the deep stage. :func:`.axis.analyze_axis`
takes a plan here only where it reaches as far as the plan it replaces, so no height the plain
rule allows is refused.
"""

from dataclasses import replace

import numpy as np

from . import tol
from .axis_combine import merge_runs
from .axis_context import Plan
from .ranges import union


def low_tier_rest(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, kept_low,
                  stage_one, plan_directions):
    """The second stage of a shrink with ``kept_low`` kept, around the first stage's runs.

    Parameters
    ----------
    ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi
        As :func:`.axis.analyze_axis` has them (``layout``: the one its kept plan used).
    kept_low : (k, 2) float
        The ranges kept in this tier (the floor to the seat), in the mesh's unit.
    stage_one : (plan, float)
        The first stage (above the arms) and the size change it takes (> 0).
    plan_directions : callable
        :func:`.axis._plan_directions`.

    Returns
    -------
    (plan, float) or (None, None)
        The deep plan and the shrink it was planned for: the rest of the reference shrink, else
        the largest of ``tol.KEPT_SHRINK_FRACTIONS`` of it there is room for (the third stage,
        below the seat, takes what is left); (None, None) when nothing between the seat and the
        arms can give way.
    """
    kept_low = np.asarray(kept_low, dtype=np.float64).reshape(-1, 2)
    extent = hi - lo
    first = stage_one[1]
    rest = (1.0 - options.shrink) * extent - first
    for fraction in (1.0,) + tuple(tol.KEPT_SHRINK_FRACTIONS):
        # the second stage is planned for the reference shrink's rest (a share of it): the
        # options' reference shrink made first + that share
        here = options if fraction == 1.0 else replace(options, shrink=1.0 - (first + fraction * rest) / extent)
        # the kept plan's layout: both stages must move the same parts rigidly (the file carries
        # one set of rigid sample points); a seat's height has no mirror image: not mirrored
        plan = plan_directions(ctx, i, here, layout, strategies, False, union, manual, gamma, tri_range,
                               lo, hi, [], kept_low, stage_one=stage_one)[4]
        if plan is not None:
            return plan, fraction * rest
    return None, None


def low_tier_shrink(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, kept_low,
                    plan_directions):
    """The whole shrink with ``kept_low`` kept, when nothing above the arms can give way.

    Parameters
    ----------
    ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, kept_low, plan_directions
        As :func:`low_tier_rest` has them.

    Returns
    -------
    (plan, plan or None, float or None, float or None) or None
        The (shrink, deep, deep_from) plans and the shrink the shrink plan was made for when
        that is less than the reference shrink (else None), or None when nothing between the
        seat and the arms can give way either.
    """
    kept_low = np.asarray(kept_low, dtype=np.float64).reshape(-1, 2)
    plans = plan_directions(ctx, i, options, layout, strategies, False, union, manual, gamma, tri_range,
                            lo, hi, [], kept_low)
    return None if plans[3] is None else (*plans[3:6], plans[7])


def part_room(ctx, i, plan, level):
    """The shrink a first stage may take before a separate part lying above ``level`` (the
    kept surfaces' height) is down to ``tol.KEPT_PART_HEIGHT`` of its height, in the mesh's unit
    (inf when none lies there or none shrinks).

    Parameters
    ----------
    ctx : Context
    i : int
        The axis.
    plan : Plan
        The first stage.
    level : float
        The height above which the parts counted lie, in the mesh's unit.
    """
    parts = ctx.parts
    if not parts.count:
        return np.inf
    runs = [(a, b, share) for a, b, share, _ in plan.runs if share > 0]
    if not runs:
        return np.inf
    # w(x): the stage's share below x, flat between its runs
    knots = np.array([v for a, b, _ in runs for v in (a, b)])
    cumulative = np.cumsum([share for _, _, share in runs])
    w = np.column_stack([cumulative - [share for _, _, share in runs], cumulative]).ravel()
    lo, hi = parts.lo[:, i], parts.hi[:, i]
    above = lo >= level
    taken = np.interp(hi[above], knots, w) - np.interp(lo[above], knots, w)
    height = (hi - lo)[above]
    shrinks = taken > 0
    if not shrinks.any():
        return np.inf
    return float(np.min((1.0 - tol.KEPT_PART_HEIGHT) * height[shrinks] / taken[shrinks]))


def give(plan, wanted):
    """The shrink a plan takes as a stage of its own: at most ``wanted``, and no more than
    leaves its tightest run at ``tol.SHRINK_MIN_SLOPE`` of its length, in the mesh's unit."""
    room = min(((1.0 - tol.SHRINK_MIN_SLOPE) * (b - a) / share for a, b, share, _ in plan.runs if share > 0),
               default=0.0)
    return min(room, wanted)


def joined(first, first_amount, second, second_amount):
    """One stage in which two plans with disjoint runs each take their amount (> 0) together.

    A shrink by s up to ``first_amount + second_amount`` moves each run of ``first`` by
    s * first_amount / (first_amount + second_amount) of its share, and so for ``second``: both
    reach their amount at the stage's end. Both must move the same parts rigidly.
    """
    total = first_amount + second_amount
    runs = sorted([(a, b, share * first_amount / total, kind) for a, b, share, kind in first.runs if share > 0]
                  + [(a, b, share * second_amount / total, kind) for a, b, share, kind in second.runs if share > 0])
    graded = ("soft", "spread")
    # a clean plan's run ends stay knots (:func:`.axis_combine.combine`): name the stage after it
    strategy = second.strategy if first.strategy.startswith(graded) else first.strategy
    return Plan(strategy, merge_runs(runs), second.protected, rigid=first.rigid if first.rigid is not None
                else second.rigid, distortion=max(first.distortion, second.distortion))


def three_stages(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, wanted, above, first,
                 between, between_wanted, needed, plan_directions, reach):
    """A shrink that keeps the seat as far as stages 1 and 2 can give, then goes below it.

    Parameters
    ----------
    ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, plan_directions
        As :func:`low_tier_rest` has them.
    wanted : float
        The reference shrink (> 0), in the mesh's unit.
    above : plan or None
        Stage 1 (above the arms), or None when nothing there gives way.
    first : float
        The shrink stage 1 takes (0 without it).
    between : plan
        Stage 2 (between the seat and the arms), its runs apart from stage 1's.
    between_wanted : float
        The shrink stage 2 was planned for.
    needed : float
        The reach (:func:`.axis._shrink_reach`) of the plan the stages replace: they must reach
        as far, so that keeping the seat never raises the lowest height.
    reach : callable
        :func:`.axis._shrink_reach`.

    Returns
    -------
    (plan, plan, float) or None
        The (shrink, deep, deep_from) plans: stages 1 and 2 together, then below the seat; None
        when stage 2 gives nothing, or nothing below takes the rest as far as ``needed``.
    """
    second = give(between, between_wanted)
    seat_kept = first + second
    if second <= 0:
        return None
    stage = between if above is None else joined(above, first, between, second)
    # the third stage is planned for the rest of the reference shrink (where stages 1 and 2 reach
    # that on their own, for the least share of it any stage is planned for), else, reaching
    # less far than ``needed``, for the whole reference shrink: a plan for more spreads wider
    rest = max(wanted - seat_kept, tol.KEPT_SHRINK_FRACTIONS[-1] * wanted)
    for deep_wanted in (rest, wanted) if rest < wanted else (rest,):
        here = replace(options, shrink=1.0 - (seat_kept + deep_wanted) / (hi - lo))
        # the kept plan's layout: the three stages move the same parts rigidly
        deep = plan_directions(ctx, i, here, layout, strategies, False, union, manual, gamma, tri_range, lo, hi, [],
                               np.empty((0, 2)), stage_one=(stage, seat_kept))[4]
        if deep is None or not (stage.rigid is None or deep.rigid is None or stage.rigid is deep.rigid):
            continue
        if reach(stage, deep, -seat_kept) >= needed:
            return stage, deep, -seat_kept
    return None
