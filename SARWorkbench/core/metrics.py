"""How good a resize is: the quality measures of DESIGN.md, on a mesh before and after."""

import numpy as np

from .slabs import AXES
from .mesh import face_normals, nondegenerate, referenced_vertices
from . import tol
from .resizing import axis_maps

#: Triangles leaning more than this on an axis (|n . axis|) must keep their edge lengths.
RIGID_GAMMA = 0.1


def _edges(vertices, faces):
    """(m, 3, 3) float: each triangle's edge vectors (v1-v0, v2-v1, v0-v2)."""
    corners = vertices[faces]
    return np.roll(corners, -1, axis=1) - corners


def distortion_report(before, after, rigid_gamma=RIGID_GAMMA):
    """Compare a mesh with its resized version.

    Parameters
    ----------
    before, after : Mesh
        Same faces; ``after`` is a resize of ``before``.
    rigid_gamma : float
        Triangles with |n . axis| above this count as features that must not deform.

    Returns
    -------
    dict
        ``extents_before``, ``extents_after`` (3 floats); ``normal_change_deg`` and
        ``max_normal_change_deg`` (area-weighted mean and maximum over all triangles);
        ``rigid_edge_error`` per axis name: among triangles leaning more than ``rigid_gamma`` on
        that axis, the largest change of an edge's length along that axis, relative to the
        extent (0 is perfect). For a resize along one axis this is the change of edge lengths.
    """
    used = referenced_vertices(before)
    n0, a0 = face_normals(before.vertices, before.faces)
    n1, _ = face_normals(after.vertices, after.faces)
    e_before = before.vertices[used].max(axis=0) - before.vertices[used].min(axis=0)
    e_after = after.vertices[used].max(axis=0) - after.vertices[used].min(axis=0)
    solid = nondegenerate(a0, float(e_before.max()))
    mean_deg, max_deg = normal_change_deg(n0, n1, a0 * solid)
    edges_before = _edges(before.vertices, before.faces)
    edges_after = _edges(after.vertices, after.faces)
    scale = max(float(e_before.max()), tol.TINY)
    rigid = {}
    for i, name in enumerate(AXES):
        leaning = solid & (np.abs(n0[:, i]) > rigid_gamma)
        change = np.abs(edges_after[leaning, :, i] - edges_before[leaning, :, i])
        rigid[name] = float(change.max() / scale) if leaning.any() else 0.0
    return {
        "extents_before": e_before.tolist(),
        "extents_after": e_after.tolist(),
        "normal_change_deg": mean_deg,
        "max_normal_change_deg": max_deg,
        "rigid_edge_error": rigid,
    }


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


def resize_normal_change(before, after, analysis=None, size=None):
    """The figures of :func:`distortion_report` that a resize prints, at a fraction of its cost.

    On a piece of the piecewise-linear map along every axis a triangle is scaled by the pieces'
    slopes s = (sx, sy, sz) (and moved), so its normal n turns into the direction of
    (nx / sx, ny / sy, nz / sz): its angle follows from n alone, and is exactly zero when the
    three slopes are equal (a protected feature, a rigid part, an axis left as it was). Only a
    triangle whose corners lie on different pieces (it spans a run's end, or holds a rigid
    part's corner and another) needs its corners before and after, as :func:`distortion_report`
    computes them. The normals and areas are the analysis' own (``analysis.normals`` and
    ``analysis.areas``, in its frame) when it keeps them, else they are computed for the
    triangles that can turn; the weight of the mean is :attr:`Analysis.solid_area`.

    Parameters
    ----------
    before, after : Mesh
        Same faces; ``after`` is a resize of ``before``.
    analysis : Analysis, optional
        The analysis ``after`` was resized with.
    size : sequence of 3 (float or None), optional
        The sizes it was resized to (as given to :func:`.resize.resize`). Without them, or
        without the analysis, every triangle's normals are computed from its corners.

    Returns
    -------
    dict
        ``extents_before``, ``extents_after`` (3 floats, of the vertices faces use),
        ``normal_change_deg`` (area-weighted mean, degrees) and ``max_normal_change_deg``: as
        :func:`distortion_report` gives them, except that a triangle which only moves or scales
        evenly counts as exactly 0 degrees instead of its rounding noise (below 1e-5 degrees).
    """
    faces = before.faces
    v0, v1 = before.vertices, after.vertices
    used = referenced_vertices(before)
    every = bool(used.all())
    maps = None if analysis is None or size is None else axis_maps(analysis, size)
    if maps is not None and _in_its_axes(analysis, before):
        # the analysis' extents are those of the vertices faces use; resize changes the
        # columns of the axes whose maps move and copies the others exactly
        e_before = analysis.extents
        changed = np.array([not m.is_identity for m in maps])
    else:
        e_before = _extent(v0 if every else v0[used])
        changed = np.array([not np.array_equal(v0[:, i], v1[:, i]) for i in range(3)])
    e_after = e_before.copy()
    if changed.any():
        e_after[changed] = _extent((v1 if every else v1[used])[:, changed])
    figures = {"extents_before": e_before.tolist(), "extents_after": e_after.tolist(),
               "normal_change_deg": 0.0, "max_normal_change_deg": 0.0}
    if not changed.any():
        return figures
    scale = float(e_before.max())
    if maps is None:
        turns = _Turns()
        for start in range(0, len(faces), TURNING_CHUNK):
            turns.add_corners(v0, v1, faces[start: start + TURNING_CHUNK], scale)
        total = turns.valid_weight
    else:
        turns, total = _turns_on_pieces(before, after, analysis, maps, scale)
    if total > 0:
        figures["normal_change_deg"] = turns.weighted / total
        figures["max_normal_change_deg"] = turns.max_deg
    return figures


