"""One axis' plans for growing, shrinking and a deep shrink joined into its analysis: the runs
and their shares, the rigid parts' sample points, and the notes that explain them."""


import numpy as np

from . import tol
from .slabs import DIRECTIONS, join_run, runs_to_slabs

def merge_runs(runs):
    """Join neighbouring runs of one kind that stretch alike (same share per length)."""
    out = []
    for a, b, share, kind in runs:
        if out:
            pa, pb, ps, pk = out[-1]
            if pk == kind and abs(pb - a) <= 0.0 and abs(ps / (pb - pa) - share / (b - a)) <= \
                    tol.SAME_DENSITY * max(ps / (pb - pa), share / (b - a)):
                out[-1] = (pa, b, ps + share, pk)
                continue
        out.append((a, b, share, kind))
    return out


def combine(plans, extent):
    """One list of runs from the plans of each direction (any may be None).

    The plans' ends are joined into one set of knots (ends closer than ``tol.MIN_SLAB`` of the
    extent are one knot: the clean runs' exact ends and a grid's rounding of them); each piece
    between knots takes each plan's stretch density there, and neighbouring pieces that agree
    join again.
    """
    used = [p for p in plans.values() if p is not None]
    ends = np.array(sorted({v for p in used for a, b, _, _ in p.runs for v in (a, b)}
                           | {v for p in used for a, b in p.inactive for v in (a, b)}))
    if len(ends) < 2:
        return ()
    close = tol.MIN_SLAB * extent
    knots = ends[np.r_[True, np.diff(ends) > close]]
    pieces = len(knots) - 1
    # the ends of clean runs stay ends: a face across the axis lies there (an exact resize cuts
    # its solid at them), however alike the runs on either side stretch
    kept = {int(np.argmin(np.abs(knots - v))) for p in used if not p.strategy.startswith(("soft", "spread"))
            for a, b, _, _ in p.runs for v in (a, b)}

    def at(v):
        return int(np.argmin(np.abs(knots - v)))

    share = {d: np.zeros(pieces) for d in DIRECTIONS}
    kinds = np.array([""] * pieces, dtype=object)
    for d in ("deep", "shrink", "grow"):  # the growth's kind wins where several stretch a piece
        plan = plans.get(d)
        if plan is None:
            continue
        for a, b, r, kind in plan.runs:
            j0, j1 = at(a), at(b)
            if j1 <= j0:
                continue  # a sliver between knots that are one: its share goes to the others
            piece = knots[j0 + 1:j1 + 1] - knots[j0:j1]
            share[d][j0:j1] += r * piece / piece.sum()
            kinds[j0:j1] = kind
    inactive = np.zeros(pieces, bool)
    for plan in used:
        for a, b in plan.inactive:
            inactive[at(a):at(b)] = True
    runs = []  # [lo, hi, {direction: share}, kind, active]
    for j in range(pieces):
        a, b = float(knots[j]), float(knots[j + 1])
        kind = kinds[j] or "clean"
        here = {d: share[d][j] for d in DIRECTIONS}
        if any(v > 0 for v in here.values()):
            join_run(runs, a, b, here, kind, joinable=j not in kept)
        elif inactive[j]:
            runs.append([a, b, here, kind, False])
    return runs_to_slabs(runs)


def rigid_sample_points(ctx, layout, axis, plans, lo, hi):
    """Vertices of the parts that ride along rigidly, the coordinate at which each evaluates
    the map, the room they leave for shrinking, and how many parts move.

    A group's sample point is its centre, moved where a shrink down to the axis' limit would
    otherwise push the group out past an end of the extent: at the deepest shrink D, the share
    of it below the sample point must lie within [D - room_above, room_below], so the extent
    stays exact (growing can never push a group out).
    """
    used = [p for p in plans.values() if p is not None and p.rigid is not None]
    if not used or layout is None:
        return None, None, np.inf, 0
    groups = used[0].rigid
    free = np.flatnonzero(~groups.anchored)
    if not len(free):
        return None, None, np.inf, 0
    parts = ctx.parts
    member = np.flatnonzero(parts.vertex_part >= 0)
    group_of_vertex = groups.part_group[parts.vertex_part[member]]
    moving = np.isin(group_of_vertex, free)
    vertices = member[moving]
    group = group_of_vertex[moving]
    centre = 0.5 * (groups.lo + groups.hi)
    sample = centre.copy()
    room = np.inf
    if axis.can_shrink:
        below = groups.lo[free] - lo
        above = hi - groups.hi[free]
        room = float(np.min(below + above))
        depth = min(-axis.deepest_shrink, room)
        if depth > 0:
            # the share of the deepest shrink below x, as a function of x
            terms = axis.terms(-depth)
            knots = np.unique(np.concatenate([axis.share_knots(d)[0] for _, d in terms]))
            below_x = sum(-c * axis.share_coordinate(knots, d) for c, d in terms)
            shrunk = np.interp(centre[free], knots, below_x)
            wanted = np.clip(shrunk, depth - above, below)
            moved = wanted != shrunk
            if moved.any():
                sample[free[moved]] = inverse_share(knots, below_x, wanted[moved])
    moving_parts = int(np.isin(groups.part_group, free).sum())
    return vertices, sample[group], room, moving_parts


def inverse_share(knots, w, wanted):
    """x with w(x) = wanted on a non-decreasing piecewise-linear w (the first such x)."""
    k = np.clip(np.searchsorted(w, wanted, side="left"), 1, len(w) - 1)
    w0, w1 = w[k - 1], w[k]
    x0, x1 = knots[k - 1], knots[k]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(w1 > w0, (wanted - w0) / np.where(w1 > w0, w1 - w0, 1.0), 0.0)
    return x0 + t * (x1 - x0)


def explain(notes, name, extent, options, plans, symmetric, rigid_count, plan0, deep_from):
    """What the user should know about the choice, one sentence each."""
    clean = plan0.length / extent if plan0 is not None else 0.0
    for key, verb, ref in (("grow", "growing", options.growth), ("shrink", "shrinking", options.shrink),
                           ("deep", "shrinking further", options.shrink)):
        plan = plans.get(key)
        if plan is None or plan is plan0:
            continue
        tier = plan.strategy.split("+")[0]
        where = ("clean and gently curved runs" if tier == "soft" else "every run no rigid part holds")
        if key == "deep":
            notes.append(f"shrinking: the clean runs give way first, down to {1 - tol.SHRINK_MIN_SLOPE:.0%} "
                         f"of their length ({-deep_from / extent:.1%} of {name}); beyond, {where} do "
                         f"({plan.length / extent:.0%} of {name}; predicted "
                         f"{np.degrees(plan.distortion):.2f} deg mean normal change at {ref:g}x)")
            continue
        notes.append(f"{verb}: the clean runs cover {clean:.1%} of {name}, so the change spreads over "
                     f"{where} ({plan.length / extent:.0%} of {name}; predicted "
                     f"{np.degrees(plan.distortion):.2f} deg mean normal change at {ref:g}x)")
    if plans.get("grow") is None:
        notes.append(f"{name} cannot grow: nothing along it can stretch")
    if plans.get("shrink") is None:
        notes.append(f"{name} cannot shrink: nothing along it can give way")
    if symmetric:
        notes.append(f"the model looks mirror-symmetric along {name}: so is the distribution")
    if rigid_count:
        notes.insert(0, f"{rigid_count} separate part(s) move rigidly along {name}")
