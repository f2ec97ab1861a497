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

    Each round, every face votes for the frame axis its normal is nearest to, if within a cone,
    weighted by area; the rotation that best maps the voting normals onto their axes (weighted
    Kabsch) updates the frame. The cone narrows stage by stage (``tol.FRAME_CONES``), so curved
    faces that lean a little either way stop pulling once the frame is close, and the last
    stage holds only faces that are truly flat and square, so it lands on them to float
    precision. Several schedules start from the mesh's axes (a wide first cone finds a larger
    turn, a narrow one is not misled by a tilted backrest); the frame in which more of the
    surface faces an axis exactly (within ``tol.FRAME_EXACT_DEG``) wins, and the mesh's own axes
    unless a turn gains ``tol.FRAME_GAIN`` of the area: a part with no flat face, or one whose
    flat faces all face the turning axis (tops of a chair turned about the vertical), keeps
    its axes. Rows are ordered and signed to lie nearest x, y, z: axes never swap.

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
    best = np.eye(3)
    if not len(normals):
        return best
    best_share = aligned_share(normals, areas, best)
    for cones in tol.FRAME_CONES:
        frame, held = np.eye(3), 0.0
        for cone_deg in cones:
            narrower = _align(normals, areas, frame, np.cos(np.radians(cone_deg)), iterations)
            share = aligned_share(normals, areas, narrower, cone_deg)
            if share < 0.5 * held:
                break  # too few faces are this flat: they are no longer the part's faces
            frame, held = narrower, share
        frame = _nearest_axes(frame)
        share = aligned_share(normals, areas, frame)
        if share > best_share + tol.FRAME_GAIN:
            best, best_share = frame, share
    return best


def aligned_share(normals, areas, frame, cone_deg=tol.FRAME_EXACT_DEG):
    """Share of the area whose normal is within ``cone_deg`` of a frame axis."""
    local = np.abs(normals @ frame.T).max(axis=1)
    return float(areas[local >= np.cos(np.radians(cone_deg))].sum() / areas.sum())


def _nearest_axes(frame):
    """The frame's rows reordered and signed so that row j is the one nearest axis j."""
    order = np.argmax(np.abs(frame), axis=0)
    if len(set(order.tolist())) < 3:
        return frame
    out = frame[order] * np.sign(frame[order, np.arange(3)])[:, None]
    if np.linalg.det(out) < 0:
        out[2] = -out[2]
    return out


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
