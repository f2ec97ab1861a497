"""Repeated elements along an axis: patterns found, and a map that keeps them regular.

A *pattern* along axis a is n >= ``tol.PATTERN_MIN_COUNT`` congruent elements at a constant
pitch: slats, spindles, balusters, shelves, drawers, cushions. They are found two ways:

- from the parts: parts with the same number of triangles, the same box size on every axis and
  the same position on the other two axes (within ``tol.PATTERN_MATCH`` of the model's largest
  extent), whose positions along a follow one pitch;
- from the protected ranges of the axis: consecutive ranges of one length at one pitch (the
  holes of a panel, the shelves of a bookcase made as one solid).

With the elements [a_k, b_k] (k = 0 .. n-1) and the share w of a size change below x
(``docs/method.md`` section 1), the span [a_0, b_(n-1)] holds S = w(b_(n-1)) - w(a_0) of the
change, E = sum_k (w(b_k) - w(a_k)) of it in the elements and G = S - E in the gaps. A regular
map gives every element E / n and every gap G / (n - 1):

    w'(a_k + t) = w(a_0) + k (E / n + G / (n - 1)) + (E / n) m_E(t)          0 <= t <= b_k - a_k
    w'(b_k + t) = w'(b_k) + (G / (n - 1)) m_k(t)                             0 <= t <= a_(k+1) - b_k

m_E(t) is the elements' mean rise of w from their start, normalised to end at 1, taken only
where every element lets w rise (what one element protects stays protected in all, and the
elements stay congruent); m_k(t) is gap k's own rise of w, normalised (what lies in a gap is no
part of the row: only the gaps' lengths must change alike), or, where w does not rise in that
gap (a short run keeping its size), an even rise over the runs that lie in it. Elements that
move rigidly (small parts, features riding along) take E = 0: they stay whole and the gaps
change equally. Outside the span w is unchanged, so the extent, the anchor and everything
outside keep their figures; the map stays one strictly increasing piecewise-linear map per
axis. A row is made regular only while the axis keeps the shrink it was planned for.
"""

from dataclasses import dataclass, field, replace

import numpy as np

from . import tol
from .defaults import PATTERN_MODES  # noqa: F401  (what ``patterns=`` may ask for)
from .slabs import DIRECTIONS, AxisAnalysis, join_run, runs_to_slabs


@dataclass(frozen=True)
class Pattern:
    """Congruent elements at a constant pitch along one axis.

    axis : int
        0, 1, 2 of the analysis frame.
    elements : (n, 2) float
        Each element's range [lo, hi] along the axis, ascending, in the mesh's unit.
    source : str
        "parts" (separate congruent parts) or "ranges" (protected ranges of one length).
    parts : (n,) int64
        The parts (``Parts`` numbering) of each element; empty for "ranges".
    rigid : bool
        The elements stay whole (the analysis moves them rigidly or protects them).
    regular : bool
        The analysis made the pattern's span regular for growing (:func:`regular_slabs`).
    regular_shrink : bool
        ... and for shrinking.
    margins : (bool, bool)
        Before the first and after the last element lies one gap of free space up to the next
        protected range or the end of the axis (a cot's spindles between its posts): laid out
        at its pitch (:mod:`.pitch`), the row keeps such a gap at that end.
    """

    axis: int
    elements: np.ndarray = field(repr=False)
    source: str = "parts"
    parts: np.ndarray = field(default=None, repr=False, compare=False)
    rigid: bool = False
    regular: bool = False
    regular_shrink: bool = False
    margins: tuple = (False, False)

    @property
    def count(self):
        return len(self.elements)

    @property
    def pitch(self):
        """float: the mean distance between neighbouring elements' starts."""
        return float((self.elements[-1, 0] - self.elements[0, 0]) / (self.count - 1))

    @property
    def element_length(self):
        return float(np.mean(self.elements[:, 1] - self.elements[:, 0]))

    @property
    def lo(self):
        return float(self.elements[0, 0])

    @property
    def hi(self):
        return float(self.elements[-1, 1])

    @property
    def gaps(self):
        """(n - 1,) float: the free space between neighbouring elements."""
        return self.elements[1:, 0] - self.elements[:-1, 1]

    def to_dict(self):
        return {"axis": "xyz"[self.axis], "count": self.count, "pitch": self.pitch,
                "element_length": self.element_length, "gap": float(np.mean(self.gaps)),
                "lo": self.lo, "hi": self.hi, "source": self.source, "rigid": self.rigid,
                "regular": self.regular, "regular_shrink": self.regular_shrink}

    def describe(self, unit=""):
        what = "parts" if self.source == "parts" else "protected ranges"
        return (f"{self.count} congruent {what} at a pitch of {self.pitch:.4g}{unit} "
                f"(each {self.element_length:.4g}{unit}, gaps {float(np.mean(self.gaps)):.4g}{unit}) "
                f"from {self.lo:.6g} to {self.hi:.6g}")


