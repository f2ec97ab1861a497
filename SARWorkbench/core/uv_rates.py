"""The two rules of the texture correction (:mod:`.uv`), each giving the UV shares of a mesh:
``gradient`` (per UV island and cell of an axis, the gradient its stretched triangles share,
integrated along the axis) and ``paper`` (the paper's rule as written)."""

import numpy as np

from . import tol
from .mesh import BLOCK, face_normals, nondegenerate
from .slabs import DIRECTIONS
from .uv_islands import kept_islands, uv_islands, uv_jacobians


def gradient_shares(out, mesh, analysis, points, samples, share_of, extents, uv_lambda, axes):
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
    jacobians, valid = uv_jacobians(points, faces, mesh.uvs, axes)  # (m, 2, len(axes))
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
    longest = tol.UV_CELL * max(axis.extent, tol.TINY)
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


def paper_rates(mesh, points, stretch, extents, uv_lambda):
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
