"""The analysis phase: per axis, protected ranges and the slabs between them.

A triangle whose normal leans on the axis (gamma = |n . a| > epsilon) would be distorted by a
stretch along it, so its extent along the axis is protected. The gaps between merged protected
ranges are slabs (the paper's Scale Rectangles): only they stretch.

Beyond the paper, when an axis has no active slab the analysis tries, in order,
``rigid-parts`` (small separate components move rigidly with the map at their centre) and
``epsilon`` (epsilon raised step by step up to ``tol.MAX_EPSILON`` while the predicted mean
normal change at ``reference_growth`` stays within ``max_distortion_deg``), and reports which ran.
"""

from dataclasses import dataclass, field, replace

import numpy as np

from . import tol
from .components import connected_components, group_range, weld
from .frame import natural_frame
from .mesh import Mesh, ResizeError, face_normals, nondegenerate, referenced_vertices

AXES = ("x", "y", "z")

#: The epsilon steps the ``epsilon`` strategy tries above the user's epsilon.
EPSILON_STEPS = (0.025, 0.03, 0.035, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1)

STRATEGIES = ("rigid-parts", "epsilon")


@dataclass(frozen=True)
class Slab:
    """A stretchable run along one axis.

    lo, hi : float
        Its ends along the axis, in the mesh's unit.
    active : bool
        Whether it stretches (short runs, switched-off slabs do not).
    ratio : float
        Its share of the stretch: length / sum of active lengths (0 when inactive).
    manual : bool
        Added by hand.
    """

    lo: float
    hi: float
    active: bool
    ratio: float
    manual: bool = False

    @property
    def length(self):
        return self.hi - self.lo

    def to_dict(self):
        return {"lo": self.lo, "hi": self.hi, "length": self.length, "ratio": self.ratio,
                "active": self.active, "manual": self.manual}