def pitch_runs(starts, scale):
    """Maximal runs of at least ``tol.PATTERN_MIN_COUNT`` ascending positions at one pitch.

    Parameters
    ----------
    starts : (n,) float
        Ascending positions along the axis (mesh unit).
    scale : float
        The model's largest extent: positions match within ``tol.PATTERN_MATCH`` of it.

    Returns
    -------
    list of (first, stop) int
        Index ranges [first, stop) of ``starts``.
    """
    starts = np.asarray(starts, dtype=np.float64)
    if len(starts) < tol.PATTERN_MIN_COUNT:
        return []
    step = np.diff(starts)
    match = tol.PATTERN_MATCH * scale
    # pitch k (between k and k+1) continues pitch k-1 when they agree; a run of pitches that
    # agree pairwise with their first holds elements at one pitch
    out = []
    first = 0
    while first + 1 < len(starts):
        if step[first] <= match:
            first += 1
            continue
        stop = first + 1
        while stop < len(step) and abs(step[stop] - step[first]) <= match:
            stop += 1
        if stop + 1 - first >= tol.PATTERN_MIN_COUNT:
            out.append((first, stop + 1))
            first = stop + 1
        else:
            first += 1
    return out


def part_patterns(lo, hi, num_faces, i, scale):
    """Patterns of congruent parts along axis i.

    Parameters
    ----------
    lo, hi : (k, 3) float
        The parts' boxes (mesh unit).
    num_faces : (k,) int
        Triangles per part.
    i : int
        The axis.
    scale : float
        The model's largest extent (mesh unit).

    Returns
    -------
    list of (p,) int64
        Per pattern, its parts in ascending order along the axis.
    """
    lo = np.asarray(lo, dtype=np.float64).reshape(-1, 3)
    hi = np.asarray(hi, dtype=np.float64).reshape(-1, 3)
    if len(lo) < tol.PATTERN_MIN_COUNT or scale <= 0:
        return []
    quantum = tol.PATTERN_MATCH * scale
    others = [j for j in range(3) if j != i]
    key = np.column_stack([np.asarray(num_faces, dtype=np.float64)[:, None],
                           np.floor((hi - lo) / quantum + 0.5), np.floor(lo[:, others] / quantum + 0.5)])
    _, group = np.unique(key, axis=0, return_inverse=True)
    group = group.reshape(-1)
    sizes = np.bincount(group)
    out = []
    order = np.lexsort([lo[:, i], group])
    bounds = np.r_[0, np.cumsum(sizes)]
    for g in np.flatnonzero(sizes >= tol.PATTERN_MIN_COUNT):  # one loop per group of alike parts
        members = order[bounds[g]:bounds[g + 1]]
        length = float(np.mean(hi[members, i] - lo[members, i]))
        for first, stop in pitch_runs(lo[members, i], scale):
            run = members[first:stop]
            pitch = (lo[run[-1], i] - lo[run[0], i]) / (len(run) - 1)
            if pitch >= length - quantum and length > quantum:  # side by side, not overlapping
                out.append(run)
    return out


