"""The processing phase: the per-axis piecewise-linear map.

Per axis, f(x) = x + delta * (w(x) - w(anchor)), where delta = target - extent and w(x) is the
share of the size change that lies below x (:meth:`AxisAnalysis.share_coordinate`): inside a run
with share r and length L the slope is 1 + delta * r / L, elsewhere 1. Growing and shrinking have
their own shares; a shrink beyond ``AxisAnalysis.deep_from`` adds a second stage with its own
(:meth:`AxisAnalysis.terms`). f is strictly increasing
while every run keeps a positive length, i.e. while the target lies between ``min_extent`` and
``max_extent``; the map is separable, so the whole map is a bijection: a watertight mesh stays
watertight and protected triangles only translate. Vertices of rigidly moving parts evaluate w
at their part's sample point (:meth:`Analysis.sample_points`), so the part only translates.
"""

import math
from dataclasses import dataclass

import numpy as np

from . import tol
from .analysis import ANCHOR_SHARE, Analysis
from .defaults import ANCHOR, UV_LAMBDA, UV_MODE
from .dimensions import axis_terms, dimension_changes, displacement
from .errors import REASONS, ResizeError
from .folds import folded
from .mesh import Mesh
from .patterns import PATTERN_MODES
from .pitch import pitch_layout
from .slabs import AXES, AxisAnalysis
from .uv import correct_uvs

ANCHORS = ("min", "center", "max")


@dataclass(frozen=True)
class AxisMap:
    """One axis' map for one size change: x -> x + delta * (w(x) - w(anchor)).

    axis : AxisAnalysis
    delta : float
        Target minus extent (0 keeps the axis).
    anchor : str
        "min", "center" or "max": the point of the extent that stays put.
    """

    axis: AxisAnalysis
    delta: float
    anchor: str = "min"

    @property
    def shrinking(self):
        return self.delta < 0

    @property
    def is_identity(self):
        return self.delta == 0

    @property
    def offset(self):
        """The anchor's translation: what the map adds to the map that holds the low end."""
        return -ANCHOR_SHARE[self.anchor] * self.delta

    @property
    def terms(self):
        """[(coefficient, direction)]: the change as contributions of the axis' shares."""
        return self.axis.terms(self.delta)

    def displacement(self, x):
        """(n,) float: how far points at these coordinates move along the axis."""
        x = np.asarray(x, dtype=np.float64)
        out = np.zeros(x.shape)
        for coefficient, direction in self.terms:
            out += coefficient * (self.axis.share_coordinate(x, direction) - ANCHOR_SHARE[self.anchor])
        return out

    def __call__(self, x):
        """Where the map takes coordinates (scalar in, scalar out)."""
        out = np.asarray(x, dtype=np.float64) + self.displacement(x)
        return float(out) if np.ndim(out) == 0 else out

    def pieces(self):
        """Where the map is linear and its slope there.

        Returns
        -------
        knots : (k,) float
            Ascending, distinct: the ends of the runs of every term, in the analysis frame.
        slopes : (k + 1,) float
            The map's derivative on each piece: piece ``searchsorted(knots, x, side="right")``
            holds x; the two outer pieces (and every piece of an identity) have slope 1.
        """
        terms = self.terms
        if not terms:
            return np.empty(0), np.ones(1)
        knots = np.unique(np.concatenate([self.axis.share_knots(d)[0] for _, d in terms]))
        rise = sum(c * np.diff(self.axis.share_coordinate(knots, d)) for c, d in terms)
        return knots, np.concatenate([[1.0], 1.0 + rise / np.diff(knots), [1.0]])

    def slab_length(self, slab):
        """The length a run takes: its length plus its share of each term of the change."""
        if not slab.active:
            return slab.length
        return slab.length + sum(c * slab.share(d) for c, d in self.terms)