@dataclass(frozen=True)
class AxisAnalysis:
    """What the analysis found along one axis.

    name : str
        "x", "y" or "z" (of the analysis frame).
    lo, hi : float
        The part's extent along the axis.
    epsilon : float
        The epsilon that produced these slabs (raised above the requested one by ``epsilon``).
    protected : tuple of (lo, hi)
        Merged protected ranges.
    slabs : tuple of Slab
        Sorted by ``lo``; indices are what ``disabled`` refers to.
    strategy : str
        "slabs" (the paper's rule with short runs), "rigid-parts", "epsilon",
        "rigid-parts+epsilon", or "none" when nothing on this axis can stretch.
    num_rigid_parts : int
        Separate components that move rigidly along this axis.
    distortion_deg, max_distortion_deg : float
        Area-weighted mean and maximum normal change (degrees) predicted for growing this axis
        to ``reference_growth`` times its extent; 0 where the paper's rule holds exactly.
    fold_low, fold_high : float
        The stretch c = s - 1 inside active slabs is safe for fold_low < c < fold_high: beyond,
        a triangle the map bends would fold over (see :func:`fold_limits`).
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
    max_distortion_deg: float = 0.0
    fold_low: float = -1.0
    fold_high: float = np.inf
    notes: tuple = ()
    # vertex indices moving rigidly and the axis coordinate of their component's anchor point
    rigid_vertices: np.ndarray = field(default=None, repr=False, compare=False)
    rigid_centres: np.ndarray = field(default=None, repr=False, compare=False)

    @property
    def extent(self):
        return self.hi - self.lo

    @property
    def active_slabs(self):
        return tuple(s for s in self.slabs if s.active)

    @property
    def num_slabs(self):
        return len(self.slabs)

    @property
    def active_length(self):
        return float(sum(s.length for s in self.slabs if s.active))

    @property
    def min_extent(self):
        """The size this axis must stay above: extent minus the active lengths (where the
        slabs would vanish), or more where a triangle would fold first."""
        return self.extent + max(self.fold_low, -1.0) * self.active_length

    @property
    def max_extent(self):
        """The size this axis must stay below (inf unless a triangle would fold beyond it)."""
        return self.extent + self.fold_high * self.active_length if self.can_resize else self.extent

    @property
    def can_resize(self):
        return self.active_length > 0

    def stretch_coordinate(self, x):
        """Active slab length below each coordinate.

        Parameters
        ----------
        x : (n,) float
            Coordinates along this axis.

        Returns
        -------
        (n,) float
            u(x) = sum over active slabs of clip(x, lo, hi) - lo. The resize moves a point by
            (s - 1) * u(x) + offset, so u is all a resize needs to know about the slabs.
        """
        u = np.zeros(len(x))
        scratch = np.empty(len(x))
        for slab in self.active_slabs:
            np.clip(x, slab.lo, slab.hi, out=scratch)
            scratch -= slab.lo
            u += scratch
        return u

    def to_dict(self):
        return {
            "lo": self.lo, "hi": self.hi, "extent": self.extent, "min_extent": self.min_extent,
            "max_extent": self.max_extent if np.isfinite(self.max_extent) else None,
            "epsilon": self.epsilon, "strategy": self.strategy,
            "num_rigid_parts": self.num_rigid_parts,
            "distortion_deg": self.distortion_deg, "max_distortion_deg": self.max_distortion_deg,
            "protected": [list(r) for r in self.protected],
            "slabs": [s.to_dict() for s in self.slabs],
            "notes": list(self.notes),
        }


class Analysis:
    """The result of :func:`analyze`: one :class:`AxisAnalysis` per axis, for one mesh.

    Attributes
    ----------
    mesh : Mesh
        The analysed mesh (its arrays are read-only, so caches against it stay valid).
    axes : tuple of AxisAnalysis
        x, y, z of the analysis frame.
    frame : (3, 3) float or None
        Rows are the frame's axes in the mesh's coordinates; None means the mesh's own x, y, z.
    parameters : dict
        The arguments that produced it.
    """

    def __init__(self, mesh, axes, frame, parameters):
        self.mesh = mesh
        self.axes = tuple(axes)
        self.frame = frame
        self.parameters = parameters
        self._stretch = None
        self._anchored = {}

    def axis(self, name):
        """The :class:`AxisAnalysis` of "x", "y", "z" or 0, 1, 2."""
        index = AXES.index(name) if isinstance(name, str) else int(name)
        return self.axes[index]

    @property
    def extents(self):
        """(3,) float: the part's size along the frame's axes."""
        return np.array([a.extent for a in self.axes])

    @property
    def min_extents(self):
        return np.array([a.min_extent for a in self.axes])

    def frame_vertices(self, vertices):
        """Vertices in the analysis frame."""
        return vertices if self.frame is None else vertices @ self.frame.T

    def stretch_coordinates(self, mesh=None):
        """(n, 3) float: :meth:`AxisAnalysis.stretch_coordinate` of every vertex on every axis.

        Rigid parts take the value at their anchor point, so they move without deforming.
        Cached for the analysed mesh: a resize is then one multiply-add over the vertices.
        """
        own = mesh is None or mesh is self.mesh or mesh.vertices is self.mesh.vertices
        if own and self._stretch is not None:
            return self._stretch
        mesh = self.mesh if mesh is None else mesh
        points = self.frame_vertices(mesh.vertices)
        u = np.empty((mesh.num_vertices, 3))
        for i, axis in enumerate(self.axes):
            u[:, i] = axis.stretch_coordinate(points[:, i])
            if axis.rigid_vertices is not None and len(axis.rigid_vertices):
                u[axis.rigid_vertices, i] = axis.stretch_coordinate(axis.rigid_centres)
        u.flags.writeable = False
        if own:
            self._stretch = u
        return u

    def anchored_stretch(self, anchors, mesh=None):
        """(n, 3) float: stretch coordinates minus the anchor's, so that a resize is
        ``displacement = (s - 1) * anchored`` with no offset left (cached for the own mesh).

        Parameters
        ----------
        anchors : tuple of 3 str
            "min", "center" or "max" per axis.
        """
        own = mesh is None or mesh is self.mesh or mesh.vertices is self.mesh.vertices
        key = tuple(anchors)
        if own and key in self._anchored:
            return self._anchored[key]
        u = self.stretch_coordinates(mesh)
        share = {"min": 0.0, "center": 0.5, "max": 1.0}
        at_anchor = np.array([share[a] * axis.active_length for a, axis in zip(anchors, self.axes)])
        anchored = u if not at_anchor.any() else u - at_anchor
        anchored.flags.writeable = False
        if own:
            self._anchored[key] = anchored
        return anchored

    def to_dict(self):
        return {
            "parameters": self.parameters,
            "frame": None if self.frame is None else self.frame.tolist(),
            "extents": self.extents.tolist(),
            "min_extents": self.min_extents.tolist(),
            "axes": {a.name: a.to_dict() for a in self.axes},
        }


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
    starts, ends = np.sort(lo), np.sort(hi)
    gap = starts[1:] - ends[:-1] > min_gap
    return np.column_stack([np.r_[starts[:1], starts[1:][gap]], np.r_[ends[:-1][gap], ends[-1:]]])


def free_gaps(ranges, lo, hi, min_gap):
    """(g, 2) float: the parts of [lo, hi] no range covers, longer than min_gap."""
    edges_lo = np.r_[lo, ranges[:, 1]]
    edges_hi = np.r_[ranges[:, 0], hi]
    edges_lo = np.maximum(edges_lo, lo)
    edges_hi = np.minimum(edges_hi, hi)
    keep = edges_hi - edges_lo > min_gap
    return np.column_stack([edges_lo[keep], edges_hi[keep]])


def fold_thresholds(points, faces, normals, candidates, i, slabs, extent, tri_range):
    """The stretch at which each bendable triangle would fold over.

    The map moves a triangle affinely (so it cannot fold) unless a slab end lies strictly
    between its lowest and highest corner while its corners take three distinct values along the
    axis. Slivers thinner than ``tol.FOLD_HEIGHT`` of the extent are let fold (a hairline).
    For the others, with c = s - 1 the stretch inside active slabs and u the stretch
    coordinate of each corner, the triangle's (unnormalised) normal is N0 + c * N1, linear in c,
    so the c at which it turns over is exact: c = -|N0| / (N1 . n0).

    Parameters
    ----------
    points : (n, 3) float
    faces : (m, 3) int
    normals : (m, 3) float
    candidates : (m,) bool
        Triangles the map may bend: unprotected and not rigid.
    i : int
        Axis.
    slabs : sequence of Slab
    extent : float
        The part's extent along the axis.
    tri_range : tuple of three (m,) arrays
        Each triangle's lowest and highest corner along the axis, and whether its corners take
        three distinct values there.

    Returns
    -------
    index : (k,) int
        Triangles that can fold.
    c_fold : (k,) float
        The stretch c at which each folds: growing folds it when c_fold > 0, shrinking when < 0.
    """
    active = [s for s in slabs if s.active]
    if not active or not candidates.any():
        return np.empty(0, np.int64), np.empty(0)
    knots = np.unique([v for s in active for v in (s.lo, s.hi)])
    lo, hi, distinct = tri_range
    index = np.flatnonzero(candidates & distinct)
    # a knot strictly inside the triangle's range
    crossing = (np.searchsorted(knots, hi[index], side="left") >
                np.searchsorted(knots, lo[index], side="right"))
    index = index[crossing]
    corners = points[faces[index]]
    e1, e2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    double_area = np.linalg.norm(np.cross(e1, e2), axis=1)
    longest = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2).max(axis=1)
    thick = double_area >= tol.FOLD_HEIGHT * extent * longest
    index, corners, e1, e2 = index[thick], corners[thick], e1[thick], e2[thick]
    axis = AxisAnalysis(AXES[i], 0.0, 0.0, 0.0, (), tuple(active), "")
    u = axis.stretch_coordinate(corners[:, :, i].ravel()).reshape(-1, 3)
    b1, b2 = np.zeros_like(e1), np.zeros_like(e2)
    b1[:, i], b2[:, i] = u[:, 1] - u[:, 0], u[:, 2] - u[:, 0]
    n0 = normals[index]
    size0 = np.einsum("ij,ij->i", np.cross(e1, e2), n0)
    rate = np.einsum("ij,ij->i", np.cross(e1, b2) + np.cross(b1, e2), n0)
    folds = rate != 0
    return index[folds], -size0[folds] / rate[folds]


def fold_limits(c_fold):
    """c_low, c_high: no triangle folds for c_low < c < c_high (-1 and inf when none can)."""
    grow, shrink = c_fold[c_fold > 0], c_fold[c_fold <= 0]
    return (float(max(shrink.max(), -1.0)) if len(shrink) else -1.0,
            float(grow.min()) if len(grow) else np.inf)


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
    inside = (k >= 0) & (lo < forbidden[np.maximum(k, 0), 1])
    lo[inside] = forbidden[k[inside], 1]
    k = np.searchsorted(forbidden[:, 0], hi, side="left") - 1
    inside = (k >= 0) & (hi < forbidden[np.maximum(k, 0), 1])
    hi[inside] = forbidden[k[inside], 0]
    return np.column_stack([lo, hi])


def make_slabs(gaps, short_run, manual=(), min_gap=0.0):
    """Turn free gaps (plus hand-made slabs) into :class:`Slab` objects with ratios.

    Parameters
    ----------
    gaps : (g, 2) float
    short_run : float
        Slabs shorter than this share of the longest slab on the axis stay inactive.
    manual : iterable of (lo, hi)
        Slabs added by hand; they override protection and are always active.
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
    return _with_ratios([Slab(float(a), float(b), bool(on), 0.0, bool(hand))
                         for (a, b), on, hand in zip(runs, active, is_manual)])