def range_patterns(ranges, scale):
    """Patterns of protected ranges of one length at one pitch.

    Parameters
    ----------
    ranges : (r, 2) float
        Merged protected ranges along the axis, ascending (mesh unit).
    scale : float
        The model's largest extent.

    Returns
    -------
    list of (p, 2) float
    """
    ranges = np.asarray(ranges, dtype=np.float64).reshape(-1, 2)
    match = tol.PATTERN_MATCH * scale
    length = ranges[:, 1] - ranges[:, 0]
    # pair k (ranges k and k + 1) is alike when both have one length (a range of no length is a
    # face across the axis, no element); runs of alike pairs are runs of alike ranges
    alike = np.r_[(np.abs(np.diff(length)) <= match) & (length[:-1] > match), False] if len(length) else \
        np.zeros(0, bool)
    edges = np.diff(np.r_[0, alike.astype(np.int8), 0])
    out = []
    for start, stop in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
        block = ranges[start:stop + 1]
        for first, end in pitch_runs(block[:, 0], scale):
            out.append(block[first:end])
    return out


def find_patterns(i, parts, protected, scale, rigid_parts=None, extent=None):
    """The patterns along axis i, from the parts and from the protected ranges; none overlap
    (patterns of parts first, then the longer ones).

    Parameters
    ----------
    i : int
    parts : Parts or None
    protected : (r, 2) float
        The axis' merged protected ranges.
    scale : float
        The model's largest extent.
    rigid_parts : (k,) bool, optional
        Parts the analysis moves rigidly along the axis.
    extent : (lo, hi), optional
        The axis' extent (an end of it bounds a margin as a protected range does).

    Returns
    -------
    tuple of Pattern
    """
    found = []
    if parts is not None and parts.count >= tol.PATTERN_MIN_COUNT:
        for run in part_patterns(parts.lo, parts.hi, parts.num_faces, i, scale):
            elements = np.column_stack([parts.lo[run, i], parts.hi[run, i]])
            rigid = bool(rigid_parts is not None and rigid_parts[run].all())
            found.append(Pattern(i, elements, "parts", run, rigid))
    for elements in range_patterns(protected, scale):
        found.append(Pattern(i, elements, "ranges", np.empty(0, np.int64), True))
    kept = []
    for pattern in sorted(found, key=lambda p: (p.source != "parts", -(p.hi - p.lo))):
        if all(pattern.hi <= k.lo or pattern.lo >= k.hi for k in kept):
            kept.append(pattern)
    protected = np.asarray(protected, dtype=np.float64).reshape(-1, 2)
    ends_lo = np.r_[protected[:, 1], [] if extent is None else [extent[0]]]
    ends_hi = np.r_[protected[:, 0], [] if extent is None else [extent[1]]]
    match = tol.PATTERN_MATCH * scale

    def margins(p):
        gap = float(np.mean(p.gaps))
        return (bool(gap > match and np.any(np.abs(ends_lo - (p.lo - gap)) <= match)),
                bool(gap > match and np.any(np.abs(ends_hi - (p.hi + gap)) <= match)))

    return tuple(replace(p, margins=margins(p)) for p in sorted(kept, key=lambda p: p.lo))


def _mean_rise(x, w, starts, length):
    """The mean rise of w over congruent intervals, where all of them let it rise.

    Parameters
    ----------
    x, w : (K,) float
        w's knots (ascending) and values.
    starts : (n,) float
        The intervals' starts; each is [start, start + length].
    length : float

    Returns
    -------
    t : (T,) float
        Knots from 0 to length.
    m : (T,) float or None
        Mean rise at t, non-decreasing, from 0 to 1; None when w rises nowhere all intervals
        let it (then they cannot share the change alike).
    """
    relative = x[None, :] - starts[:, None]
    inside = (relative > 0) & (relative < length)
    t = np.unique(np.r_[0.0, relative[inside], length])
    t = t[np.r_[True, np.diff(t) > tol.MIN_SLAB * max(length, 1e-300)]]
    t[-1] = length
    values = np.interp(starts[:, None] + t[None, :], x, w)
    rises = np.diff(values, axis=1)  # (n, T - 1)
    free = np.all(rises > 0, axis=0) if len(rises) else np.zeros(0, bool)
    mean = np.where(free, rises.mean(axis=0), 0.0)
    if not len(mean) or mean.sum() <= 0:
        return t, None
    return t, np.r_[0.0, np.cumsum(mean)] / mean.sum()


