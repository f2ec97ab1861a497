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
