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

from .components import connected_components, first_and_inverse
from .defaults import UV_LAMBDA, UV_MODE
from .errors import ResizeError
from .islands import texture_islands
from .mesh import BLOCK, face_normals, nondegenerate
from .slabs import DIRECTIONS

MODES = ("gradient", "paper")



def uv_islands(mesh):
    """Label the UV islands of a mesh.

    Vertices with the same position and the same UV are one vertex of the texture map (files
    repeat corners in triangle soups and at material boundaries); islands are the connected
    components of the triangles through such welded vertices. A UV seam (same position,
    different UV) separates islands.

    Parameters
    ----------
    mesh : Mesh
        With UVs.

    Returns
    -------
    welded : (n,) int64
        Equal ids for vertices with equal position and UV.
    islands : (n,) int64
        Island of each vertex, 0..k-1.
    """
    if mesh.uvs is None:
        raise ResizeError("the mesh has no UVs")
    welded = _weld_rows(np.hstack([mesh.vertices, mesh.uvs], dtype=np.float64))
    num = int(welded.max()) + 1 if len(welded) else 0
    # 32-bit corners where they fit: what connected_components works in, without a 64-bit copy
    labels = connected_components(welded.astype(np.int32 if num < 2**31 else np.int64)[mesh.faces], num)
    return welded, labels[welded]


def uv_jacobians(vertices, faces, uvs):
    """Per-triangle UV Jacobians d(uv)/d(world).

    J solves J e1 = d1, J e2 = d2 and J n = 0 for the edges e1, e2 (world) and d1, d2 (UV) from
    the first corner: J = D (E^T E)^-1 E^T with E = [e1 e2] and D = [d1 d2].

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    uvs : (n, 2) float

    Returns
    -------
    jacobians : (m, 2, 3) float
        Zero for slivers.
    valid : (m,) bool
        False for slivers (no trustworthy Jacobian).
    """
    return _uv_jacobians(vertices, faces, uvs, (0, 1, 2))