def switch_off(slabs, indices):
    """The slabs with some switched off by hand; the others share the stretch anew.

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
    return _with_ratios([replace(s, active=s.active and k not in off) for k, s in enumerate(slabs)])


def _with_ratios(slabs):
    total = sum(s.length for s in slabs if s.active)
    return tuple(replace(s, ratio=s.length / total if s.active else 0.0) for s in slabs)


@dataclass
class _Trial:
    """One candidate set of slabs for an axis."""

    ranges: np.ndarray      # (r, 2) merged protected ranges
    slabs: tuple
    bendable: np.ndarray    # (m,) bool: triangles the map may bend (unprotected, not rigid)
    spread: bool            # short runs made active to keep triangles from folding

    @property
    def has_active(self):
        return any(s.active for s in self.slabs)


@dataclass
class _Context:
    """Per-mesh data shared by the axes of one analysis."""

    points: np.ndarray      # (n, 3) vertices in the analysis frame
    faces: np.ndarray
    normals: np.ndarray     # (m, 3) unit normals in the frame, zero for degenerate triangles
    areas: np.ndarray
    solid: np.ndarray       # (m,) bool: triangles with a trustworthy normal
    lo: np.ndarray          # (3,) extent of the referenced vertices
    hi: np.ndarray
    _ranges: dict = field(default_factory=dict)
    labels: np.ndarray = None   # (n,) component of each vertex (computed on demand)
    part_lo: np.ndarray = None  # (k, 3) component ranges
    part_hi: np.ndarray = None

    def tri_range(self, i):
        """Per triangle along axis i: lowest corner, highest corner, and whether the corners
        take three distinct values, as (m,) arrays (computed once per axis)."""
        if i not in self._ranges:
            column = np.ascontiguousarray(self.points[:, i])
            a, b, c = column[self.faces[:, 0]], column[self.faces[:, 1]], column[self.faces[:, 2]]
            lo = np.minimum(np.minimum(a, b), c)
            hi = np.maximum(np.maximum(a, b), c)
            middle = a + b + c - lo - hi
            self._ranges[i] = (lo, hi, (middle > lo) & (middle < hi))
        return self._ranges[i]

    def components(self):
        if self.labels is None:
            ids = weld(self.points)
            welded = connected_components(ids[self.faces], int(ids.max()) + 1)
            self.labels = welded[ids]
            self.labels = np.unique(self.labels, return_inverse=True)[1].ravel()
            k = int(self.labels.max()) + 1
            self.part_lo = np.empty((k, 3))
            self.part_hi = np.empty((k, 3))
            for i in range(3):
                self.part_lo[:, i], self.part_hi[:, i] = group_range(self.points[:, i], self.labels, k)
        return self.labels


def analyze(mesh, epsilon=0.02, short_run=0.2, *, disabled=None, manual=None,
            strategies=STRATEGIES, max_distortion_deg=1.0, reference_growth=1.5, frame=None,
            fold_check=True):
    """Find the protected ranges and slabs of a mesh along x, y and z.

    Parameters
    ----------
    mesh : Mesh
    epsilon : float
        A triangle is protected on an axis when |n . axis| > epsilon (the paper's 0.02).
    short_run : float
        Slabs shorter than this share of the longest slab on their axis keep their size;
        0 reproduces the paper.
    disabled : dict of str to list of int, optional
        Slab indices to switch off per axis, e.g. {"x": [0]}.
    manual : dict of str to list of (lo, hi), optional
        Slabs to add by hand per axis, in the analysis frame's coordinates.
    strategies : sequence of str
        Fallbacks to try, in order, on an axis without an active slab: "rigid-parts",
        "epsilon". Empty gives the paper's rule (with short runs) only.
    max_distortion_deg : float
        Budget of the "epsilon" strategy: predicted area-weighted mean normal change, degrees.
    reference_growth : float
        The growth (target / extent) at which distortion is predicted.
    frame : None, "natural" or (3, 3) float
        None analyses along the mesh's own x, y, z (sizes then mean extents along them).
        "natural" finds the rotation that best aligns the part's faces with the axes, for parts a
        file holds slightly rotated; sizes then mean extents along that frame's axes.
    fold_check : bool
        Limit each axis to the sizes at which no triangle folds over (see :func:`fold_limits`):
        ``min_extent`` may rise and ``max_extent`` becomes finite. The paper's rule exactly is
        ``short_run=0, strategies=(), fold_check=False``.

    Returns
    -------
    Analysis
    """
    if not isinstance(mesh, Mesh):
        raise ResizeError(f"analyze needs a Mesh, got {type(mesh).__name__}")
    epsilon = _number("epsilon", epsilon, 0.0, 1.0)
    short_run = _number("short_run", short_run, 0.0, 1.0)
    max_distortion_deg = _number("max_distortion_deg", max_distortion_deg, 0.0, 90.0)
    reference_growth = _number("reference_growth", reference_growth, 1.0, 1e6)
    unknown = set(strategies) - set(STRATEGIES)
    if unknown:
        raise ResizeError(f"unknown strategy {sorted(unknown)[0]!r}; choose from {', '.join(STRATEGIES)}")
    disabled = _per_axis(disabled, "disabled")
    manual = _per_axis(manual, "manual")
    used = referenced_vertices(mesh)
    if not used.any():
        raise ResizeError("the mesh has no triangles")

    frame_asked = None if frame is None else frame if isinstance(frame, str) else "given"
    if isinstance(frame, str):
        if frame != "natural":
            raise ResizeError(f"unknown frame {frame!r}; use 'natural' or a 3x3 rotation")
        frame = natural_frame(mesh)
    elif frame is not None:
        frame = np.asarray(frame, dtype=np.float64)
        if frame.shape != (3, 3) or not np.allclose(frame @ frame.T, np.eye(3), atol=1e-9):
            raise ResizeError("frame must be a 3x3 rotation matrix (orthonormal rows)")
    points = mesh.vertices if frame is None else mesh.vertices @ frame.T
    lo = points[used].min(axis=0)
    hi = points[used].max(axis=0)
    reach = np.maximum(np.abs(lo), np.abs(hi))
    if (np.any((hi - lo < tol.FAR_FROM_ORIGIN * reach) & (hi > lo)) or reach.max() > tol.MAX_COORDINATE
            or not np.all(np.isfinite(hi - lo))):
        raise ResizeError(f"the part lies too far from the origin for its size (coordinates up to "
                          f"{reach.max():.3g}, extents {np.round(hi - lo, 6).tolist()}): double "
                          "precision cannot resize it exactly; move it nearer the origin first")
    normals, areas = face_normals(points, mesh.faces)
    solid = nondegenerate(areas, float((hi - lo).max()))
    ctx = _Context(points, mesh.faces, normals, areas, solid, lo, hi)

    axes = [
        _analyze_axis(ctx, i, epsilon, short_run, disabled.get(AXES[i], ()), manual.get(AXES[i], ()),
                      strategies, max_distortion_deg, reference_growth, fold_check)
        for i in range(3)
    ]
    parameters = {"epsilon": epsilon, "short_run": short_run, "strategies": list(strategies),
                  "max_distortion_deg": max_distortion_deg, "reference_growth": reference_growth,
                  "fold_check": bool(fold_check),
                  "frame": frame_asked,
                  "disabled": {k: list(map(int, v)) for k, v in disabled.items()},
                  "manual": {k: [list(map(float, r)) for r in v] for k, v in manual.items()}}
    return Analysis(mesh, axes, frame, parameters)


def _analyze_axis(ctx, i, epsilon, short_run, disabled, manual, strategies, budget_deg, growth,
                  fold_check):
    name = AXES[i]
    lo, hi = float(ctx.lo[i]), float(ctx.hi[i])
    extent = hi - lo
    min_gap = tol.MIN_SLAB * extent
    gamma = np.abs(ctx.normals[:, i])
    tri_lo, tri_hi, _ = tri_range = ctx.tri_range(i)
    notes = []
    if extent <= 0:
        return AxisAnalysis(name, lo, hi, epsilon, (), (), "none",
                            notes=(f"the part is flat along {name}: nothing to stretch",))

    manual = _checked_manual(manual, name, lo, hi)
    fold_dropped = []  # epsilons whose slabs all went because triangles would fold

    def attempt(eps, rigid):
        """Slabs for one epsilon, with or without the rigid parts' triangles: a _Trial."""
        protect = ctx.solid & (gamma > eps)
        span_lo, span_hi = lo, hi
        if rigid is not None:
            protect &= ~rigid[ctx.faces[:, 0]]
            core = ~rigid[ctx.faces[:, 0]]
            # slabs only where non-rigid geometry is: a rigid part beyond it just translates
            span_lo, span_hi = float(tri_lo[core].min()), float(tri_hi[core].max())
        ranges = merge_ranges(tri_lo[protect], tri_hi[protect], min_gap)
        gaps = free_gaps(ranges, span_lo, span_hi, min_gap)
        slabs = make_slabs(gaps, short_run, manual, min_gap)
        spread = False
        had_active = any(s.active for s in slabs)
        bendable = ~protect & ctx.solid
        if rigid is not None:
            bendable &= ~rigid[ctx.faces[:, 0]]
        if fold_check and not len(manual):  # hand-made slabs stay where the user put them

            def early_folds(slabs):
                """Triangles that would fold before the reference growth."""
                active_length = sum(s.length for s in slabs if s.active)
                if not active_length:
                    return np.empty(0, np.int64)
                c_ref = (growth - 1.0) * extent / active_length
                index, c_fold = fold_thresholds(ctx.points, ctx.faces, ctx.normals, bendable, i,
                                                slabs, extent, tri_range)
                return index[(c_fold > 0) & (c_fold <= c_ref)]

            early = early_folds(slabs)
            if len(early) and short_run > 0:
                # stretching the short runs too makes the map closer to uniform across triangles
                # that span several runs, which is what keeps them from folding
                everything = make_slabs(gaps, 0.0, manual, min_gap)
                if not len(early_folds(everything)):
                    slabs, early, spread = everything, early[:0], True
            for _ in range(8):
                if not len(early):
                    break
                # move slab ends off the triangles that would fold
                forbidden = merge_ranges(tri_lo[early], tri_hi[early], 0.0)
                gaps = safe_knots(gaps, forbidden)
                gaps = gaps[gaps[:, 1] - gaps[:, 0] > min_gap]
                slabs = make_slabs(gaps, short_run, manual, min_gap)
                early = early_folds(slabs)
            if had_active and not any(s.active for s in slabs):
                fold_dropped.append(eps)
        return _Trial(ranges, slabs, bendable, spread)

    trial = attempt(epsilon, None)
    if len(manual):
        strategies = ()  # the user steers this axis by hand: no fallback second-guesses them
    strategy, used_eps, rigid_mask, num_rigid = "slabs", epsilon, None, 0
    distortion = (0.0, 0.0)
    has_active = trial.has_active

    if not has_active and "rigid-parts" in strategies:
        mask, count = _rigid_parts(ctx, i)
        if count:
            rigid_mask, num_rigid = mask, count
            candidate = attempt(epsilon, mask)
            if candidate.has_active:
                trial, strategy, has_active = candidate, "rigid-parts", True

    if not has_active and "epsilon" in strategies:
        over_budget = None
        # with the rigid parts first, then without them (a rigid part may hold the only slab)
        for mask in ([rigid_mask, None] if rigid_mask is not None else [None]):
            for eps in (e for e in EPSILON_STEPS if e > epsilon):
                candidate = attempt(eps, mask)
                if not candidate.has_active:
                    continue
                predicted = _predict_distortion(ctx, i, candidate.slabs, mask, lo, hi, growth)
                if predicted[0] > budget_deg:
                    over_budget = over_budget or (eps, predicted[0])
                    continue
                trial, used_eps, distortion, has_active, rigid_mask = candidate, eps, predicted, True, mask
                strategy = "rigid-parts+epsilon" if mask is not None else "epsilon"
                notes.append(f"epsilon raised to {eps:g}: faces leaning up to "
                             f"{np.degrees(np.arcsin(eps)):.1f} deg off the axis stretch, "
                             f"{predicted[0]:.2f} deg mean normal change at {growth:g}x")
                break
            if has_active:
                break
        if not has_active and over_budget:
            notes.append(f"epsilon {over_budget[0]:g} would cost {over_budget[1]:.2f} deg mean "
                         f"normal change at {growth:g}x, over the {budget_deg:g} deg budget")

    if not has_active:
        strategy = "none"
        rigid_mask, num_rigid = None, 0
        if fold_dropped:
            notes.append(f"slabs along {name} were dropped: triangles spanning them would fold "
                         f"over before {growth:g}x")
        notes.append(f"no stretchable region along {name}: every run is protected or too short")
    if strategy.startswith("rigid"):
        notes.insert(0, f"{num_rigid} small separate part(s) move rigidly along {name}")
    elif num_rigid:
        rigid_mask, num_rigid = None, 0

    if trial.spread and has_active:
        notes.append("short runs stretch too: with the long runs alone, triangles spanning "
                     f"several runs would fold before {growth:g}x")
    if len(disabled):
        # numbered as the finished analysis shows them, whatever strategy found them
        trial = replace(trial, slabs=switch_off(trial.slabs, disabled))
        if has_active and not trial.has_active:
            notes.append(f"every slab along {name} is switched off: it keeps its size")
        has_active = trial.has_active
    active_share = sum(s.length for s in trial.slabs if s.active) / extent
    if has_active and active_share < tol.THIN_STRETCH:
        slope = 1 + (growth - 1) / active_share
        notes.append(f"only {active_share:.1%} of {name} stretches: at {growth:g}x those runs grow "
                     f"{slope:.0f}-fold, so gaps between parts may open or bands show; check the result")
    fold = (-1.0, np.inf)
    if fold_check and has_active:
        fold = fold_limits(fold_thresholds(ctx.points, ctx.faces, ctx.normals, trial.bendable, i,
                                           trial.slabs, extent, tri_range)[1])
    rigid_vertices = rigid_centres = None
    if rigid_mask is not None:
        rigid_vertices = np.flatnonzero(rigid_mask)
        labels = ctx.labels[rigid_vertices]
        rigid_centres = _anchor_points(ctx, i, labels)
    return AxisAnalysis(
        name, lo, hi, used_eps, tuple(map(tuple, trial.ranges.tolist())), trial.slabs, strategy, num_rigid,
        float(distortion[0]), float(distortion[1]), fold[0], fold[1], tuple(notes),
        rigid_vertices, rigid_centres)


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


def _rigid_parts(ctx, i):
    """(n,) bool mask of vertices in small separate parts along axis i, and their count."""
    labels = ctx.components()
    extent = ctx.hi[i] - ctx.lo[i]
    small = (ctx.part_hi[:, i] - ctx.part_lo[:, i]) <= tol.RIGID_PART * extent
    if small.all():
        # nothing would be left to stretch: the parts' layout is the shape
        return None, 0
    return small[labels], int(small.sum())


def _anchor_points(ctx, i, labels):
    """Axis coordinate each rigid part moves with: its centre, except that a part holding the
    part's lowest (highest) point moves with the low (high) end, so the extent stays exact."""
    centre = 0.5 * (ctx.part_lo[labels, i] + ctx.part_hi[labels, i])
    centre = np.where(ctx.part_lo[labels, i] <= ctx.lo[i], -np.inf, centre)
    return np.where(ctx.part_hi[labels, i] >= ctx.hi[i], np.inf, centre)


def _predict_distortion(ctx, i, slabs, rigid_mask, lo, hi, growth):
    """Mean and max normal change (degrees) of growing axis i to growth * extent with slabs."""
    axis = AxisAnalysis(AXES[i], lo, hi, 0.0, (), slabs, "")
    x = ctx.points[:, i]
    u = axis.stretch_coordinate(x)
    if rigid_mask is not None:
        u[rigid_mask] = 0.0  # rigid parts translate: no normal change
    moved = ctx.points.copy()
    moved[:, i] += (growth - 1.0) * (hi - lo) / axis.active_length * u
    after, _ = face_normals(moved, ctx.faces)
    return normal_change_deg(ctx.normals, after, ctx.areas * ctx.solid)


def normal_change_deg(before, after, weights):
    """Area-weighted mean and maximum angle between unit normals, in degrees.

    Parameters
    ----------
    before, after : (m, 3) float
        Unit normals (zero rows are skipped).
    weights : (m,) float
        Triangle areas; zero skips a triangle.
    """
    valid = (weights > 0) & before.any(axis=1) & after.any(axis=1)
    if not valid.any():
        return 0.0, 0.0
    cos = np.clip(np.einsum("ij,ij->i", before[valid], after[valid]), -1.0, 1.0)
    angle = np.degrees(np.arccos(cos))
    w = weights[valid]
    return float(np.dot(angle, w) / w.sum()), float(angle.max())


def _number(name, value, low, high):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ResizeError(f"{name} must be a number, got {value!r}") from None
    if not (low <= value <= high):
        raise ResizeError(f"{name} must be between {low:g} and {high:g}, got {value:g}")
    return value


def _per_axis(mapping, what):
    mapping = dict(mapping or {})
    for key in mapping:
        if key not in AXES:
            raise ResizeError(f"{what}: unknown axis {key!r}; use x, y or z")
    return mapping
