"""Separate parts of a mesh: vertices welded by position, then connected components."""

import numpy as np


def weld(vertices, groups=None):
    """Identify vertices that sit at exactly the same position (and in the same group).

    Parameters
    ----------
    vertices : (n, 3) float
    groups : (n,) int, optional
        Only vertices of one group weld (two objects of a file whose corners coincide stay two).

    Returns
    -------
    ids : (n,) int64
        Equal ids for equal positions, each the index of one of the vertices there (so a mesh
        without repeated positions keeps its own order, and what reads vertices by these ids
        reads them near each other). Files split vertices at UV seams and triangle soups repeat
        corners; both are one surface, so both must weld.
    """
    # + 0.0 folds -0.0 into 0.0 so the bit patterns compare equal
    points = np.ascontiguousarray(np.asarray(vertices, dtype=np.float64) + 0.0)
    if not len(points):
        return np.zeros(0, np.int64)
    bits = points.view(np.uint64)
    key = _mix(_mix(_mix(bits[:, 0]) ^ bits[:, 1]) ^ bits[:, 2])
    if groups is not None:
        key = _mix(key ^ np.asarray(groups).astype(np.uint64))
    # one sort of 64-bit keys instead of rows; a collision (two positions, one key) is caught by
    # comparing every vertex with its key's first vertex, and then the rows are sorted
    _, ids, first = unique_inverse(key)
    same = np.array_equal(points[first[ids]], points)
    if same and groups is not None:
        same = np.array_equal(np.asarray(groups)[first[ids]], np.asarray(groups))
    if same:
        return first[ids].astype(np.int64)
    rows = points if groups is None else np.column_stack([points, np.asarray(groups, dtype=np.float64)])
    rows = np.ascontiguousarray(rows)
    _, first, ids = np.unique(rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).ravel(),
                              return_index=True, return_inverse=True)
    return first[ids.ravel()].astype(np.int64)


def unique_inverse(keys):
    """The distinct values of an integer array, where each value sits among them, and one index
    of each: ``np.unique(keys, return_index=True, return_inverse=True)`` without its stable sort
    (several times slower; equal keys need no order). The index is of any one occurrence.

    Returns
    -------
    values : (u,) sorted
    inverse : (k,) int64
        ``values[inverse] == keys``.
    index : (u,) int64
        ``keys[index] == values``.
    """
    keys = np.asarray(keys)
    if len(keys) > 1:
        # neighbours often repeat a key (the triangles of one face of a file lie together):
        # sort one key per run of equal neighbours, when that halves the work or better
        run_starts = np.empty(len(keys), bool)
        run_starts[:1] = True
        np.not_equal(keys[1:], keys[:-1], out=run_starts[1:])
        runs = np.flatnonzero(run_starts)
        if 2 * len(runs) <= len(keys):
            values, run_inverse, run_index = unique_inverse(keys[runs])
            run_of = np.cumsum(run_starts) - 1
            return values, run_inverse[run_of], runs[run_index]
    order = np.argsort(keys)
    ordered = keys[order]
    starts = np.empty(len(keys), bool)
    starts[:1] = True
    np.not_equal(ordered[1:], ordered[:-1], out=starts[1:])
    inverse = np.empty(len(keys), np.int64)
    inverse[order] = np.cumsum(starts) - 1
    return ordered[starts], inverse, order[starts]


def first_and_inverse(keys):
    """``np.unique(keys, return_index=True, return_inverse=True)[1:]``: the first row of each
    distinct key, keys in sorted order, and each row's distinct key, with two copies of the keys
    alive at most (np.unique holds four).

    Parameters
    ----------
    keys : (n,) integer or void
        Not used after (the caller passes its only reference): rows' bytes as one void key
        each compare as np.unique compares them.

    Returns
    -------
    first : (u,) int64
    inverse : (n,) int64
    """
    order = np.argsort(keys, kind="stable")  # as np.unique sorts when asked for first rows
    sorted_keys = keys[order]
    del keys
    starts = np.empty(len(order), dtype=bool)  # a row whose key differs from the one before
    starts[:1] = True
    starts[1:] = sorted_keys[1:] != sorted_keys[:-1]  # (no ufunc with out= for void keys)
    del sorted_keys
    first = order[starts]
    group = np.cumsum(starts, dtype=np.int64)
    group -= 1
    del starts
    inverse = np.empty(len(order), dtype=np.int64)
    inverse[order] = group
    return first, inverse


def _mix(z):
    """splitmix64's finaliser: every input bit moves about half of the output bits."""
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def connected_components(faces, num_vertices):
    """Label the connected components of a triangle mesh.

    Vectorised union-find by contraction: first every triangle hooks its corners under its
    lowest, then every edge not yet joined hooks its larger end under its smaller
    (when several edges hook one node, any of them wins: each still points lower, so the
    pointers form a forest), pointers halve until each node points at its root, and the roots
    become the nodes of a smaller graph holding the edges not yet joined. Each round shrinks the
    graph several-fold, so the pointer chasing runs on ever fewer nodes.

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
    index = np.int32 if num_vertices < 2**31 else np.int64  # half the memory traffic
    faces = np.asarray(faces).astype(index, copy=False).reshape(-1, 3)
    if not len(faces):
        return np.arange(num_vertices, dtype=np.int64)
    # the first round hooks every triangle's corners under its lowest: a million triangles
    # instead of two million edges
    a, b, c = faces[:, 0], faces[:, 1], faces[:, 2]
    low = np.minimum(np.minimum(a, b), c)
    high = np.maximum(np.maximum(a, b), c)
    middle = np.maximum(np.minimum(a, b), np.minimum(np.maximum(a, b), c))
    parent = np.arange(num_vertices, dtype=index)
    parent[middle] = low
    parent[high] = low
    label, count = _contract(parent)
    u = np.concatenate([label[a], label[b]])
    v = np.concatenate([label[b], label[c]])
    open_ = u != v
    u, v = u[open_], v[open_]
    while len(u):
        parent = np.arange(count, dtype=index)
        parent[np.maximum(u, v)] = np.minimum(u, v)
        node, count = _contract(parent)
        label = node[label]
        u, v = node[u], node[v]
        joined = u == v
        u, v = u[~joined], v[~joined]
    return label.astype(np.int64)


def _contract(parent):
    """Halve the pointers of a forest (each node pointing lower) until each points at its root,
    and number the roots in order: (node -> root's number, number of roots)."""
    while True:
        grand = parent[parent]
        if np.array_equal(grand, parent):
            break
        parent = grand
    # a root is the smallest node of its tree: numbering roots in order keeps that order
    root = parent == np.arange(len(parent), dtype=parent.dtype)
    number = np.cumsum(root, dtype=parent.dtype) - 1
    return number[parent], int(number[-1]) + 1


def group_range(values, labels):
    """Minimum and maximum of values per group.

    Parameters
    ----------
    values : (n, ...) float
    labels : (n,) int
        Group of each value, 0..g-1; every group must occur, n > 0.

    Returns
    -------
    lo, hi : (g, ...) float
    """
    order = np.argsort(labels)  # any order within a group: min and max do not care
    sorted_labels = labels[order]
    starts = np.flatnonzero(np.r_[True, sorted_labels[1:] != sorted_labels[:-1]])
    ordered = values[order]
    return np.minimum.reduceat(ordered, starts, axis=0), np.maximum.reduceat(ordered, starts, axis=0)