def axis_maps(analysis, size, anchor="min"):
    """The three axes' maps for target sizes.

    Parameters
    ----------
    analysis : Analysis
    size : sequence of 3 (float or None)
        Target extents along the analysis frame's x, y, z; None keeps an axis.
    anchor : str or sequence of 3 str
        "min", "center" or "max": the point of the extent that stays put, per axis or for all.

    Returns
    -------
    tuple of 3 AxisMap

    Raises
    ------
    ResizeError
        For a size that is not a positive number, or outside the axis' limits.
    """
    size = _sizes(size)
    anchors = _anchors(anchor)
    maps = []
    for i, (target, axis) in enumerate(zip(size, analysis.axes)):
        delta = 0.0
        if target is not None:
            delta = target - axis.extent
            if abs(delta) <= tol.SAME_SIZE * max(axis.extent, 1.0):
                delta = 0.0
        if delta:
            _check_target(i, axis, target, delta)
        maps.append(AxisMap(axis, float(delta), anchors[i]))
    return tuple(maps)


def _check_target(i, axis, target, delta):
    if not (axis.can_grow if delta > 0 else axis.can_shrink):
        raise ResizeError(axis=i, target=target, reason="no_stretch",
                          detail=axis.notes[-1] if axis.notes else "no slab")
    if target <= axis.min_extent:
        if axis.fold_low > -np.inf and axis.extent + axis.fold_low >= axis.min_extent:
            reason = "fold"
        elif np.isfinite(axis.rigid_room) and axis.extent - axis.rigid_room >= axis.min_extent:
            reason = "rigid_parts"
        else:
            reason = "protected"
        raise ResizeError(axis=i, minimum=axis.min_extent, target=target, reason=reason)
    if target >= axis.max_extent:
        raise ResizeError(axis=i, maximum=axis.max_extent, target=target, reason="fold",
                          detail=f"{REASONS['fold']}; switching a slab off may help")


