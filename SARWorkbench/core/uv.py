"""Texture-coordinate correction (the paper's section 4.2): textures repeat, never smear.

When a run stretches, the texture on it must keep its density and repeat. Both modes here give,
per vertex, axis of the analysis frame and direction of change (growing, shrinking, a deep
shrink's second stage), a *UV share* Q: how much (u, v) change per unit of size change. A resize
by delta along an axis moves every UV by ``delta * Q`` (a deep shrink adds its second term, see
:meth:`SARWorkbench.core.AxisAnalysis.terms`), one multiply-add per vertex, which a web run time
repeats from per-vertex attributes.

``gradient`` (the default)
    Per triangle the UV Jacobian J = d(uv)/d(world) (2 x 3, zero along the normal) gives the
    gradient g = J a of (u, v) along axis a. A triangle whose corners move by different amounts
    along a keeps its Jacobian exactly when each corner's UV moves by g times its displacement.
    The axis is cut into cells (at the ends of the runs, at the middle, where a mirrored layout
    usually has its seam, and at most ``tol.UV_CELL`` of the extent long); per UV island
    (vertices welded by position *and* UV) and cell the rate r is the gradient its stretched
    triangles there share (area-dominant), and a vertex's Q is the integral of r dw along the
    axis up to its sample point, w being the share of the change below. A triangle whose
    island and cell agree keeps its Jacobian exactly; Q is continuous across cells, so islands
    stay whole; a turned or mirrored part of an island in another stretch of the axis gets its
    own rate there. Rotated layouts, u/v densities that differ and islands of different texel
    density come out right by construction.
``paper``
    The paper's rule as written: one UV scale factor sF per axis from the triangle with the
    largest extent along it, and per vertex a UV scale axis (u or v) and a correlation sign
    taken from its biggest adjustable triangle (|n . a| < lambda); Q = that rate times w.

In both modes faces with |n . a| >= lambda never inform a rate, and a vertex's Q is shared by
all vertices with its position and UV, so islands stay continuous.
"""

import numpy as np

from . import tol
from .defaults import UV_LAMBDA, UV_MODE
from .errors import ResizeError
from .uv_islands import box_uvs, jacobian_error, kept_islands, same_array, uv_islands, uv_jacobians
from .uv_rates import gradient_shares, paper_rates
from .slabs import DIRECTIONS

MODES = ("gradient", "paper")



def uv_shares(mesh, analysis, mode=UV_MODE, uv_lambda=UV_LAMBDA, axes=(0, 1, 2)):
    """How much (u, v) change per unit of size change, per vertex, axis and direction.

    Cached on the analysis per (mode, lambda), an axis once it is asked for: a resize after the
    first costs one multiply-add, and a resize along one axis works out only that axis' shares.

    Parameters
    ----------
    mesh : Mesh
        With UVs; the analysed mesh or one with the same vertices and faces.
    analysis : Analysis
    mode : "gradient" or "paper"
    uv_lambda : float
        Faces with |n . axis| at least this never inform a rate (the paper's lambda, 0..1).
    axes : sequence of int
        The axes (0, 1, 2 of the analysis frame) whose shares must be worked out; the others'
        are zero until asked for.

    Returns
    -------
    (n, 3, 3, 2) float
        shares[v, a, d] = d(u, v) / d(size change along axis a of the analysis frame) in
        direction d ("grow", "shrink", "deep"). Read-only; the same array for every call on
        one analysis, mode and lambda.
    """
    if mesh.uvs is None:
        raise ResizeError("the mesh has no UVs to correct")
    if mode not in MODES:
        raise ResizeError(f"unknown uv mode {mode!r}; use gradient, paper or off")
    try:
        uv_lambda = float(uv_lambda)
    except (TypeError, ValueError):
        raise ResizeError(f"uv_lambda must be a number, got {uv_lambda!r}") from None
    if not 0.0 < uv_lambda <= 1.0:
        raise ResizeError(f"uv_lambda must be above 0 and at most 1, got {uv_lambda:g}")
    if mesh.num_vertices != analysis.mesh.num_vertices:
        raise ResizeError(f"the analysis is of a mesh with {analysis.mesh.num_vertices} vertices, "
                          f"this one has {mesh.num_vertices}")
    cache = analysis.__dict__.setdefault("_uv_shares", {})
    key = (mode, uv_lambda)
    hit = cache.get(key)
    if hit is None or not (same_array(hit.vertices, mesh.vertices) and same_array(hit.faces, mesh.faces)
                           and same_array(hit.uvs, mesh.uvs)):
        hit = cache[key] = _Shares(mesh.vertices, mesh.faces, mesh.uvs, mesh.num_vertices)
    missing = sorted(set(int(i) for i in axes) - hit.done)
    if missing:
        points = analysis.frame_vertices(mesh.vertices)
        samples = analysis.sample_points(mesh)
        extents = np.maximum(analysis.extents, tol.TINY)
        if mode == "paper":
            missing = [0, 1, 2]  # its rates come for every axis at once
        _fill_shares(hit.by_axis, mesh, analysis, points, samples, extents, uv_lambda, mode, missing)
        hit.done.update(missing)
    return hit.shares


