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

from concurrent.futures import Future
from dataclasses import dataclass, field, replace

import numpy as np

from . import tol
from .accessories import find_accessories
from .distribution import (distribute, grid_edges, is_mirror_symmetric, mean_change, overlap_sums,
                           spread_length, symmetrise)
from .hardware import find_hardware, plates, setback_ranges, sunk_triangles
from .folds import bent_triangles, crossing_triangles, fold_deltas, fold_limits
from .errors import ResizeError
from .mesh import FaceGeometry
from .patterns import find_patterns, regular_slabs
from .smooth import smooth_stretch, straight_parts
from .parts import board_ranges, find_parts, part_areas, rigid_groups, signed_volumes, touching_pairs
from .ranges import free_gaps, inside, merge_ranges, mirrored, safe_knots, union
from .shrink_tiers import low_tier_rest, low_tier_shrink
from .slabs import AXES, DIRECTIONS, AxisAnalysis, Slab, join_run, make_slabs, runs_to_slabs, switch_off

@dataclass(frozen=True)
class Options:
    epsilon: float
    short_run: float
    strategies: tuple
    budget_rad: float
    growth: float
    shrink: float
    fold_check: bool
    patterns: str = "regular"   # :data:`.patterns.PATTERN_MODES`: what a resize does to a pattern