def _uv_jacobians(vertices, faces, uvs, axes):
    """:func:`uv_jacobians` with only the columns of ``axes``: (m, 2, len(axes)) and (m,)."""
    vertices = np.asarray(vertices, dtype=np.float64)
    uvs = np.asarray(uvs, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    axes = list(axes)
    jacobians, valid = np.empty((len(faces), 2, len(axes))), np.empty(len(faces), dtype=bool)
    # a block of triangles at a time: a dozen (m, 3) temporaries at once were some 300 bytes a
    # triangle, the peak of a textured resize
    for start in range(0, len(faces), BLOCK):
        block = slice(start, start + BLOCK)
        full, valid[block] = _jacobians(vertices, faces[block], uvs)
        jacobians[block] = full[:, :, axes]
    return jacobians, valid


def _jacobians(vertices, faces, uvs):
    """:func:`uv_jacobians` of some triangles."""
    p0 = vertices[faces[:, 0]]
    e1 = vertices[faces[:, 1]] - p0
    e2 = vertices[faces[:, 2]] - p0
    t0 = uvs[faces[:, 0]]
    d1 = uvs[faces[:, 1]] - t0
    d2 = uvs[faces[:, 2]] - t0
    g11 = np.einsum("ij,ij->i", e1, e1)
    g12 = np.einsum("ij,ij->i", e1, e2)
    g22 = np.einsum("ij,ij->i", e2, e2)
    det = g11 * g22 - g12 * g12
    valid = det > tol.UV_SLIVER * g11 * g22
    with np.errstate(invalid="ignore", divide="ignore"):
        inv = np.where(valid, 1.0 / det, 0.0)
    # (E^T E)^-1 E^T, rows: the dual vectors of e1 and e2 in the triangle's plane
    dual1 = (g22 * inv)[:, None] * e1 - (g12 * inv)[:, None] * e2
    dual2 = (g11 * inv)[:, None] * e2 - (g12 * inv)[:, None] * e1
    jacobians = d1[:, :, None] * dual1[:, None, :] + d2[:, :, None] * dual2[:, None, :]
    return jacobians, valid


def jacobian_error(before, after, along_surface=True):
    """How far each triangle's UV Jacobian moved in a resize, relative to its size.

    The Jacobian is compared along the resized surface: e = ||J' - J P'|| / ||J|| (Frobenius),
    where J, J' are :func:`uv_jacobians` before and after and P' projects onto the resized
    triangle's plane. e = 0 exactly when the resized UVs are the old texture map, J, applied to
    the resized triangle: the texture keeps its density and orientation on the surface. (A face
    that tilts slightly as it stretches, |n . a| <= epsilon, changes J off its plane, where the
    texture is not defined; P' leaves that out.)

    Parameters
    ----------
    before, after : Mesh
        Same faces, both with UVs.
    along_surface : bool
        False compares the full 2 x 3 matrices, ||J' - J|| / ||J||: stricter for faces that tilt.

    Returns
    -------
    error : (m,) float
        0 where kept; inf where J was zero (one UV at every corner) and J' is not.
    valid : (m,) bool
        Triangles with a trustworthy Jacobian before and after.
    """
    if before.uvs is None or after.uvs is None:
        raise ResizeError("jacobian_error needs UVs before and after")
    if before.num_faces != after.num_faces or not np.array_equal(before.faces, after.faces):
        raise ResizeError("jacobian_error needs the same faces before and after")
    j0, valid0 = uv_jacobians(before.vertices, before.faces, before.uvs)
    j1, valid1 = uv_jacobians(after.vertices, after.faces, after.uvs)
    expected = j0
    if along_surface:
        normals, _ = face_normals(after.vertices, after.faces)
        # J P' = J - (J n') n'^T
        jn = np.einsum("mij,mj->mi", j0, normals)
        expected = j0 - jn[:, :, None] * normals[:, None, :]
    change = np.sqrt(np.einsum("mij,mij->m", j1 - expected, j1 - expected))
    size = np.sqrt(np.einsum("mij,mij->m", j0, j0))
    with np.errstate(invalid="ignore", divide="ignore"):
        error = np.where(size > 0, change / np.where(size > 0, size, 1.0),
                         np.where(change > 0, np.inf, 0.0))
    return error, valid0 & valid1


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
    if hit is None or not (_same(hit.vertices, mesh.vertices) and _same(hit.faces, mesh.faces)
                           and _same(hit.uvs, mesh.uvs)):
        hit = cache[key] = _Shares(mesh.vertices, mesh.faces, mesh.uvs, mesh.num_vertices)
    missing = sorted(set(int(i) for i in axes) - hit.done)
    if missing:
        points = analysis.frame_vertices(mesh.vertices)
        samples = analysis.sample_points(mesh)
        extents = np.maximum(analysis.extents, 1e-300)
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
        _gradient_shares(out, mesh, analysis, points, samples, share_of, extents, uv_lambda, axes)
        for i in axes if kept is not None else ():
            out[i, kept] = 0.0
        return
    # w of every vertex, per direction and axis: where a triangle's corners take different
    # shares of a change, it stretches
    share = np.stack([share_of(i) for i in range(3)], axis=2)  # (3 directions, n, 3 axes)
    rates = _paper_rates(mesh, points, share, extents, uv_lambda)  # (n, 3 axes, 2)
    for i in axes:
        out[i] = rates[:, i, None, :] * share[:, :, i].T[:, :, None]
        if kept is not None:
            out[i, kept] = 0.0


def kept_islands(mesh, analysis=None):
    """The mesh's UV islands and which of them keep their UVs in a resize (atlas regions and
    placed prints, :func:`.islands.texture_islands`), judged per the analysis' groups.

    Cached on the analysis for its own mesh.

    Returns
    -------
    found : TextureIslands
    islands : (n,) int64
        Island of each vertex.
    """
    if mesh.uvs is None:
        raise ResizeError("the mesh has no UVs")
    own = analysis is not None and analysis._own(mesh) and _same(analysis.mesh.uvs, mesh.uvs)
    if own and "_kept_islands" in analysis.__dict__:
        return analysis.__dict__["_kept_islands"]
    _, islands = uv_islands(mesh)
    used = np.zeros(mesh.num_vertices, bool)
    used[mesh.faces.ravel()] = True
    groups = analysis._groups if analysis is not None else None
    result = texture_islands(mesh.uvs, islands, groups, used), islands
    if own:
        analysis.__dict__["_kept_islands"] = result
    return result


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


def box_uvs(mesh, texel=100.0, scale=(1.0, 1.0)):
    """Give a mesh box-mapped UVs (cube projection), as a texture artist would for furniture.

    Each triangle is projected along the axis its normal is closest to; vertices are split where
    triangles projected along different axes meet (a seam, as in any box-mapped file). Seen from
    outside, no face's texture is mirrored: +x maps (y, z), -x (-y, z), +y (-x, z), -y (x, z),
    +z (x, y), -z (x, -y). Each projection's UVs are offset by a different fraction of a repeat,
    so that faces of two projections do not weld into one island where their UVs happen to
    coincide at a shared corner (as UV islands laid apart in a real file do not).

    Parameters
    ----------
    mesh : Mesh
    texel : float
        World length of one texture repeat (UV distance 1), in the mesh's unit.
    scale : (float, float)
        Extra factors on u and v (u and v densities that differ when unequal).

    Returns
    -------
    Mesh
        New vertices (split at the seams), faces re-indexed in the same order, UVs.
    """
    faces = mesh.faces
    normals, _ = face_normals(mesh.vertices, faces)
    dominant = np.abs(normals).argmax(axis=1)
    positive = normals[np.arange(len(faces)), dominant] >= 0
    direction = 2 * dominant + positive  # 0: -x, 1: +x, 2: -y, 3: +y, 4: -z, 5: +z
    key = faces * 6 + direction[:, None]  # one new vertex per (old vertex, projection)
    unique, new_faces = np.unique(key.ravel(), return_inverse=True)
    new_faces = new_faces.reshape(faces.shape)
    old = unique // 6
    side = unique % 6
    p = mesh.vertices[old]
    # (u axis, u sign, v axis, v sign) per projection
    table = np.array([[1, -1, 2, 1], [1, 1, 2, 1], [0, 1, 2, 1], [0, -1, 2, 1],
                      [0, 1, 1, -1], [0, 1, 1, 1]])
    rows = np.arange(len(old))
    t = table[side]
    u = t[:, 1] * p[rows, t[:, 0]]
    v = t[:, 3] * p[rows, t[:, 2]]
    uvs = np.column_stack([u * scale[0], v * scale[1]]) / float(texel)
    uvs += side[:, None] * np.array([0.1234567, 0.0765433])
    from .mesh import Mesh
    return Mesh(p, new_faces, uvs)


# --------------------------------------------------------------------------------------------
# the two rules


def _gradient_shares(out, mesh, analysis, points, samples, share_of, extents, uv_lambda, axes):
    """Per island and cell of each axis, the gradient its stretched triangles share, integrated
    over w along the axis to each vertex (see the module docstring), for ``axes``, into ``out``
    ((3 axes, n, 3 directions, 2)); ``share_of(i)``, (3 directions, n): each vertex's w."""
    faces = mesh.faces
    if not len(faces):
        return
    # the islands before the arrays that last: their welding's temporaries were the peak
    _, islands = kept_islands(mesh, analysis)
    if analysis._own(mesh) and analysis.normals is not None:
        normals, areas = analysis.normals, analysis.areas  # the same figures, kept by the analysis
    else:
        normals, areas = face_normals(points, faces)
    solid = nondegenerate(areas, float(extents.max()))
    jacobians, valid = _uv_jacobians(points, faces, mesh.uvs, axes)  # (m, 2, len(axes))
    for k, i in enumerate(axes):
        share = share_of(i)
        use = (_corner_spread(share, faces) > tol.UV_STRETCHED) & valid & solid \
            & (np.abs(normals[:, i]) < uv_lambda)
        if use.any():
            _axis_shares(out[i], analysis.axes[i], np.flatnonzero(use), faces, samples[:, i], share,
                         islands, areas, jacobians[:, :, k])


def _axis_shares(out, axis, index, faces, x_v, share, islands, areas, jacobians):
    """One axis' part of :func:`_gradient_shares`, written into ``out``.

    Parameters
    ----------
    out : (n, 3 directions, 2) float
    axis : AxisAnalysis
    index : (k,) int
        The triangles that inform the rates: stretched along the axis, not facing it.
    faces : (m, 3) int
    x_v : (n,) float
        Each vertex's sample point along the axis.
    share : (3 directions, n) float
        Each vertex's w.
    islands : (n,) int
    areas : (m,) float
    jacobians : (m, 2) float
        d(u, v) / dx of each triangle along the axis.
    """
    edges = _cells(axis)
    count = len(edges) - 1
    w_edges = np.stack([axis.share_coordinate(edges, d) for d in DIRECTIONS])  # (3, K + 1)
    keys, rate = _cell_rates(edges, index, faces, x_v, islands, areas, jacobians)
    # per vertex: the rates of its island integrated over w up to its sample point
    key_island, key_cell = keys // count, keys % count
    start = np.r_[True, key_island[1:] != key_island[:-1]]
    first_key = np.maximum.accumulate(np.where(start, np.arange(len(keys)), 0))
    sums = []  # per direction: each key's full rise, and the rises of its island's keys before it
    for k in range(len(DIRECTIONS)):
        dw = w_edges[k, key_cell + 1] - w_edges[k, key_cell]
        full = rate * dw[:, None]
        earlier = np.cumsum(full, axis=0) - full
        # sums within each island: less what came before the island's first key
        sums.append((full, earlier - earlier[first_key]))
    # a block of vertices at a time: a dozen (n, 2) temporaries at once were this step's peak
    for begin in range(0, len(x_v), BLOCK):
        block = slice(begin, begin + BLOCK)
        vertex_island = islands[block].astype(np.int64)
        cell_v = np.clip(np.searchsorted(edges, x_v[block], side="right") - 1, 0, count - 1)
        at = np.searchsorted(keys, vertex_island * count + cell_v, side="right") - 1
        found = (at >= 0) & (key_island[np.maximum(at, 0)] == vertex_island)
        at = np.maximum(at, 0)
        inside = found & (key_cell[at] == cell_v)
        for k, (full, base) in enumerate(sums):
            partial = share[k, block] - w_edges[k, cell_v]
            q = base[at] + np.where(inside[:, None], rate[at] * partial[:, None], full[at])
            out[block, k] = np.where(found[:, None], q, 0.0)


def _cell_rates(edges, index, faces, x_v, islands, areas, jacobians):
    """The rate of each (island, cell) the triangles ``index`` overlap along an axis cut at
    ``edges``: keys ``island * cells + cell`` ascending, (g,) int64, and their rates, (g, 2).
    A function of its own so that its rows, one per triangle and cell, end before the work
    per vertex begins."""
    count = len(edges) - 1
    x = x_v[faces[index]]  # (k, 3): corners where they evaluate the map
    lo, hi = x.min(axis=1), x.max(axis=1)
    del x
    first = np.clip(np.searchsorted(edges, lo, side="right") - 1, 0, count - 1)
    last = np.clip(np.searchsorted(edges, hi, side="left") - 1, first, count - 1)
    # one row per (triangle, cell it overlaps), weighted by its area there
    span = last - first + 1
    rows = np.repeat(np.arange(len(index)), span)
    cell = np.repeat(first, span) + (np.arange(int(span.sum())) - np.repeat(np.cumsum(span) - span, span))
    overlap = np.minimum(hi[rows], edges[cell + 1]) - np.maximum(lo[rows], edges[cell])
    width = (hi - lo)[rows]
    weight = areas[index][rows] * np.where(width > 0, np.clip(overlap, 0.0, None) / np.where(width > 0, width, 1.0), 1.0)
    del overlap, width
    keep = weight > 0
    rows, cell, weight = rows[keep], cell[keep], weight[keep]
    key = islands[faces[index[rows], 0]].astype(np.int64) * count + cell
    del cell
    keys, group = np.unique(key, return_inverse=True)
    del key
    return keys, _dominant(jacobians[index[rows]], weight, group.ravel(), len(keys))


def _corner_spread(share, faces):
    """(m,) float: per triangle, the most its corners' shares along one axis differ in any
    direction (``share``, (3 directions, n)). A block of triangles and a direction at a time:
    gathering every corner's shares at once, a (3 directions, m, 3 corners, 3 axes) array,
    took 216 bytes a triangle."""
    spread = np.zeros(len(faces))
    for begin in range(0, len(faces), BLOCK):
        block = slice(begin, begin + BLOCK)
        for w in share:
            corner = w[faces[block]]
            np.maximum(spread[block], corner.max(axis=1) - corner.min(axis=1), out=spread[block])
    return spread


def _cells(axis):
    """Cell edges along an axis for the UV rates: every run end of every direction, the middle,
    and splits so that no cell is longer than ``tol.UV_CELL`` of the extent."""
    ends = np.unique(np.concatenate([axis.share_knots(d)[0] for d in DIRECTIONS]
                                    + [np.array([axis.lo, 0.5 * (axis.lo + axis.hi), axis.hi])]))
    longest = tol.UV_CELL * max(axis.extent, 1e-300)
    pieces = np.maximum(np.ceil(np.diff(ends) / longest).astype(np.int64), 1)
    steps = np.concatenate([a + (b - a) * np.arange(k) / k for a, b, k in zip(ends[:-1], ends[1:], pieces)])
    return np.r_[steps, ends[-1]]


def _dominant(g, weights, groups, num_groups):
    """Per group, the area-weighted mean of the largest cluster of gradients.

    Gradients are binned on a grid of ``tol.UV_SAME_GRADIENT`` times the group's largest gradient;
    a bin's score is the weight in it and its 8 neighbours (so a cluster that a grid line cuts
    in two still wins), and the mean is taken over the winning bin and its neighbours.

    Parameters
    ----------
    g : (k, 2) float
    weights : (k,) float
    groups : (k,) int
        0..num_groups-1; groups without rows get a zero rate.

    Returns
    -------
    (num_groups, 2) float
    """
    scale = np.zeros(num_groups)
    np.maximum.at(scale, groups, np.abs(g).max(axis=1))
    step = tol.UV_SAME_GRADIENT * scale[groups]
    with np.errstate(invalid="ignore", divide="ignore"):
        q = np.where(step[:, None] > 0, np.rint(g / np.where(step > 0, step, 1.0)[:, None]), 0.0)
    # |g| <= scale, so |q| <= 1 / tol.UV_SAME_GRADIENT < 2**17: pack (group, qu, qv) into one int64
    half = 1 << 17
    q = q.astype(np.int64) + half
    key = (groups.astype(np.int64) << 36) | (q[:, 0] << 18) | q[:, 1]
    bins, inverse = np.unique(key, return_inverse=True)
    inverse = inverse.ravel()
    bin_weight = np.bincount(inverse, weights=weights, minlength=len(bins))
    score = np.zeros(len(bins))
    for du in (-1, 0, 1):
        for dv in (-1, 0, 1):
            neighbour = bins + (du << 18) + dv
            at = np.minimum(np.searchsorted(bins, neighbour), len(bins) - 1)
            score += np.where(bins[at] == neighbour, bin_weight[at], 0.0)
    bin_group = bins >> 36
    # best bin per group: sort by (group, score) and take each group's last
    order = np.lexsort((score, bin_group))
    last = np.r_[bin_group[order][1:] != bin_group[order][:-1], True]
    best = np.full(num_groups, -1, np.int64)
    best[bin_group[order][last]] = order[last]
    winner = bins[best[groups]]
    near = (np.abs(((key >> 18) & 0x3FFFF) - ((winner >> 18) & 0x3FFFF)) <= 1) & \
           (np.abs((key & 0x3FFFF) - (winner & 0x3FFFF)) <= 1)
    total = np.bincount(groups[near], weights=weights[near], minlength=num_groups)
    out = np.zeros((num_groups, 2))
    for c in range(2):
        out[:, c] = np.bincount(groups[near], weights=(weights * g[:, c])[near], minlength=num_groups)
    has = total > 0
    out[has] /= total[has, None]
    # a group whose gradients all have zero weight (never: areas of solid triangles are > 0)
    return out


def _paper_rates(mesh, points, stretch, extents, uv_lambda):
    """The paper's section 4.2, per axis: sF, a UV scale axis and a correlation per vertex, as
    (n, 3 axes, 2) rates of (u, v) per unit displacement."""
    n = mesh.num_vertices
    faces = mesh.faces
    rates = np.zeros((n, 3, 2))
    if not len(faces):
        return rates
    uvs = mesh.uvs
    normals, areas = face_normals(points, faces)
    solid = nondegenerate(areas, float(extents.max()))
    welded, _ = uv_islands(mesh)  # the paper's "vertex": one position with one UV
    num_welded = int(welded.max()) + 1
    corners = points[faces]  # (m, 3, 3)
    corner_uv = uvs[faces]  # (m, 3, 2)
    pairs = np.array([[0, 1], [1, 2], [2, 0]])
    rows = np.arange(len(faces))
    for axis in range(3):
        x = corners[:, :, axis]
        dist = np.abs(x[:, pairs[:, 1]] - x[:, pairs[:, 0]])  # (m, 3 pairs)
        pair = dist.argmax(axis=1)
        i, j = pairs[pair, 0], pairs[pair, 1]
        d_x = x[rows, j] - x[rows, i]  # signed, the pair farthest apart along the axis
        d_uv = corner_uv[rows, j] - corner_uv[rows, i]  # (m, 2)
        extent = np.abs(d_x) * solid
        if not extent.any():
            continue
        # equations 1 and 2: sF, UV distance per world distance, from the pair farthest apart
        # in the triangle with the largest axis extent. The paper reads |v_i - v_j| / d_ij as
        # its y runs along v; under its precondition (u and v of equal density, mapped along
        # the axes) that equals |uv_i - uv_j| / |p_i - p_j|, which does not depend on which UV
        # coordinate the axis runs along
        big = int(extent.argmax())
        tri = faces[big]
        s_f = float(np.linalg.norm(uvs[tri[j[big]]] - uvs[tri[i[big]]])
                    / np.linalg.norm(points[tri[j[big]]] - points[tri[i[big]]]))
        if s_f == 0.0:
            continue
        adjustable = solid & (np.abs(normals[:, axis]) < uv_lambda) & (d_x != 0)
        if not adjustable.any():
            continue
        # 4.2.3: the UV scale axis is the coordinate whose distance matches sF * distance
        expected = s_f * d_x
        miss = np.abs(np.abs(d_uv) - np.abs(expected)[:, None])  # (m, 2)
        uv_axis = miss.argmin(axis=1)
        chosen = d_uv[rows, uv_axis]
        sign = np.where(np.sign(chosen) == -np.sign(expected), -1.0, 1.0)
        # per vertex, the biggest adjustable triangle decides
        index = np.flatnonzero(adjustable)
        owners = np.repeat(index, 3)
        vertex = welded[faces[index].ravel()]
        order = np.lexsort((areas[owners], vertex))
        last = np.r_[vertex[order][1:] != vertex[order][:-1], True]
        pick = np.full(num_welded, -1, np.int64)
        pick[vertex[order][last]] = owners[order][last]
        tri = pick[welded]
        has = tri >= 0
        rates[has, axis, uv_axis[tri[has]]] = sign[tri[has]] * s_f
    return rates


# --------------------------------------------------------------------------------------------
# helpers


def _weld_rows(rows):
    """(n,) int64 ids, equal for byte-equal rows of a float array (-0.0 folded into 0.0).

    ``rows``, (n, k) float64 and C-contiguous, is the caller's to give up: its -0.0 become 0.0
    in place (copies of the rows were most of the islands' peak)."""
    np.add(rows, 0.0, out=rows)
    if not len(rows):
        return np.zeros(0, np.int64)
    # np.unique(return_inverse=True) of the rows' bytes without its copies of them: the same ids
    _, ids = first_and_inverse(rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).ravel())
    return ids


def _same(a, b):
    return a is b or (a is not None and b is not None and a.shape == b.shape and np.array_equal(a, b))
