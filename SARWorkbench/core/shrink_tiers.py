"""A shrink of seating with arms above its seat: the seat keeps its height before the legs shorten.

The height rule keeps the seat, the arms and a sleeping surface (:mod:`.function`); a shrink goes
above them (the back). Where the back above the arms cannot give a shrink (a sofa whose back
ends at its arms) or gives only part of it, the tier here keeps the seat alone next: the rest
goes between the seat and the arms (the arms get lower, the seat stays). :func:`.axis.analyze_axis`
takes it only where it reaches as far as the plan it replaces, so no height the plain rule
allows is refused; elsewhere the rest goes below the seat.
"""

import numpy as np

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
    plan or None
        The deep plan, or None when nothing between the seat and the arms can take the rest.
    """
    kept_low = np.asarray(kept_low, dtype=np.float64).reshape(-1, 2)
    # the kept plan's layout: both stages must move the same parts rigidly (the file carries
    # one set of rigid sample points); a seat's height has no mirror image: not mirrored
    return plan_directions(ctx, i, options, layout, strategies, False, union, manual, gamma, tri_range,
                           lo, hi, [], kept_low, stage_one=stage_one)[4]


def low_tier_shrink(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, kept_low,
                    plan_directions):
    """The whole shrink with ``kept_low`` kept, when nothing above the arms can give way.

    Parameters
    ----------
    ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, kept_low, plan_directions
        As :func:`low_tier_rest` has them.

    Returns
    -------
    (plan, plan or None, float or None) or None
        The (shrink, deep, deep_from) plans, or None when nothing between the seat and the arms
        can give way either.
    """
    kept_low = np.asarray(kept_low, dtype=np.float64).reshape(-1, 2)
    plans = plan_directions(ctx, i, options, layout, strategies, False, union, manual, gamma, tri_range,
                            lo, hi, [], kept_low)
    return None if plans[3] is None else tuple(plans[3:6])
