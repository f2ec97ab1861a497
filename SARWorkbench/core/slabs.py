"""What the analysis of one axis holds: its runs (slabs), each with a share of the size change
for growing, shrinking and a shrink's deep stage, and the limits of the axis.

The map of a size change delta is x -> x + delta * (w(x) - w(anchor)), w the share of the change
below x (``docs/method.md``). How the runs and shares are chosen is :mod:`.axis`.
"""

from dataclasses import dataclass, field, replace

import numpy as np

from . import tol
from .errors import ResizeError
from .ranges import merge_ranges

AXES = ("x", "y", "z")

#: Kinds of run, by what lies in it.
KINDS = ("clean", "soft", "spread", "manual")

#: The three sets of shares of an axis: growing, shrinking, a shrink's second stage.
DIRECTIONS = ("grow", "shrink", "deep")


@dataclass(frozen=True)
class Slab:
    """A run along one axis and its share of a size change.

    lo, hi : float
        Its ends along the axis, in the mesh's unit.
    active : bool
        Whether it takes part of a change (short runs and switched-off runs do not).
    ratio : float
        Its share of a growth: the run grows by ratio * delta (shares sum to 1 over the axis).
    manual : bool
        Added by hand.
    shrink_ratio : float or None
        Its share of a shrink; None means the same as ``ratio``.
    deep_ratio : float
        Its share of the part of a shrink beyond ``AxisAnalysis.deep_from`` (the second stage).
    kind : str
        "clean" (nothing in it leans on the axis), "soft" (gently curved), "spread" (curved),
        "manual".
    """

    lo: float
    hi: float
    active: bool
    ratio: float
    manual: bool = False
    shrink_ratio: float = None
    kind: str = "clean"
    deep_ratio: float = 0.0

    @property
    def length(self):
        return self.hi - self.lo

    @property
    def shrink_share(self):
        return self.ratio if self.shrink_ratio is None else self.shrink_ratio

    @property
    def shrinks_otherwise(self):
        """Whether its share of a shrink differs from its share of a growth."""
        return abs(self.shrink_share - self.ratio) > tol.SAME_DENSITY

    def share(self, direction="grow"):
        """Its share of a change: "grow", "shrink" or "deep" (a shrink's second stage)."""
        return {"grow": self.ratio, "shrink": self.shrink_share, "deep": self.deep_ratio}[direction]

    def to_dict(self):
        return {"lo": self.lo, "hi": self.hi, "length": self.length, "ratio": self.ratio,
                "shrink_ratio": self.shrink_share, "deep_ratio": self.deep_ratio, "active": self.active,
                "manual": self.manual, "kind": self.kind}