class _Shares:
    """The UV shares of one mesh on an analysis: stored axis by axis, (3 axes, n, 3 directions,
    2), so that an axis never asked for is never written (its pages are never touched), and
    read as (n, 3, 3, 2) through one read-only view."""

    def __init__(self, vertices, faces, uvs, num_vertices):
        self.vertices, self.faces, self.uvs = vertices, faces, uvs
        self.by_axis = np.zeros((3, num_vertices, len(DIRECTIONS), 2))
        self.done = set()
        self._view()

    def _view(self):
        self.shares = np.moveaxis(self.by_axis, 0, 1)
        self.shares.flags.writeable = False

    def __getstate__(self):  # a pickled view would be a copy, blind to axes filled after
        return {k: v for k, v in self.__dict__.items() if k != "shares"}

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._view()


def _fill_shares(out, mesh, analysis, points, samples, extents, uv_lambda, mode, axes):
    """Write the shares of ``axes`` into ``out`` ((3 axes, n, 3 directions, 2)); islands that
    do not tile (:func:`kept_islands`) keep theirs at zero: their texture stretches."""
    def share_of(i):  # (3 directions, n): w of every vertex along axis i
        return np.stack([analysis.axes[i].share_coordinate(samples[:, i], d) for d in DIRECTIONS])

    found, islands = kept_islands(mesh, analysis)
    kept = found.fixed[islands] if found.fixed.any() else None
    if mode == "gradient":
        gradient_shares(out, mesh, analysis, points, samples, share_of, extents, uv_lambda, axes)
        for i in axes if kept is not None else ():
            out[i, kept] = 0.0
        return
    # w of every vertex, per direction and axis: where a triangle's corners take different
    # shares of a change, it stretches
    share = np.stack([share_of(i) for i in range(3)], axis=2)  # (3 directions, n, 3 axes)
    rates = paper_rates(mesh, points, share, extents, uv_lambda)  # (n, 3 axes, 2)
    for i in axes:
        out[i] = rates[:, i, None, :] * share[:, :, i].T[:, :, None]
        if kept is not None:
            out[i, kept] = 0.0


def correct_uvs(mesh, analysis, maps, mode=UV_MODE, uv_lambda=UV_LAMBDA):
    """UVs after a resize.

    Parameters
    ----------
    mesh : Mesh
        With UVs (unchanged: a new array is returned).
    analysis : Analysis
    maps : sequence of 3 AxisMap
        The resize's maps (:func:`SARWorkbench.core.axis_maps`).
    mode, uv_lambda
        As in :func:`uv_shares`.

    Returns
    -------
    (n, 2) float
        ``mesh.uvs + sum over axes and their terms (c, d) of c * shares[:, axis, d]``, exactly
        this linear form (the web run time applies the same from the ``_SAR_UVSHARE_*``
        attributes).
    """
    changed = [i for i, axis_map in enumerate(maps) if axis_map.terms]
    shares = uv_shares(mesh, analysis, mode, uv_lambda, axes=changed)
    out = np.array(mesh.uvs, dtype=np.float64)
    for i, axis_map in enumerate(maps):
        for c, direction in axis_map.terms:
            out += c * shares[:, i, DIRECTIONS.index(direction)]
    return out


#: The texture correction's names; the islands and Jacobians it reads live in :mod:`.uv_islands`.
__all__ = ["MODES", "box_uvs", "correct_uvs", "jacobian_error", "kept_islands", "uv_islands", "uv_jacobians",
           "uv_shares"]
