"""The part's natural frame: the rotation that lines its faces up with the axes.

Files often hold furniture a few degrees off the axes (exported from a scene, rotated by hand).
Then no face is parallel to x, and the paper's rule finds no slab. Opt-in only: sizes measured in
this frame differ from the mesh's own x, y, z extents.
"""

import numpy as np

from . import tol
from .mesh import face_normals


def natural_frame(mesh, iterations=20):
    """Rotation whose rows are the part's natural axes, closest to the mesh's own x, y, z.

    Each round, every face votes for the frame axis its normal is nearest to (within
    ``tol.FRAME_VOTE_DEG``), weighted by area; the rotation that best maps the voting normals
    onto their axes (weighted Kabsch) updates the frame. Axes never swap, since a part held
    less than 45 degrees off keeps its votes.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    (3, 3) float
        Orthonormal rows, determinant +1; the identity when the part is already aligned.
    """
    normals, areas = face_normals(mesh.vertices, mesh.faces)
    keep = areas > 0
    normals, areas = normals[keep], areas[keep]
    frame = np.eye(3)
    if not len(normals):
        return frame
    # a wide cone finds the frame, narrower ones refine it without curved faces' bias; the last
    # holds only faces that are truly flat and square, so it lands on them to float precision
    for cone_deg in (tol.FRAME_VOTE_DEG, tol.FRAME_REFINE_DEG, tol.FRAME_EXACT_DEG):
        frame = _align(normals, areas, frame, np.cos(np.radians(cone_deg)), iterations)
    # turn only when more of the surface ends up facing an axis: a tilted backrest or roof
    # can pull the votes of a part that was aligned all along
    if aligned_share(normals, areas, frame) <= aligned_share(normals, areas, np.eye(3)):
        return np.eye(3)
    return frame


def aligned_share(normals, areas, frame):
    """Share of the area whose normal is within ``tol.FRAME_REFINE_DEG`` of a frame axis."""
    local = np.abs(normals @ frame.T).max(axis=1)
    return float(areas[local >= np.cos(np.radians(tol.FRAME_REFINE_DEG))].sum() / areas.sum())


def _align(normals, areas, frame, cos_vote, iterations):
    for _ in range(iterations):
        local = normals @ frame.T
        nearest = np.argmax(np.abs(local), axis=1)
        along = local[np.arange(len(local)), nearest]
        votes = np.abs(along) >= cos_vote
        if not votes.any():
            break
        target = np.zeros((votes.sum(), 3))
        target[np.arange(len(target)), nearest[votes]] = np.sign(along[votes])
        w = areas[votes][:, None]
        # rotation q with q @ local ~ target, minimising the weighted squared distance
        h = (local[votes] * w).T @ target
        u, _, vt = np.linalg.svd(h)
        d = np.sign(np.linalg.det(vt.T @ u.T))
        q = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
        frame = q @ frame
        if np.allclose(q, np.eye(3), atol=1e-12):
            break
    return frame


def rotation_deg(frame):
    """Angle of the rotation a frame applies, in degrees."""
    return float(np.degrees(np.arccos(np.clip((np.trace(frame) - 1.0) / 2.0, -1.0, 1.0))))