def _own_rise(x, w, start, stop, runs=None):
    """w's rise over [start, stop] as knots and a share from 0 to 1: its own shape where it
    rises, else even over what lies in a run there (``runs``, (r, 2)); None when neither.

    Returns
    -------
    (knots, rise) : (k,) float each, or None
    """
    inside = x[(x > start) & (x < stop)]
    if runs is not None and len(runs):
        ends = runs.ravel()
        inside = np.unique(np.r_[inside, ends[(ends > start) & (ends < stop)]])
    knots = np.r_[start, inside, stop]
    values = np.interp(knots, x, w)
    rise = values - values[0]
    if rise[-1] > 0:
        return knots, rise / rise[-1]
    if runs is None or not len(runs):
        return None
    middles = 0.5 * (knots[:-1] + knots[1:])
    k = np.searchsorted(runs[:, 0], middles, side="right") - 1
    length = np.where((k >= 0) & (middles < runs[np.maximum(k, 0), 1]), np.diff(knots), 0.0)
    if length.sum() <= 0:
        return None
    return knots, np.r_[0.0, np.cumsum(length)] / length.sum()


def regular_knots(x, w, pattern, min_length, runs=None):
    """w's knots with a pattern's span made regular (see the module docstring).

    Parameters
    ----------
    x, w : (K,) float
        Knots (ascending) and w at them, w from 0 to 1.
    pattern : Pattern
    min_length : float
        Gaps shorter than this take no share (elements side by side).
    runs : (r, 2) float, optional
        The axis' clean runs, short ones included: where the gaps' shares rise alike nowhere
        (a short run that keeps its size in one gap, a long one that stretches in another), the
        gaps stretch evenly where all of them lie in a run.

    Returns
    -------
    (x, w) or None
        None when the span cannot be made regular (what one element or gap protects, another
        would have to stretch); the caller keeps w.
    """
    el = pattern.elements
    n = len(el)
    at = np.interp(el.ravel(), x, w).reshape(n, 2)
    span = at[-1, 1] - at[0, 0]
    if span <= 0:
        return x, w
    length = float(np.mean(el[:, 1] - el[:, 0]))
    gap = float(np.mean(el[1:, 0] - el[:-1, 1]))
    starts = el[:, 0]
    if pattern.rigid or gap < min_length:
        element_share = 0.0 if pattern.rigid else span
    else:
        element_share = float(np.sum(at[:, 1] - at[:, 0]))
    gap_share = span - element_share
    if gap_share > 0 and gap < min_length:
        return None
    pieces_x, pieces_w = [], []
    base = at[0, 0]
    step = element_share / n + (gap_share / (n - 1) if n > 1 else 0.0)
    if element_share > 0:
        t, m = _mean_rise(x, w, starts, length)
        if m is None:
            return None
    else:
        t, m = np.array([0.0, length]), np.zeros(2)
    pieces_x.append(starts[:, None] + t[None, :] * ((el[:, 1] - el[:, 0]) / length)[:, None])
    pieces_w.append(base + np.arange(n)[:, None] * step + (element_share / n) * m[None, :])
    if gap_share > 0:
        # every gap takes one share along its own profile: what lies in a gap is no part of
        # the row, so only the gaps' lengths must change alike
        for k in range(n - 1):
            profile = _own_rise(x, w, el[k, 1], el[k + 1, 0], runs)
            if profile is None:
                return None
            gx, rise = profile
            pieces_x.append(gx)
            pieces_w.append(base + k * step + element_share / n + (gap_share / (n - 1)) * rise)
    inner_x = np.concatenate([p.ravel() for p in pieces_x])
    inner_w = np.concatenate([p.ravel() for p in pieces_w])
    outside = (x < el[0, 0]) | (x > el[-1, 1])
    all_x = np.r_[x[outside], inner_x]
    all_w = np.r_[w[outside], inner_w]
    order = np.argsort(all_x, kind="stable")
    all_x, all_w = all_x[order], all_w[order]
    # an element's end is a gap's start, and the cells' knots nearly coincide: one knot each
    keep = np.r_[True, np.diff(all_x) > min_length]
    all_w = np.maximum.accumulate(all_w[keep])
    return all_x[keep], all_w


