"""How good a resize is: the quality measures of DESIGN.md, on a mesh before and after."""

import numpy as np

from .slabs import AXES
from .mesh import face_normals, nondegenerate, referenced_vertices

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
    scale = max(float(e_before.max()), 1e-300)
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


def resize_normal_change(before, after, analysis=None):
    """The figures of :func:`distortion_report` that a resize prints, at a fraction of its cost.

    Only triangles whose corners move apart can turn: a triangle whose three corners move by
    the same amount along every axis (a protected feature, a rigid part, a run that does not
    stretch) keeps its normal, so its angle is zero, and only the others' normals are computed,
    as :func:`distortion_report` computes them. The weight of the mean, the area of every
    non-degenerate triangle, comes from the analysis (:attr:`Analysis.solid_area`) when it is
    of ``before`` in its own axes; otherwise it is computed here.

    Parameters
    ----------
    before, after : Mesh
        Same faces; ``after`` is a resize of ``before``.
    analysis : Analysis, optional
        The analysis ``after`` was resized with.

    Returns
    -------
    dict
        ``extents_before``, ``extents_after`` (3 floats, of the vertices faces use),
        ``normal_change_deg`` (area-weighted mean, degrees) and ``max_normal_change_deg``: as
        :func:`distortion_report` gives them, except that triangles that only translate count
        as exactly 0 degrees instead of their rounding noise (below 1e-6 degrees).
    """
    faces = before.faces
    used = referenced_vertices(before)
    every = bool(used.all())
    v0, v1 = before.vertices, after.vertices
    shift = v1 - v0
    changed = shift.any(axis=0)  # an axis left as it was has its column copied exactly
    e_before = _extent(v0 if every else v0[used])
    e_after = e_before.copy()
    if changed.any():
        e_after[changed] = _extent((v1 if every else v1[used])[:, changed])
    scale = float(e_before.max())
    moving = np.zeros(len(faces), dtype=bool)
    if changed.any():
        # corner columns, contiguous (and 32-bit where they fit: half the bytes to gather)
        index_type = np.int32 if len(v0) < 2**31 else np.int64
        first, second, third = np.ascontiguousarray(faces.T, dtype=index_type)
        for i in np.flatnonzero(changed):
            column = np.ascontiguousarray(shift[:, i])
            at_first = np.take(column, first)
            moving |= at_first != np.take(column, second)
            moving |= at_first != np.take(column, third)
        del first, second, third, at_first
    del shift
    index = np.flatnonzero(moving)
    del moving
    own = (analysis is not None and analysis.frame is None and getattr(analysis, "solid_area", None) is not None
           and (analysis.mesh is before or analysis.mesh.vertices is v0))
    if own:
        total = analysis.solid_area
    else:
        areas = face_normals(v0, faces)[1]
        total = float(np.dot(areas, nondegenerate(areas, scale)))
    columns0 = [np.ascontiguousarray(v0[:, i]) for i in range(3)]
    columns1 = [np.ascontiguousarray(v1[:, i]) for i in range(3)]
    weighted = max_deg = 0.0
    for start in range(0, len(index), TURNING_CHUNK):  # bounded memory, whatever the size
        chunk = faces[index[start: start + TURNING_CHUNK]]
        n0, a0 = face_normals(v0, chunk, [tuple(c[chunk[:, k]] for k in range(3)) for c in columns0])
        n1, _ = face_normals(v1, chunk, [tuple(c[chunk[:, k]] for k in range(3)) for c in columns1])
        weights = a0 * nondegenerate(a0, scale)
        valid = (weights > 0) & n0.any(axis=1) & n1.any(axis=1)
        # a triangle that turns degenerate has no normal: it drops out of the weight, as there
        total -= float(weights[~valid].sum())
        if valid.any():
            cos = np.clip(np.einsum("ij,ij->i", n0[valid], n1[valid]), -1.0, 1.0)
            angle = np.degrees(np.arccos(cos))
            weighted += float(np.dot(angle, weights[valid]))
            max_deg = max(max_deg, float(angle.max()))
    mean_deg = weighted / total if total > 0 else 0.0
    if not total > 0:
        max_deg = 0.0
    return {"extents_before": e_before.tolist(), "extents_after": e_after.tolist(),
            "normal_change_deg": mean_deg, "max_normal_change_deg": max_deg}


#: Turning triangles whose normals are computed at a time.
TURNING_CHUNK = 1 << 18


def _extent(vertices):
    # column by column: a reduction along axis 0 of an (n, 3) array is several times slower
    return np.array([vertices[:, i].max() - vertices[:, i].min() for i in range(vertices.shape[1])])