@dataclass(frozen=True)
class AxisAnalysis:
    """What the analysis found along one axis.

    name : str
        "x", "y" or "z" (of the analysis frame).
    lo, hi : float
        The part's extent along the axis.
    epsilon : float
        The epsilon of the clean runs.
    protected : tuple of (lo, hi)
        Ranges the chosen distribution keeps out of (merged).
    slabs : tuple of Slab
        Runs sorted by ``lo``; indices are what ``disabled`` refers to.
    strategy, shrink_strategy, deep_strategy : str
        What ran for growing, for shrinking and for a shrink's second stage: "slabs",
        "rigid-parts", "soft", "spread", or "none" when nothing along this axis can take it.
    deep_from : float or None
        The size change (< 0) from which a shrink goes on in its second stage: up to it the
        clean runs shrink (down to ``tol.SHRINK_MIN_SLOPE``), beyond it ``deep_ratio`` applies.
    num_rigid_parts : int
        Parts that move rigidly along this axis.
    distortion_deg, shrink_distortion_deg : float
        Predicted area-weighted mean normal change (degrees, first order) at
        ``reference_growth`` and at ``reference_shrink``; 0 for clean runs.
    fold_low, fold_high : float
        No triangle the map bends folds over for fold_low < delta < fold_high (size change).
    rigid_room : float
        The largest shrink the rigidly moving parts leave room for (inf when none move).
    symmetric : bool
        The model looked mirror-symmetric along the axis; the shares are symmetric.
    notes : tuple of str
        What the user should know, one sentence each.
    """

    name: str
    lo: float
    hi: float
    epsilon: float
    protected: tuple
    slabs: tuple
    strategy: str
    num_rigid_parts: int = 0
    distortion_deg: float = 0.0
    fold_low: float = -np.inf
    fold_high: float = np.inf
    notes: tuple = ()
    shrink_strategy: str = None
    shrink_distortion_deg: float = 0.0
    deep_from: float = None
    deep_strategy: str = None
    rigid_room: float = np.inf
    symmetric: bool = False
    # vertex indices moving rigidly and the coordinate at which each evaluates the map
    rigid_vertices: np.ndarray = field(default=None, repr=False, compare=False)
    rigid_samples: np.ndarray = field(default=None, repr=False, compare=False)
    # triangles the map bends (checked for folds when several axes change at once)
    bent: np.ndarray = field(default=None, repr=False, compare=False)
    #: tuple of Pattern: repeated elements found along the axis (:mod:`.patterns`)
    patterns: tuple = field(default=(), compare=False)

    def __post_init__(self):
        if self.shrink_strategy is None:
            object.__setattr__(self, "shrink_strategy", self.strategy)

    @property
    def extent(self):
        return self.hi - self.lo

    @property
    def active_slabs(self):
        """The runs that take part of some change (growing, shrinking or a deep shrink)."""
        return tuple(s for s in self.slabs if s.active)

    def runs(self, direction="grow"):
        """The runs that take part of a change in one direction ("grow", "shrink", "deep")."""
        return tuple(s for s in self.slabs if s.active and s.share(direction) > 0)

    @property
    def num_slabs(self):
        return len(self.slabs)

    @property
    def active_length(self):
        """Length of the runs that take part of a growth."""
        return float(sum(s.length for s in self.runs("grow")))

    @property
    def can_grow(self):
        return bool(self.runs("grow"))

    @property
    def can_shrink(self):
        return bool(self.runs("shrink"))

    @property
    def deepest_shrink(self):
        """The size change (< 0) at which a run that shrinks would vanish: a clean run at no
        length (it is a prism), a curved one at ``tol.CRUSHED`` of it (a cushion squashed flat).
        A run with shares in both stages enters the second one already shortened by the first."""
        def vanish(direction, first=0.0):
            runs = self.runs(direction)
            return min((((1.0 if s.kind in ("clean", "manual") else 1.0 - tol.CRUSHED) * s.length
                         + first * s.share("shrink")) / s.share(direction) for s in runs), default=0.0)

        if self.deep_from is None:
            return -vanish("shrink")
        return self.deep_from - max(vanish("deep", self.deep_from), 0.0)

    @property
    def can_resize(self):
        return self.can_grow or self.can_shrink

    @property
    def min_extent(self):
        """The size this axis must stay above: where a run that shrinks would vanish, a
        triangle would fold, or a rigid part would run out of room."""
        if not self.can_shrink:
            return self.extent
        return self.extent - min(-self.deepest_shrink, -self.fold_low, self.rigid_room)

    @property
    def max_extent(self):
        """The size this axis must stay below (inf unless a triangle would fold beyond it)."""
        return self.extent + self.fold_high if self.can_grow else self.extent

    def share_knots(self, direction="grow"):
        """(x, w): the share of a change below x at the runs' ends, for interpolation."""
        runs = self.runs(direction)
        if not runs:
            return np.array([self.lo, self.hi]), np.zeros(2)
        x = [self.lo]
        w = [0.0]
        total = 0.0
        for s in runs:
            if s.lo > x[-1]:
                x.append(s.lo)
                w.append(total)
            total += s.share(direction)
            x.append(s.hi)
            w.append(total)
        if self.hi > x[-1]:
            x.append(self.hi)
            w.append(total)
        w = np.asarray(w) / total  # shares sum to 1 up to rounding: the far end is exactly 1
        return np.asarray(x, dtype=np.float64), w

    def share_coordinate(self, x, direction="grow"):
        """(n,) float: w(x), the share of a size change that lies below each coordinate.

        0 at the low end, 1 at the high end, piecewise linear in between; a resize by delta
        moves a point by delta * (w(x) - w(anchor)) (see :class:`SARWorkbench.core.AxisMap`
        for a shrink's two stages). direction is "grow", "shrink" or "deep".
        """
        knots, w = self.share_knots(direction)
        return np.interp(np.asarray(x, dtype=np.float64), knots, w)

    def terms(self, delta):
        """[(coefficient, direction)]: a change delta as a sum of shares' contributions.

        Growing is one term; a shrink up to ``deep_from`` too; a deeper one is the first stage
        all the way plus the rest in the second.
        """
        if delta > 0:
            return [(delta, "grow")]
        if delta == 0:
            return []
        if self.deep_from is None or delta >= self.deep_from:
            return [(delta, "shrink")]
        return [(self.deep_from, "shrink"), (delta - self.deep_from, "deep")]

    def to_dict(self):
        def finite(v):
            return float(v) if np.isfinite(v) else None

        return {
            "lo": self.lo, "hi": self.hi, "extent": self.extent, "min_extent": self.min_extent,
            "max_extent": finite(self.max_extent),
            "epsilon": self.epsilon, "strategy": self.strategy, "shrink_strategy": self.shrink_strategy,
            "deep_from": self.deep_from, "deep_strategy": self.deep_strategy,
            "symmetric": self.symmetric, "num_rigid_parts": self.num_rigid_parts,
            "distortion_deg": self.distortion_deg, "shrink_distortion_deg": self.shrink_distortion_deg,
            "protected": [list(r) for r in self.protected],
            "slabs": [s.to_dict() for s in self.slabs],
            "patterns": [p.to_dict() for p in self.patterns],
            "notes": list(self.notes),
        }


