"""Separate parts of a mesh: vertices welded by position, then connected components."""

import numpy as np


def weld(vertices):
    """Identify vertices that sit at exactly the same position.

    Parameters
    ----------
    vertices : (n, 3) float

    Returns
    -------
    ids : (n,) int64
        Equal ids for equal positions. Files split vertices at UV seams and triangle soups repeat
        corners; both are one surface, so both must weld.
    """
    # + 0.0 folds -0.0 into 0.0 so the byte view compares them equal
    points = np.ascontiguousarray(vertices + 0.0)
    rows = points.view(np.dtype((np.void, points.dtype.itemsize * 3))).ravel()
    _, ids = np.unique(rows, return_inverse=True)
    return ids.ravel().astype(np.int64)


def connected_components(faces, num_vertices):
    """Label the connected components of a triangle mesh.

    Vectorised union-find: hook the larger root under the smaller for every edge, then halve
    pointers until every vertex points at its root; rounds grow with log(n), not with the mesh.

    Parameters
    ----------
    faces : (m, 3) int
    num_vertices : int

    Returns
    -------
    labels : (num_vertices,) int64
        Component index per vertex, 0..k-1 in order of each component's smallest vertex.
        Vertices no face uses get a component of their own.
    """
    parent = np.arange(num_vertices, dtype=np.int64)
    u = np.concatenate([faces[:, 0], faces[:, 1]])
    v = np.concatenate([faces[:, 1], faces[:, 2]])
    while True:
        ru, rv = parent[u], parent[v]
        differ = ru != rv
        if not differ.any():
            break
        u, v = u[differ], v[differ]
        ru, rv = ru[differ], rv[differ]
        np.minimum.at(parent, np.maximum(ru, rv), np.minimum(ru, rv))
        while True:
            grand = parent[parent]
            if np.array_equal(grand, parent):
                break
            parent = grand
    _, labels = np.unique(parent, return_inverse=True)
    return labels.ravel().astype(np.int64)


def group_range(values, labels, num_groups):
    """Minimum and maximum of values per group.

    Parameters
    ----------
    values : (n,) float
    labels : (n,) int
        Group of each value, 0..num_groups-1; every group must occur.

    Returns
    -------
    lo, hi : (num_groups,) float
    """
    order = np.argsort(labels, kind="stable")
    sorted_labels = labels[order]
    starts = np.flatnonzero(np.r_[True, sorted_labels[1:] != sorted_labels[:-1]])
    ordered = values[order]
    return np.minimum.reduceat(ordered, starts), np.maximum.reduceat(ordered, starts)