def regular_slabs(slabs, lo, hi, name, patterns, min_length, reach=0.0, deep_from=None):
    """The runs of an axis with each pattern's span made regular, in every direction.

    Parameters
    ----------
    slabs : tuple of Slab
    lo, hi : float
        The axis' extent.
    name : str
    patterns : sequence of Pattern
    min_length : float
        Shortest run kept (mesh unit).
    reach : float
        A pattern is made regular only when the axis can still shrink by this much (or by as
        much as before, when that was less): evening a row out must not refuse a size the plan
        allowed (mesh unit, >= 0).
    deep_from : float or None
        Where the shrink's second stage starts (:attr:`.slabs.AxisAnalysis.deep_from`, < 0): the
        reach is judged with both stages (a gap the first stage shortens holds less of the second).

    Returns
    -------
    slabs : tuple of Slab
    regular : tuple of Pattern
        The patterns that were made regular (the others could not be: see :func:`regular_knots`).
    """
    if not patterns or not slabs:
        return slabs, ()
    axis = AxisAnalysis(name, lo, hi, 0.0, (), tuple(slabs), "", deep_from=deep_from)
    knots = {d: axis.share_knots(d) if axis.runs(d) else None for d in DIRECTIONS}
    runs = np.array([(s.lo, s.hi) for s in slabs]).reshape(-1, 2)
    wanted = min(reach, -axis.deepest_shrink) if axis.can_shrink else 0.0
    out, done = slabs, []
    for pattern in patterns:
        trial = {}
        for d, kw in knots.items():
            trial[d] = kw if kw is None else regular_knots(kw[0], kw[1], pattern, min_length, runs)
        if knots["grow"] is not None and trial["grow"] is None:
            continue
        shrink = [d for d in ("shrink", "deep") if knots[d] is not None]
        if shrink and all(trial[d] is not None for d in shrink):
            made = _slabs_from_knots(slabs, trial, lo, hi, [p for p in done] + [pattern])
            shrinks = AxisAnalysis(name, lo, hi, 0.0, (), made, "", deep_from=deep_from)
            both = -shrinks.deepest_shrink >= wanted * (1.0 - tol.SAME_DENSITY)
        else:
            both = not shrink
        if not both:
            # growing stays regular; a shrink keeps the plan's shares (evened out, the gaps'
            # runs would vanish before the shrink the axis was planned for)
            trial = dict(knots, grow=trial["grow"])
            if trial["grow"] is None:
                continue
        knots = trial
        out = _slabs_from_knots(slabs, knots, lo, hi, [p for p in done] + [pattern])
        done.append(replace(pattern, regular=True, regular_shrink=bool(both and shrink)))
    return out, tuple(done)


def _slabs_from_knots(slabs, knots, lo, hi, spans):
    """Runs from each direction's knots of w, with the kinds of the runs they replace; the
    short runs outside the patterns' spans stay, shown as keeping their size."""
    edges = np.unique(np.concatenate([np.r_[lo, hi]] + [kw[0] for kw in knots.values() if kw is not None]))
    edges = edges[(edges >= lo) & (edges <= hi)]
    middles = 0.5 * (edges[:-1] + edges[1:])
    rises = {d: (np.diff(np.interp(edges, *kw)) if kw is not None else np.zeros(len(middles)))
             for d, kw in knots.items()}
    starts = np.array([s.lo for s in slabs])
    owner = np.clip(np.searchsorted(starts, middles, side="right") - 1, 0, len(slabs) - 1)
    spans = np.array([(p.lo, p.hi) for p in spans])
    in_span = np.any((middles[:, None] > spans[None, :, 0]) & (middles[:, None] < spans[None, :, 1]), axis=1)
    out = []
    for j in range(len(middles)):
        a, b = float(edges[j]), float(edges[j + 1])
        here = {d: float(max(rises[d][j], 0.0)) for d in DIRECTIONS}
        source = slabs[owner[j]]
        kind = source.kind if source.lo <= middles[j] <= source.hi else "clean"
        if any(v > 0 for v in here.values()):
            join_run(out, a, b, here, kind)
        elif not in_span[j] and source.lo <= middles[j] <= source.hi and not source.active:
            if not (out and not out[-1][4] and out[-1][0] == source.lo):  # one row per short run
                out.append([float(source.lo), float(source.hi), here, source.kind, False])
    return runs_to_slabs(out)
