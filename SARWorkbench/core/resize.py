"""The processing phase: the per-axis piecewise-linear stretch.

Per axis, f(x) = x + (s - 1) * u(x) + offset, where u(x) is the active slab length below x
(see :meth:`Analysis.stretch_coordinates`), s = 1 + delta / active_length the slope inside
active slabs and delta = target - extent. f is strictly increasing while s > 0, i.e. while the
target exceeds ``min_extent``; the map is separable, so the whole map is a bijection: a
watertight mesh stays watertight and protected triangles only translate.
"""

import math

import numpy as np

from . import tol
from .analysis import AXES, Analysis
from .mesh import Mesh, ResizeError
from .uv import correct_uvs

ANCHORS = ("min", "center", "max")


def axis_maps(analysis, size, anchor="min"):
    """Slope-minus-one and offset of each axis' map for a target size.

    Parameters
    ----------
    analysis : Analysis
    size : sequence of 3 (float or None)
        Target extents along the analysis frame's x, y, z; None keeps an axis.
    anchor : str or sequence of 3 str
        "min", "center" or "max": the point of the extent that stays put, per axis or for all.

    Returns
    -------
    stretch : (3,) float
        s - 1 per axis (0 keeps the axis).
    offset : (3,) float
        Translation per axis that holds the anchor.

    Raises
    ------
    ResizeError
        For a size that is not a positive number, or at or below the axis' ``min_extent``.
    """
    size = _sizes(size)
    anchors = _anchors(anchor)
    stretch = np.zeros(3)
    offset = np.zeros(3)
    for i, (target, axis) in enumerate(zip(size, analysis.axes)):
        if target is None:
            continue
        delta = target - axis.extent
        if abs(delta) <= tol.SAME_SIZE * max(axis.extent, 1.0):
            continue
        if not axis.can_resize:
            raise ResizeError(
                f"cannot resize {AXES[i]} from {axis.extent:.6g} to {target:.6g}: nothing along "
                f"{AXES[i]} can stretch ({axis.notes[-1] if axis.notes else 'no slab'})",
                axis=i, target=target)
        if target <= axis.min_extent:
            why = ("protected features take that much" if axis.fold_low <= -1.0
                   else "below it a stretched triangle would fold over")
            raise ResizeError(
                f"cannot make {AXES[i]} {target:.6g}: it must stay above {axis.min_extent:.6g} ({why})",
                axis=i, minimum=axis.min_extent, target=target)
        if target >= axis.max_extent:
            raise ResizeError(
                f"cannot make {AXES[i]} {target:.6g}: it must stay below {axis.max_extent:.6g} "
                f"(beyond it a stretched triangle would fold over; switching a slab off may help)",
                axis=i, maximum=axis.max_extent, target=target)
        stretch[i] = delta / axis.active_length
        offset[i] = {"min": 0.0, "center": -0.5 * delta, "max": -delta}[anchors[i]]
    return stretch, offset


def resize(mesh, analysis, size=(None, None, None), anchor="min", *, uv="gradient", uv_lambda=0.8):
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

    Returns
    -------
    Mesh
        Same faces, same vertex order; new vertices (and UVs). Resizing to the current size
        returns the input's coordinates exactly.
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
    stretch, _ = axis_maps(analysis, size, anchor)
    if not stretch.any():
        return mesh.replace()
    # the run-time hot path: the anchor is folded into the cached coordinates, so that
    # displacement = (s - 1) * (u - u_anchor); one allocation and one or two passes
    anchored = analysis.anchored_stretch(_anchors(anchor), mesh)
    changed = np.flatnonzero(stretch)
    if analysis.frame is None and mesh.uvs is None and len(changed) < 3:
        moved = np.array(mesh.vertices)
        for i in changed:  # a column each: cheaper than a full (n, 3) pass for one or two axes
            moved[:, i] += anchored[:, i] * stretch[i]
        return mesh.replace(vertices=moved)
    displacement = np.multiply(anchored, stretch)
    uvs = None
    if mesh.uvs is not None and uv != "off":
        uvs = correct_uvs(mesh, analysis, displacement, mode=uv, uv_lambda=uv_lambda)
    if analysis.frame is not None:
        displacement = displacement @ analysis.frame
    displacement += mesh.vertices
    return mesh.replace(vertices=displacement, uvs=uvs)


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