@dataclass
class Context:
    """Per-mesh data shared by the axes of one analysis."""

    points: np.ndarray      # (n, 3) vertices in the analysis frame
    faces: np.ndarray
    geometry: FaceGeometry  # normals (zero for degenerate triangles), areas, ranges, volume terms
    solid: np.ndarray       # (m,) bool: triangles with a trustworthy normal
    lo: np.ndarray          # (3,) extent of the referenced vertices
    hi: np.ndarray
    groups: np.ndarray = None
    textured: bool = False  # the mesh has UVs
    up: int = None          # the up axis, where accessories rest (None: none are looked for)
    _volumes: np.ndarray = None
    _part_areas: tuple = None
    _bent: dict = field(default_factory=dict)
    _symmetric: dict = field(default_factory=dict)
    _parts: object = None   # Parts, or a Future of them being found in the background
    _pairs: np.ndarray = None
    _straight: np.ndarray = None
    _accessories: np.ndarray = None
    _hardware: object = None

    @property
    def normals(self):
        """(m, 3) float: unit normals in the frame, zero for degenerate triangles."""
        return self.geometry.normals

    @property
    def areas(self):
        return self.geometry.areas

    def tri_range(self, i):
        """Per triangle along axis i: its lowest and its highest corner, (m,) arrays."""
        return self.geometry.lo[i], self.geometry.hi[i]

    def centroids(self, i, index):
        """(t,) float: the centroids along axis i of the triangles index (t,) int, computed as
        the analysis' one pass computes them (only a few are ever needed)."""
        a, b, c = (self.points[self.faces[index, k], i] for k in range(3))
        centre = a + b
        centre += c
        centre /= 3.0
        return centre

    def symmetric(self, i, epsilon):
        """Whether the surface looks mirror-symmetric along axis i (:func:`is_mirror_symmetric`
        of the area per class of lean: clean, gently curved, steep). Computed once per axis."""
        if i not in self._symmetric:
            lo, hi = float(self.lo[i]), float(self.hi[i])
            tri_lo, tri_hi = self.tri_range(i)
            # a statistic of the area: a big mesh is judged on an even sample of its triangles
            step = max(1, -(-len(self.areas) // tol.SYMMETRY_SAMPLE))
            gamma = np.abs(self.normals[::step, i])
            classes = (gamma > epsilon).astype(np.int64) + (gamma > tol.SOFT_GAMMA)
            areas = self.areas[::step] * self.solid[::step]
            self._symmetric[i] = is_mirror_symmetric(tri_lo[::step], tri_hi[::step], areas, classes, lo, hi)
        return self._symmetric[i]

    def bent(self, i, candidates, knots):
        """(b,) int64: the candidates that a map of axis i with these knots bends
        (:func:`bent_triangles`); the knots' bent triangles are found once."""
        if not len(knots) or not candidates.any():
            return np.empty(0, np.int64)
        key = (i, np.asarray(knots, dtype=np.float64).tobytes())
        if key not in self._bent:
            lo, hi = self.tri_range(i)
            self._bent[key] = bent_triangles(self.points, self.faces, crossing_triangles(lo, hi, knots), i,
                                             float(self.hi[i] - self.lo[i]))
        index = self._bent[key]
        return index[candidates[index]]

    @property
    def part_areas(self):
        """(m,) bool solid triangles of a part, (k,) float each part's area (:func:`part_areas`)."""
        if self._part_areas is None:
            self._part_areas = part_areas(self.parts, self.areas, self.solid)
        return self._part_areas

    @property
    def volumes(self):
        """(k,) float: the parts' signed volumes (:func:`signed_volumes`)."""
        if self._volumes is None:
            self._volumes = signed_volumes(self.parts, self.areas, self.geometry.flux)
        return self._volumes

    @property
    def parts(self):
        if self._parts is None:
            self._parts = find_parts(self.points, self.faces, self.groups)
        elif isinstance(self._parts, Future):
            self._parts = self._parts.result()
        return self._parts

    @property
    def straight(self):
        """(k,) bool: the parts that are straight members (:func:`.smooth.straight_parts`)."""
        if self._straight is None:
            parts = self.parts
            self._straight = straight_parts(self.points, parts.vertex_part, parts.count)
        return self._straight

    @property
    def pairs(self):
        """Touching parts, (p, 2)."""
        if self._pairs is None:
            parts = self.parts
            self._pairs = touching_pairs(parts.lo, parts.hi, tol.TOUCH * float((self.hi - self.lo).max()))
        return self._pairs


    @property
    def accessories(self):
        """(k,) bool: parts that rest loose on the piece (:func:`.accessories.find_accessories`)."""
        if self._accessories is None:
            parts = self.parts
            if self.up is None:
                self._accessories = np.zeros(parts.count, bool)
            else:
                self._accessories = find_accessories(parts.lo, parts.hi, self.pairs, self.up, self.lo, self.hi,
                                                     tol.TOUCH * float((self.hi - self.lo).max()))
        return self._accessories

    @property
    def hardware(self):
        """Hardware: handles and knobs on panels (:func:`.hardware.find_hardware`)."""
        if self._hardware is None:
            parts = self.parts
            self._hardware = find_hardware(parts.lo, parts.hi, self.pairs, self.up, self.lo, self.hi,
                                           tol.TOUCH * float((self.hi - self.lo).max()))
        return self._hardware


@dataclass
class _Plan:
    """A distribution for one sign: runs (lo, hi, share, kind) and what produced it."""

    strategy: str
    runs: list              # [(lo, hi, share, kind)], sorted, shares sum to 1
    protected: np.ndarray   # (r, 2)
    rigid: object = None    # RigidGroups whose free groups move rigidly, or None
    distortion: float = 0.0
    inactive: list = field(default_factory=list)  # [(lo, hi)] short runs shown as inactive

    @property
    def length(self):
        return sum(b - a for a, b, s, _ in self.runs if s > 0)

    def outer_share(self, lo, hi):
        """Share of the change in the outer fifths of [lo, hi] (both ends together)."""
        fifth = 0.2 * (hi - lo)
        total = 0.0
        for a, b, share, _ in self.runs:
            for start, stop in ((lo, lo + fifth), (hi - fifth, hi)):
                overlap = min(b, stop) - max(a, start)
                if overlap > 0:
                    total += share * overlap / (b - a)
        return total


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
    layout = _PartLayout.of(ctx, i, gamma, tri_lo, tri_hi) if "rigid-parts" in strategies else None

    def protect(ranges):
        merged = union(ranges)
        return union(merged, mirrored(merged, lo, hi)) if symmetric else merged

    kept = np.empty((0, 2)) if kept is None else np.asarray(kept, dtype=np.float64).reshape(-1, 2)
    free_layout = layout
    if len(kept):
        # a seat's height has no mirror image: a plan around kept ranges is not mirrored
        if layout is not None:
            layout = _PartLayout.of(ctx, i, gamma, tri_lo, tri_hi, above=float(kept[:, 1].max()))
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
        first = min(reach, above.length * (1.0 - tol.SHRINK_MIN_SLOPE))
        plans = list(plans)
        # the rest: planned around the first stage's runs, else the plain plan's first stage;
        # never less reach than the plain plan (a shrink it allows stays allowed)
        candidates = []
        if plans[4] is None and first > 0:
            candidates = [_plan_directions(ctx, i, options, free_layout, strategies, symmetric, protect, manual,
                                           gamma, tri_range, lo, hi, [], np.empty((0, 2)),
                                           stage_one=(above, first))[4], free[3]]
        rest = next((r for r in candidates if r is not None and (
            above.rigid is None or r.rigid is None or above.rigid is r.rigid) and
            first + _shrink_reach(r, None, None) >= min(wanted, _shrink_reach(*free[3:6]))), None)
        between = False
        if kept_low is not None and plans[4] is None and first > 0:
            # the seat kept too, where that reaches as far as the plan it replaces (any size)
            low = low_tier_rest(ctx, i, options, layout, strategies, manual, gamma, tri_range, lo, hi, kept_low,
                                (above, first), _plan_directions)
            reach_else = first + _shrink_reach(rest, None, None) if rest is not None else \
                _shrink_reach(*free[3:6]) if free[3] is not None else 0.0
            between = low is not None and (above.rigid is None or low.rigid is None or above.rigid is low.rigid) \
                and first + _shrink_reach(low, None, None) >= reach_else
            rest = low if between else rest
        if rest is not None:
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
        if low is not None:
            # never less reach than the plain plan: a shrink it allows stays allowed
            free = _plan_directions(ctx, i, options, free_layout, strategies, symmetric, protect, manual, gamma,
                                    tri_range, lo, hi, notes, np.empty((0, 2))) if free is None else free
            if free[3] is not None and _shrink_reach(*low) < _shrink_reach(*free[3:6]):
                low = None
        if low is not None:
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
    slabs = _combine(plans, extent)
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
    rigid_vertices, rigid_samples, room, count = _rigid_samples(ctx, layout, axis, plans, lo, hi)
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
        fold = _fold_range(ctx, i, axis, bent)

    _explain(notes, name, extent, options, plans, symmetric, count, plan0, deep_from)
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
    plan0, fold_dropped = _clean_plan(ctx, i, options, hard0, manual, deform0, tri_range, lo, hi, "slabs", notes)
    if plan0 is not None and riding is not None and riding.any():
        plan0.rigid = layout.groups0  # (the small parts' groups it protects stay where the map is flat)
    if plan0 is None and layout and layout.groups0.count:
        # small parts ride along instead of protecting their range (knobs covering an axis)
        free0 = layout.groups0
        hard0r = protect(union(steep0, layout.group_ranges(free0, anchored_only=True), kept))
        plan0, _ = _clean_plan(ctx, i, options, hard0r, manual, deform0, tri_range, lo, hi, "rigid-parts", notes)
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
            plan = _graded_plan(ctx, i, options, layout, tier, sign, amount, symmetric,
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
        return _Plan("slabs", runs, hard)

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


def _fold_range(ctx, i, axis, bent):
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


def _covered(tri_lo, tri_hi, ranges):
    """(m,) bool: triangles lying inside one of the merged ranges (they cannot bend)."""
    if not len(ranges):
        return np.zeros(len(tri_lo), bool)
    k = np.searchsorted(ranges[:, 0], tri_lo, side="right") - 1
    ok = k >= 0
    k = np.maximum(k, 0)
    return ok & (tri_lo >= ranges[k, 0]) & (tri_hi <= ranges[k, 1])


def _clean_plan(ctx, i, options, hard, manual, bendable, tri_range, lo, hi, strategy, notes):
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
    return _Plan(strategy, runs, hard, inactive=inactive), dropped


@dataclass
class _PartLayout:
    """The parts along one axis: which are small, which may move rigidly, how they group."""

    ctx: object
    i: int
    small: np.ndarray       # (k,) bool
    rigid: np.ndarray       # (k,) bool: small, or separate with no run of their own
    groups0: object         # RigidGroups of the small parts
    groups: object          # RigidGroups of all rigid parts
    boards: np.ndarray      # (b, 2) thickness of boards inside deforming parts
    gamma: np.ndarray       # (m,) |n . axis|
    setbacks: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))  # (s, 2) kept runs
    _memo: dict = field(default_factory=dict)

    @classmethod
    def of(cls, ctx, i, gamma, tri_lo, tri_hi, above=None):
        """The layout along axis i; parts reaching above ``above`` (a seat's height) are never
        rigid features: the back cushions of a sofa grow with its back."""
        parts = ctx.parts
        lo, hi = float(ctx.lo[i]), float(ctx.hi[i])
        extent = hi - lo
        k = parts.count
        across = [ctx.tri_range(j) for j in range(3) if j != i]
        if k:
            member, part_area = ctx.part_areas
            boards = board_ranges(parts, ctx.volumes, part_area, ctx.normals, gamma, ctx.areas, member,
                                  lambda index: ctx.centroids(i, index), across, i, extent)
        else:
            boards = np.empty((0, 2))
        if k < 2:
            empty = np.zeros(k, bool)
            groups = rigid_groups(parts, empty, i, lo, hi, ctx.pairs, 0.0)
            return cls(ctx, i, empty, empty, groups, groups, boards, gamma,
                       _setbacks(ctx, i, gamma, tri_lo, tri_hi, ctx.hardware, extent) if k else np.empty((0, 2)))
        touch = tol.TOUCH * float((ctx.hi - ctx.lo).max())
        size = parts.extents[:, i]
        small = size < tol.SMALL_PART * extent
        if i != ctx.up:
            small |= ctx.accessories  # pillows and vases never stretch across: they ride
        hardware = ctx.hardware
        small |= hardware.found & (hardware.normal != i)  # a handle keeps its centres
        if small.all():
            small = np.zeros(k, bool)  # nothing would be left to stretch: the layout is the shape
        # parts with (almost) no gently curved run of their own: rigid when they can ride along
        own = _free_share(ctx, i, gamma, tri_lo, tri_hi, size)
        at_end = (parts.lo[:, i] <= lo + touch) | (parts.hi[:, i] >= hi - touch)
        feature = ~small & (own < tol.FEATURE_FREE) & ~at_end & (size <= tol.RIGID_FEATURE * extent)
        if above is not None:
            feature &= parts.hi[:, i] <= above
        loose = ctx.accessories if i != ctx.up else None
        groups0 = _rigid_groups(parts, small, i, lo, hi, ctx.pairs, touch, extent, loose)
        feature &= ~_bridges(parts, feature, groups0, ctx.pairs)
        rigid = small | feature
        return cls(ctx, i, small, rigid, groups0, _rigid_groups(parts, rigid, i, lo, hi, ctx.pairs, touch, extent, loose),
                   boards, gamma, _setbacks(ctx, i, gamma, tri_lo, tri_hi, hardware, extent))

    def riding(self):
        """(g,) bool: the groups of small parts (:attr:`groups0`) made of accessories alone that
        no end or neighbour holds: they ride on the part under them in every tier."""
        groups = self.groups0
        accessory = self.ctx.accessories if self.i != self.ctx.up else np.zeros(self.ctx.parts.count, bool)
        member = groups.part_group >= 0
        other = np.bincount(groups.part_group[member], weights=~accessory[member], minlength=groups.count)
        return (other == 0) & ~groups.anchored & (np.bincount(groups.part_group[member], minlength=groups.count) > 0)

    def deform(self, which):
        """(m,) bool: triangles that follow the map, outside the "small" or the "rigid" parts
        (computed once each)."""
        key = ("deform", which)
        if key not in self._memo:
            rigid = self.small if which == "small" else self.rigid
            face_part = self.ctx.parts.face_part
            # dust (-1) reads the appended False: it follows the map
            self._memo[key] = ~np.r_[rigid, False][face_part]
        return self._memo[key]

    def steep_ranges(self, which, limit):
        """(r, 2): the merged ranges of the solid triangles of :meth:`deform` leaning more than
        ``limit`` on the axis (computed once each)."""
        key = ("steep", which, limit)
        if key not in self._memo:
            pick = self.ctx.solid & self.deform(which) & (self.gamma > limit)
            tri_lo, tri_hi = self.ctx.tri_range(self.i)
            self._memo[key] = merge_ranges(tri_lo[pick], tri_hi[pick])
        return self._memo[key]

    def members(self, symmetric, lo, hi):
        """(r, 2): the merged ranges of the straight members that deform (:func:`.smooth.straight_parts`),
        with their mirror images on a symmetric axis (computed once)."""
        key = ("members", symmetric)
        if key not in self._memo:
            parts = self.ctx.parts
            straight = self.ctx.straight & ~self.rigid
            ranges = merge_ranges(parts.lo[straight, self.i], parts.hi[straight, self.i])
            self._memo[key] = union(ranges, mirrored(ranges, lo, hi)) if symmetric and len(ranges) else ranges
        return self._memo[key]

    def group_ranges(self, groups, anchored_only=False, boards=True, riding=None):
        """(r, 2): the ranges of the groups (the anchored ones only) and of the boards, less the
        ``riding`` groups ((g,) bool, if given)."""
        keep = groups.anchored if anchored_only else np.ones(groups.count, bool)
        if riding is not None:
            keep = keep & ~riding
        ranges = np.column_stack([groups.lo[keep], groups.hi[keep]])
        return np.vstack([ranges, self.boards]) if boards else ranges


def _setbacks(ctx, i, gamma, tri_lo, tri_hi, hardware, extent):
    """(s, 2): the runs between an edge and the hardware or holes near it, which keep their
    size (:func:`.hardware.setback_ranges`)."""
    parts = ctx.parts
    plate, thin = plates(parts, i)
    if not (plate.any() or hardware.found.any()):
        return np.empty((0, 2))
    sunk = np.flatnonzero(sunk_triangles(parts, plate, thin, parts.face_part, ctx.geometry.lo, ctx.geometry.hi,
                                         tol.TOUCH * float((ctx.hi - ctx.lo).max())) & ctx.solid)
    return setback_ranges(parts, hardware, i, tri_lo[sunk], tri_hi[sunk], parts.face_part[sunk],
                          tol.MIN_SLAB * extent)


def _rigid_groups(parts, rigid, i, lo, hi, pairs, touch, extent, loose=None):
    """Touching rigid parts grouped, except that a group reaching from one end of the axis to
    the other (knobs side by side along a bar) cannot move as one while the piece grows: its
    parts move each on its own. An accessory (``loose``, (k,) bool) joins no group of other
    parts: a pillow against a bed's post rides on the mattress, the post stays with the frame."""
    if loose is not None and loose.any() and len(pairs):
        pairs = pairs[loose[pairs[:, 0]] == loose[pairs[:, 1]]]
    groups = rigid_groups(parts, rigid, i, lo, hi, pairs, touch)
    wide = np.flatnonzero((groups.lo <= lo + touch) & (groups.hi >= hi - touch))
    if not len(wide):
        return groups
    apart = np.isin(groups.part_group, wide)
    keep = ~(apart[pairs[:, 0]] | apart[pairs[:, 1]]) if len(pairs) else np.zeros(0, bool)
    return rigid_groups(parts, rigid, i, lo, hi, pairs[keep], touch)


def _bridges(parts, feature, small_groups, pairs):
    """(k,) bool: feature parts in a cluster of touching features that joins two or more groups
    of small parts (braces between two trestles, a stretcher between two legs): such a cluster
    spans between parts that must move apart, so it deforms with the map instead."""
    out = np.zeros(parts.count, bool)
    if not feature.any() or not len(pairs):
        return out
    index = np.flatnonzero(feature)
    local = np.full(parts.count, -1, np.int64)
    local[index] = np.arange(len(index))
    both = feature[pairs[:, 0]] & feature[pairs[:, 1]]
    from .parts import group_labels
    cluster = group_labels(len(index), local[pairs[both]])
    a, b = pairs[:, 0], pairs[:, 1]
    small_part = small_groups.part_group
    # (feature cluster, small group) for every feature touching a small part
    f = np.where(feature[a] & (small_part[b] >= 0), a, np.where(feature[b] & (small_part[a] >= 0), b, -1))
    g = np.where(f == a, small_part[b], small_part[a])
    keep = f >= 0
    if not keep.any():
        return out
    links = np.unique(np.column_stack([cluster[local[f[keep]]], g[keep]]), axis=0)
    clusters, counts = np.unique(links[:, 0], return_counts=True)
    joining = clusters[counts >= 2]
    out[index[np.isin(cluster, joining)]] = True
    return out


def _free_share(ctx, i, gamma, tri_lo, tri_hi, size):
    """(k,) float: per part, the share of its own extent that no steep triangle of it covers."""
    parts = ctx.parts
    pick = ctx.solid & (parts.face_part >= 0) & (gamma > tol.SOFT_GAMMA)
    covered = np.zeros(parts.count)
    if pick.any():
        lo = float(ctx.lo[i])
        stride = 2.0 * float(ctx.hi[i] - lo) + 1.0  # parts laid end to end so their ranges never merge
        part = parts.face_part[pick]
        merged = merge_ranges(tri_lo[pick] - lo + part * stride, tri_hi[pick] - lo + part * stride)
        owner = np.floor(merged[:, 0] / stride).astype(np.int64)
        covered = np.bincount(owner, weights=merged[:, 1] - merged[:, 0], minlength=parts.count)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(size > 0, np.clip(1.0 - covered / np.where(size > 0, size, 1.0), 0.0, 1.0), 0.0)


def _graded_plan(ctx, i, options, layout, tier, sign, amount, symmetric, gamma, tri_lo, tri_hi, lo, hi,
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
        plan = _Plan(strategy, _merge_runs(runs), hard, rigid=groups,
                     distortion=mean_change(lengths, rates, c, shrinking))
        if not options.fold_check:
            break
        early = _early_folds(ctx, i, plan, deform & ~_covered(tri_lo, tri_hi, hard), amount, sign, lo, hi)
        if not len(early):
            break
        hard = union(hard, np.column_stack([tri_lo[early], tri_hi[early]]))
        clean_hard = union(clean_hard, hard)
    return plan


def _early_folds(ctx, i, plan, bendable, amount, sign, lo, hi):
    """Triangles a plan bends that would fold before the reference change (of the given sign)."""
    slabs = tuple(Slab(a, b, True, r, kind=k) for a, b, r, k in plan.runs)
    axis = AxisAnalysis(AXES[i], lo, hi, 0.0, (), slabs, "")
    knots = axis.share_knots()[0][1:-1]
    index = ctx.bent(i, bendable & ctx.solid, knots)
    deltas = fold_deltas(ctx.points, ctx.faces, ctx.normals, index, i, axis.share_coordinate)
    # the plan's shares sit in the "grow" slot of the throwaway axis: a shrink is delta < 0
    early = (deltas > 0) & (deltas <= amount) if sign == "grow" else (deltas < 0) & (deltas >= -amount)
    return index[early]


def _merge_runs(runs):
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


def _combine(plans, extent):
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


def _rigid_samples(ctx, layout, axis, plans, lo, hi):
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
                sample[free[moved]] = _inverse_share(knots, below_x, wanted[moved])
    moving_parts = int(np.isin(groups.part_group, free).sum())
    return vertices, sample[group], room, moving_parts


def _inverse_share(knots, w, wanted):
    """x with w(x) = wanted on a non-decreasing piecewise-linear w (the first such x)."""
    k = np.clip(np.searchsorted(w, wanted, side="left"), 1, len(w) - 1)
    w0, w1 = w[k - 1], w[k]
    x0, x1 = knots[k - 1], knots[k]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(w1 > w0, (wanted - w0) / np.where(w1 > w0, w1 - w0, 1.0), 0.0)
    return x0 + t * (x1 - x0)


def _explain(notes, name, extent, options, plans, symmetric, rigid_count, plan0, deep_from):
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