def resize(mesh, analysis, size=(None, None, None), anchor=ANCHOR, *, uv=UV_MODE, uv_lambda=UV_LAMBDA,
           dims=None, ranges=None, patterns=None):
    """Resize a mesh to new extents, stretching only its active slabs.

    Parameters
    ----------
    mesh : Mesh
        The analysed mesh (or one with equal vertices and faces; any other is refused).
    analysis : Analysis
        From :func:`analyze` on this mesh.
    size : sequence of 3 (float or None)
        Target extents along x, y, z (of the analysis frame) in the mesh's unit; None keeps one.
    anchor : "min", "center", "max" or a sequence of 3 of them
        What stays put on each axis: the minimum, the centre or the maximum of the extent.
    uv : "gradient", "paper" or "off"
        Texture-coordinate correction when the mesh has UVs (see :mod:`.uv`).
    uv_lambda : float
        Faces with |n . axis| at least this keep their UVs (the paper's lambda).
    dims : dict of str to float, optional
        New lengths of named dimensions (``analysis.dimensions``), e.g. {"seat_height": 480}:
        each change goes inside its dimension's ranges only; a size on the same axis takes the
        rest outside them (:mod:`.dimensions`).
    ranges : sequence of (axis, lo, hi, length), optional
        Runs the user names by their ends, e.g. ("z", 0, 430, 460): the run between lo and hi
        gets that length, as a dimension does.
    patterns : "regular", "pitch", "stretch" or None
        What happens to repeated elements (``analysis.patterns``, :mod:`.patterns`): "regular"
        keeps them whole with equal gaps, "stretch" stretches them as the rest of the axis (the
        paper's rule; the mesh is analysed again once for it), "pitch" keeps their pitch and adds
        or removes elements (:func:`.pitch.pitch_layout`: then the faces change). None: the
        analysis' own mode (``analyze(patterns=...)``, "regular" by default).

    Returns
    -------
    Mesh
        Same faces, same vertex order; new vertices (and UVs). Resizing to the current size
        returns the input's coordinates exactly. With ``patterns="pitch"`` a pattern that gains
        or loses elements gives a mesh with other faces.
    """
    if not isinstance(mesh, Mesh):
        raise ResizeError(f"resize needs a Mesh, got {type(mesh).__name__}")
    if not isinstance(analysis, Analysis):
        raise ResizeError(f"resize needs an Analysis from analyze(), got {type(analysis).__name__}")
    analysed = analysis.mesh
    if mesh is not analysed and mesh.vertices is not analysed.vertices and not (
            mesh.vertices.shape == analysed.vertices.shape and mesh.faces.shape == analysed.faces.shape
            and np.array_equal(mesh.vertices, analysed.vertices) and np.array_equal(mesh.faces, analysed.faces)):
        raise ResizeError("the analysis is of another mesh (its vertices or faces differ): "
                          "analyze this mesh first")
    if uv not in ("gradient", "paper", "off"):
        raise ResizeError(f"unknown uv mode {uv!r}; use gradient, paper or off")
    if patterns is not None:
        if patterns not in PATTERN_MODES:
            raise ResizeError(f"unknown patterns mode {patterns!r}; use {', '.join(PATTERN_MODES)}")
        if patterns == "pitch":
            regular = analysis.with_patterns("regular")
            out = resize(mesh, regular, size, anchor, uv=uv, uv_lambda=uv_lambda, dims=dims, ranges=ranges)
            return pitch_layout(regular, out, axis_maps(regular, size, anchor) if not (dims or ranges) else None)[0]
        analysis = analysis.with_patterns(patterns)
    if dims or ranges:
        changes = dimension_changes(analysis, dims, ranges)
        return _resize_with_dimensions(mesh, analysis, _sizes(size), _anchors(anchor), changes, uv, uv_lambda)
    maps = axis_maps(analysis, size, anchor)
    deltas = np.array([m.delta for m in maps])
    if not deltas.any():
        return mesh.replace()
    # the run-time hot path: shares minus the anchor's are cached per anchor and direction, so
    # displacement = deltas * anchored (plus a second term for a deep shrink); one allocation
    # and one or two passes
    anchors = [m.anchor for m in maps]
    first = [m.terms[0] if m.terms else (0.0, "grow") for m in maps]
    coefficients = np.array([c for c, _ in first])
    anchored = analysis.anchored_shares(anchors, [d for _, d in first], mesh)
    second = [(i, m.terms[1]) for i, m in enumerate(maps) if len(m.terms) > 1]
    changed = np.flatnonzero(deltas)
    if len(changed) > 1:
        _refuse_folds(mesh, analysis, maps, changed)
    uvs = None
    if mesh.uvs is not None and uv != "off":
        uvs = correct_uvs(mesh, analysis, maps, mode=uv, uv_lambda=uv_lambda)
    if analysis.frame is None:
        if len(changed) < 3:
            moved = np.array(mesh.vertices)
            for i in changed:  # a column each: cheaper than a full (n, 3) pass for one or two axes
                moved[:, i] += anchored[:, i] * coefficients[i]
        else:
            moved = _multiply_add(anchored, coefficients, mesh.vertices)
        for i, (c, d) in second:
            moved[:, i] += _column(analysis, anchors, i, d, mesh) * c
        return mesh.replace(vertices=moved, uvs=uvs)
    displacement = np.multiply(anchored, coefficients)
    for i, (c, d) in second:
        displacement[:, i] += _column(analysis, anchors, i, d, mesh) * c
    displacement = displacement @ analysis.frame
    displacement += mesh.vertices
    return mesh.replace(vertices=displacement, uvs=uvs)