#: Triangles handled at a time: bounded memory whatever the size, and each block's
#: temporaries stay in the processor's cache.
TURNING_CHUNK = 1 << 17


class _Turns:
    """Running sums of the turning angles: the weighted sum, the largest, and the weight of
    triangles with a normal before and after (and of those that lose it)."""

    def __init__(self):
        self.weighted = self.max_deg = self.valid_weight = self.lost_weight = 0.0

    def add(self, angle_deg, weights):
        if len(angle_deg):
            self.weighted += float(np.dot(angle_deg, weights))
            self.max_deg = max(self.max_deg, float(angle_deg.max()))

    def add_corners(self, v0, v1, faces, scale):
        """Triangles measured as :func:`distortion_report` measures them, from their corners."""
        n0, a0 = _normals(v0, faces)
        n1, _ = _normals(v1, faces)
        weights = a0 * nondegenerate(a0, scale)
        valid = (weights > 0) & n0.any(axis=1) & n1.any(axis=1)
        # a triangle that turns degenerate has no normal: it drops out of the weight, as there
        self.lost_weight += float(weights[~valid].sum())
        self.valid_weight += float(weights[valid].sum())
        if valid.any():
            cos = np.clip(np.einsum("ij,ij->i", n0[valid], n1[valid]), -1.0, 1.0)
            self.add(np.degrees(np.arccos(cos)), weights[valid])


def _turns_on_pieces(before, after, analysis, maps, scale):
    """(:class:`_Turns`, total weight) of a resize whose maps are known (see
    :func:`resize_normal_change`)."""
    faces, v0, v1 = before.faces, before.vertices, after.vertices
    piece, inverse, uneven = _pieces(analysis, maps, before)
    own = _in_its_axes(analysis, before)
    kept = own and getattr(analysis, "normals", None) is not None and getattr(analysis, "areas", None) is not None
    points = None if kept else analysis.frame_vertices(v0)
    turns = _Turns()
    spanning = []
    for start in range(0, len(faces), TURNING_CHUNK):
        block = faces[start: start + TURNING_CHUNK]
        corner_piece = piece[block]
        first = corner_piece[:, 0]
        affine = (first == corner_piece[:, 1]) & (first == corner_piece[:, 2])
        index = np.flatnonzero(affine & uneven[first])
        if len(index):
            if kept:
                normals = [np.take(analysis.normals[:, i], start + index) for i in range(3)]
            else:
                normals, areas = _normals(points, block[index])
                normals = [normals[:, i] for i in range(3)]
            at = first[index]
            turning, angle = _scaled_turn_deg(normals, [s if np.ndim(s) == 0 else s[at] for s in inverse])
            areas = analysis.areas[start + index[turning]] if kept else areas[turning]
            weights = areas * nondegenerate(areas, scale)
            solid = weights > 0  # as in the full report: a sliver's normal counts nowhere
            turns.add(angle[solid], weights[solid])
        spanning.append(start + np.flatnonzero(~affine))
    # the triangles that span pieces, few: together, from their corners
    spanning = np.concatenate(spanning)
    for start in range(0, len(spanning), TURNING_CHUNK):
        turns.add_corners(v0, v1, faces[spanning[start: start + TURNING_CHUNK]], scale)
    if own and getattr(analysis, "solid_area", None) is not None:
        total = analysis.solid_area
    else:
        total = 0.0
        for start in range(0, len(faces), TURNING_CHUNK):
            areas = _normals(v0, faces[start: start + TURNING_CHUNK])[1]
            total += float(np.dot(areas, nondegenerate(areas, scale)))
    return turns, total - turns.lost_weight


#: Combinations of pieces (on the stretched axes) looked up in tables indexed by a combined
#: code; beyond this many (thousands of rigid parts) the codes in use are renumbered.
MAX_PIECE_CODES = 1 << 16


def _in_its_axes(analysis, mesh):
    """Whether the analysis is of this mesh, in the mesh's own axes (its per-triangle
    figures then hold for the mesh as they are)."""
    return analysis.frame is None and (analysis.mesh is mesh or analysis.mesh.vertices is mesh.vertices)


