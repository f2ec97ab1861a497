"""Triangles a map bends, and the size changes at which they would fold over.

Per axis the map moves a point by delta * w(x), w the share of the size change below x
(piecewise linear). A triangle whose corners all lie in one linear piece of w moves affinely and
cannot fold. One that spans a knot of w with three distinct coordinates along the axis is bent:
its (unnormalised) normal is N(delta) = N0 + delta * N1, linear in delta because the three
displacements all lie along the axis, so the delta at which it turns over is exact:
delta = -|N0| / (N1 . n0). Slivers thinner than ``tol.FOLD_HEIGHT`` of the extent may fold
(a hairline). Resizing several axes at once multiplies such bends, so :func:`folded` checks the
triangles that any resized axis bends, on the resized coordinates.
"""

import numpy as np

from . import tol


def crossing_triangles(tri_lo, tri_hi, knots):
    """(k,) int64: the triangles with a knot strictly inside their range along the axis.

    Parameters
    ----------
    tri_lo, tri_hi : (m,) float
        Each triangle's lowest and highest corner along the axis.
    knots : (k,) float
        Sorted.
    """
    if not len(knots):
        return np.empty(0, np.int64)
    if len(knots) > tol.FEW_KNOTS:
        return np.flatnonzero(np.searchsorted(knots, tri_hi, side="left") > np.searchsorted(knots, tri_lo, side="right"))
    # a few knots: a comparison per knot streams through the ranges, where a binary search per
    # triangle jumps about
    crossing = np.zeros(len(tri_lo), bool)
    for knot in knots:
        crossing |= (tri_lo < knot) & (knot < tri_hi)
    return np.flatnonzero(crossing)


def bent_triangles(points, faces, index, i, extent):
    """The triangles among ``index`` (:func:`crossing_triangles`) that the map of axis i bends:
    three distinct corner coordinates along the axis, thicker than ``tol.FOLD_HEIGHT`` of the
    extent (a hairline sliver may fold).

    Returns
    -------
    (b,) int64
    """
    corners = points[faces[index]]
    along = corners[:, :, i]
    distinct = (along[:, 0] != along[:, 1]) & (along[:, 1] != along[:, 2]) & (along[:, 0] != along[:, 2])
    e1, e2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    double_area = np.linalg.norm(np.cross(e1, e2), axis=1)
    longest = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2).max(axis=1)
    return index[distinct & (double_area >= tol.FOLD_HEIGHT * extent * longest)]


def fold_deltas(points, faces, normals, index, i, share):
    """The size change at which each bent triangle folds.

    Parameters
    ----------
    points : (n, 3) float
    faces : (m, 3) int
    normals : (m, 3) float
    index : (k,) int
        Bent triangles (:func:`bent_triangles`).
    i : int
        Axis.
    share : callable
        x -> w(x), the share of the size change below each coordinate.

    Returns
    -------
    (k,) float
        delta at which each folds: growing folds it when > 0, shrinking when < 0; nan where the
        map does not turn it at all.
    """
    if not len(index):
        return np.empty(0)
    corners = points[faces[index]]
    e1, e2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    w = share(corners[:, :, i].ravel()).reshape(-1, 3)
    b1, b2 = np.zeros_like(e1), np.zeros_like(e2)
    b1[:, i], b2[:, i] = w[:, 1] - w[:, 0], w[:, 2] - w[:, 0]
    n0 = normals[index]
    size0 = np.einsum("ij,ij->i", np.cross(e1, e2), n0)
    rate = np.einsum("ij,ij->i", np.cross(e1, b2) + np.cross(b1, e2), n0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(rate != 0, -size0 / np.where(rate != 0, rate, 1.0), np.nan)


def fold_limits(deltas):
    """(low, high): no triangle folds for low < delta < high (-inf and inf when none can)."""
    deltas = deltas[np.isfinite(deltas)]
    grow, shrink = deltas[deltas > 0], deltas[deltas <= 0]
    return (float(shrink.max()) if len(shrink) else -np.inf,
            float(grow.min()) if len(grow) else np.inf)


def folded(before, after, faces, index):
    """Which of the given triangles turned over between two sets of coordinates.

    Parameters
    ----------
    before, after : (n, 3) float
    faces : (m, 3) int
    index : (k,) int

    Returns
    -------
    (j,) int64
        The triangles of ``index`` whose new normal points against the old one.
    """
    if not len(index):
        return np.empty(0, np.int64)
    tri = faces[index]

    def normal(p):
        return np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])

    return index[np.einsum("ij,ij->i", normal(before), normal(after)) <= 0]