def _resize_with_dimensions(mesh, analysis, size, anchors, changes, uv, uv_lambda):
    """:func:`resize` with named dimensions (:mod:`.dimensions`).

    ``changes`` maps an axis to its [(Dimension, new length)]; ``size`` and ``anchors`` are
    checked lists of three.
    """
    plain = [None if i in changes else size[i] for i in range(3)]
    maps = list(axis_maps(analysis, plain, anchors))
    points = analysis.frame_vertices(mesh.vertices)
    moved = np.array(points, dtype=np.float64)
    for i in range(3):
        if i in changes:
            delta = None if size[i] is None else size[i] - analysis.axes[i].extent
            terms = axis_terms(analysis, i, delta, changes[i])

            def samples_of(source, i=i):
                x = np.array(points[:, i], dtype=np.float64)
                if source.rigid_vertices is not None and len(source.rigid_vertices):
                    x[source.rigid_vertices] = source.rigid_samples
                return x

            if terms:
                moved[:, i] += displacement(analysis, i, terms, anchors[i], samples_of)
            maps[i] = AxisMap(analysis.axes[i], 0.0, anchors[i])
        elif not maps[i].is_identity:
            moved[:, i] += maps[i].displacement(analysis.sample_points(mesh)[:, i])
    # several maps, and dimensions' knots inside a triangle, can turn it over: check them all
    solid = np.flatnonzero(np.any(analysis.normals != 0, axis=1))
    turned = folded(points, moved, mesh.faces, solid)
    if len(turned):
        raise ResizeError(f"cannot resize to these sizes and dimensions: {len(turned)} triangle(s) would fold "
                          "over; change them less far", axis=min(changes), reason="fold")
    uvs = None
    if mesh.uvs is not None and uv != "off":
        # textures follow the plain sizes; along a dimension's axis they keep their coordinates
        uvs = correct_uvs(mesh, analysis, maps, mode=uv, uv_lambda=uv_lambda) if any(m.terms for m in maps) \
            else np.array(mesh.uvs)
    if analysis.frame is not None:
        moved = (moved - points) @ analysis.frame + mesh.vertices
    return mesh.replace(vertices=moved, uvs=uvs)


def _multiply_add(a, c, b, rows=16384):
    """a * c + b for (n, 3) arrays a, b and (3,) c, a block of rows at a time: the product stays
    in the processor's cache until it is added, instead of a second pass over memory."""
    out = np.empty_like(b, dtype=np.float64)
    for start in range(0, len(b), rows):
        block = out[start:start + rows]
        np.multiply(a[start:start + rows], c, out=block)
        block += b[start:start + rows]
    return out


def _column(analysis, anchors, i, direction, mesh):
    """One axis' anchored shares in one direction (from the cache of a full set)."""
    directions = ["grow", "grow", "grow"]
    directions[i] = direction
    return analysis.anchored_shares(anchors, directions, mesh)[:, i]


def _refuse_folds(mesh, analysis, maps, changed):
    """Several axes at once can turn over a triangle that each alone leaves be: check the
    triangles any resized axis bends, on their resized corners."""
    bent = [analysis.axes[i].bent for i in changed if analysis.axes[i].bent is not None]
    index = np.unique(np.concatenate(bent)) if bent else np.empty(0, np.int64)
    if not len(index):
        return
    corners = np.unique(mesh.faces[index].ravel())
    before = analysis.frame_vertices(mesh.vertices[corners])
    samples = analysis.sample_points(mesh)[corners]
    after = before.copy()
    for i in changed:
        after[:, i] += maps[i].displacement(samples[:, i])
    local = np.searchsorted(corners, mesh.faces[index])
    turned = folded(before, after, local, np.arange(len(index)))
    if len(turned):
        raise ResizeError(axis=int(changed[0]), reason="fold_together", together=tuple(map(int, changed)),
                          detail=f"{len(turned)} triangle(s) bent by both maps would fold over; resize "
                          "them less far, or one at a time")


def _sizes(size):
    try:
        size = list(size)
    except TypeError:
        raise ResizeError(f"size must be three numbers or None (x, y, z), got {size!r}") from None
    if len(size) != 3:
        raise ResizeError(f"size must have 3 entries (x, y, z), got {len(size)}")
    out = []
    for name, value in zip(AXES, size):
        if value is None:
            out.append(None)
            continue
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ResizeError(f"size {name} must be a number, got {value!r}") from None
        if not math.isfinite(value) or value <= 0:
            raise ResizeError(f"size {name} must be a positive number, got {value:g}")
        out.append(value)
    return out


def _anchors(anchor):
    anchors = [anchor] * 3 if isinstance(anchor, str) else list(anchor)
    if len(anchors) != 3 or any(a not in ANCHORS for a in anchors):
        raise ResizeError(f"anchor must be one of {', '.join(ANCHORS)} (or three of them), got {anchor!r}")
    return anchors