def _pieces(analysis, maps, mesh):
    """Which piece of the map each vertex lies on, as one small integer for all axes.

    Returns
    -------
    piece : (n,) int
        Equal on two vertices when they lie on the same piece along every axis (a rigid part
        is a piece of its own, of slope 1).
    inverse : list of 3 ((p,) float or 1.0)
        1 / slope along each axis of each piece code (1.0 for an axis left as it was).
    uneven : (p,) bool
        Piece codes whose slopes differ between axes: the only affine triangles that turn.
    """
    samples = analysis.sample_points(mesh)
    codes = []
    for i, axis_map in enumerate(maps):
        if axis_map.is_identity:
            continue
        knots, slopes = axis_map.pieces()
        axis = analysis.axes[i]
        rigid = axis.rigid_vertices is not None and len(axis.rigid_vertices)
        if rigid:
            # a rigid part's corners share its sample point: one piece of slope 1 per part
            parts, which = np.unique(axis.rigid_samples, return_inverse=True)
            slopes = np.concatenate([slopes, np.ones(len(parts))])
        code = _piece_index(knots, samples[:, i], np.min_scalar_type(len(slopes) - 1))
        if rigid:
            code[axis.rigid_vertices] = len(knots) + 1 + which.reshape(-1)
        codes.append((i, code, 1.0 / slopes))
    num_codes = int(np.prod([len(inv) for _, _, inv in codes]))
    small = num_codes <= MAX_PIECE_CODES
    # every combination when they are few (the codes then decode arithmetically), else the
    # combinations in use, renumbered
    piece = np.zeros(len(samples), dtype=np.min_scalar_type(num_codes - 1) if small else np.int64)
    for _, code, inv in codes:
        if not small and piece.max(initial=0) >= np.iinfo(np.int64).max // len(inv):
            piece = np.unique(piece, return_inverse=True)[1].reshape(-1).astype(np.int64)
        piece *= len(inv)
        piece += code
    if small:
        representative = None
        combined = np.arange(num_codes)
    else:
        combined, representative, piece = np.unique(piece, return_index=True, return_inverse=True)
        piece = piece.reshape(-1).astype(np.min_scalar_type(len(combined) - 1))
        num_codes = len(combined)
    inverse = [1.0, 1.0, 1.0]
    stride = 1
    for i, code, inv in reversed(codes):
        if representative is None:
            inverse[i] = inv[(combined // stride) % len(inv)]
            stride *= len(inv)
        else:
            inverse[i] = inv[code[representative]]
    uneven = np.zeros(num_codes, dtype=bool)
    for i in range(3):
        for j in range(i + 1, 3):
            uneven |= np.asarray(inverse[i] != inverse[j])
    return piece, inverse, uneven


#: Up to this many knots a coordinate's piece is found by comparing with each (a few passes
#: over the vertices); beyond, by a binary search.
FEW_KNOTS = 16


def _piece_index(knots, x, dtype):
    """(n,) int of ``dtype``: the piece of each coordinate, ``searchsorted(knots, x, side="right")``."""
    if len(knots) > FEW_KNOTS:
        return np.searchsorted(knots, x, side="right").astype(dtype)
    x = np.ascontiguousarray(x)
    index = np.zeros(len(x), dtype=dtype)
    for knot in knots:
        index += x >= knot
    return index


def _normals(vertices, faces):
    """:func:`face_normals` of a few triangles: their corners gathered as rows (no copy of
    the vertices' whole columns)."""
    corners = vertices[faces]
    return face_normals(None, faces, [tuple(corners[:, k, i] for k in range(3)) for i in range(3)])


def _scaled_turn_deg(normals, inverse):
    """Which unit normals n turn when scaled to (nx / sx, ny / sy, nz / sz), and by how much.

    Parameters
    ----------
    normals : list of 3 (k,) float
        The normals' components.
    inverse : list of 3 ((k,) float or float)
        1 / slope per axis.

    Returns
    -------
    turning : (t,) int
        The normals that turn (the others keep their direction exactly).
    angle_deg : (t,) float
        Their angle, as atan2(|n x m|, n . m) with m the scaled normal: the cross product's
        components, ni nj (1/sj - 1/si), vanish exactly where the slopes are equal or the
        normal lies in a plane of equal slopes.
    """
    cross = np.zeros(len(normals[0]))
    for i, j in ((0, 1), (1, 2), (0, 2)):
        if np.ndim(inverse[i]) or np.ndim(inverse[j]) or inverse[i] != inverse[j]:
            term = normals[i] * normals[j]
            term *= inverse[j] - inverse[i]
            term *= term
            cross += term
    turning = np.flatnonzero(cross)
    n = [c[turning] for c in normals]
    s = [v if np.ndim(v) == 0 else v[turning] for v in inverse]
    dot = n[0] * n[0] * s[0] + n[1] * n[1] * s[1] + n[2] * n[2] * s[2]
    return turning, np.degrees(np.arctan2(np.sqrt(cross[turning]), dot))


def _extent(vertices):
    # column by column: a reduction along axis 0 of an (n, 3) array is several times slower
    return np.array([vertices[:, i].max() - vertices[:, i].min() for i in range(vertices.shape[1])])