def join_run(runs, a, b, shares, kind, joinable=True):
    """Add the piece [a, b] with its shares per direction to ``runs`` ([lo, hi, {direction:
    share}, kind, active] rows): the last run grows over it when it ends at a, is active and of
    the kind and stretches alike in every direction (and ``joinable``), else it is a new run."""
    last = runs[-1] if runs else None
    if joinable and last and last[4] and last[1] == a and last[3] == kind and all(
            _same_density(last[2][d] / (last[1] - last[0]), shares[d] / (b - a)) for d in DIRECTIONS):
        last[1] = b
        for d in DIRECTIONS:
            last[2][d] += shares[d]
        return
    runs.append([a, b, dict(shares), kind, True])


def runs_to_slabs(runs):
    """:class:`Slab` objects from [lo, hi, {direction: share}, kind, active] rows, each
    direction's shares made to sum to 1."""
    total = {d: sum(r[2][d] for r in runs) or 1.0 for d in DIRECTIONS}
    return tuple(Slab(a, b, on, float(sh["grow"] / total["grow"]), kind == "manual",
                      float(sh["shrink"] / total["shrink"]), kind, float(sh["deep"] / total["deep"]))
                 for a, b, sh, kind, on in runs)


def _same_density(a, b):
    return abs(a - b) <= tol.SAME_DENSITY * max(abs(a), abs(b))


def make_slabs(gaps, short_run, manual=(), min_gap=0.0):
    """Turn clean runs (plus hand-made ones) into :class:`Slab` objects with shares.

    Parameters
    ----------
    gaps : (g, 2) float
    short_run : float
        Runs shorter than this share of the longest on the axis stay inactive.
    manual : iterable of (lo, hi)
        Runs added by hand; they override protection and are always active.
    """
    gaps = np.asarray(gaps, dtype=np.float64).reshape(-1, 2)
    manual = np.asarray(list(manual), dtype=np.float64).reshape(-1, 2)
    is_manual = np.r_[np.zeros(len(gaps), bool), np.ones(len(manual), bool)]
    runs = np.vstack([gaps, manual])
    if len(manual):
        order = np.argsort(runs[:, 0], kind="stable")
        runs, is_manual = runs[order], is_manual[order]
        # merge overlapping runs; a merged run is manual when any of its pieces is
        merged = merge_ranges(runs[:, 0], runs[:, 1], min_gap=-1.0)
        owner = np.searchsorted(merged[:, 0], runs[:, 0], side="right") - 1
        merged_manual = np.zeros(len(merged), bool)
        np.logical_or.at(merged_manual, owner, is_manual)
        runs, is_manual = merged, merged_manual
    lengths = runs[:, 1] - runs[:, 0]
    longest = lengths.max() if len(lengths) else 0.0
    active = ((lengths >= short_run * longest) | is_manual) & (lengths > min_gap)
    return _with_ratios([Slab(float(a), float(b), bool(on), 0.0, bool(hand),
                              kind="manual" if hand else "clean")
                         for (a, b), on, hand in zip(runs, active, is_manual)])


def switch_off(slabs, indices):
    """The slabs with some switched off by hand; the others share the change anew.

    Parameters
    ----------
    slabs : sequence of Slab
    indices : iterable of int
        Positions in ``slabs`` (as ``sar analyze`` numbers them).
    """
    off = set()
    for index in indices:
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < len(slabs):
            have = (f"it has {len(slabs)}, numbered 0 to {len(slabs) - 1}" if slabs
                    else "it has none")
            raise ResizeError(f"no slab {index!r} to switch off on this axis: {have}")
        off.add(int(index))
    kept = [replace(s, active=s.active and k not in off) for k, s in enumerate(slabs)]
    total = {d: sum(s.share(d) for s in kept if s.active) for d in DIRECTIONS}

    def scaled(s, d):
        return s.share(d) / total[d] if s.active and total[d] > 0 else 0.0

    return tuple(replace(s, ratio=scaled(s, "grow"), shrink_ratio=scaled(s, "shrink"),
                         deep_ratio=scaled(s, "deep"),
                         active=s.active and any(s.share(d) > 0 for d in DIRECTIONS))
                 for s in kept)


def _with_ratios(slabs):
    total = sum(s.length for s in slabs if s.active)
    return tuple(replace(s, ratio=s.length / total if s.active else 0.0, shrink_ratio=None) for s in slabs)
