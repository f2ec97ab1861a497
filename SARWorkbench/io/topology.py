"""Triangle topology that file readers judge: repeated corners, duplicate triangles, edge use.

Readers disagree on meshes that are closed in one sense and not in another. manifold3d
collapses a triangle with a repeated corner and calls the rest closed; trimesh and FreeCAD count
that triangle's edges and call the mesh open or non-manifold; lib3mf refuses the file outright.
These functions find such triangles, drop the ones whose removal cannot open a hole, and count
what each reader counts.
"""

import numpy as np

from ..core.components import weld


def row_groups(rows):
    """(m,) int64: which group of equal rows each row is in, groups numbered in the rows'
    lexicographic order (what ``np.unique(rows, axis=0, return_inverse=True)`` gives).

    Parameters
    ----------
    rows : (m, k) int
        Non-negative (vertex indices).

    Each row is packed into one int64 key (base: the largest entry plus one) when the keys fit,
    so one sort of integers does what ``np.unique(axis=0)`` does with a slower sort of
    row views (0.25 s on a 40k-triangle mesh's edges).
    """
    rows = np.asarray(rows, dtype=np.int64)
    if not rows.size:
        return np.zeros(len(rows), dtype=np.int64)
    rows = rows.reshape(len(rows), -1)
    base = int(rows.max()) + 1
    if rows.min() < 0 or base ** rows.shape[1] > np.iinfo(np.int64).max:
        _, group = np.unique(rows, axis=0, return_inverse=True)  # keys would overflow
        return group.ravel().astype(np.int64)
    keys = rows[:, 0].copy()
    for column in rows.T[1:]:
        keys *= base
        keys += column
    _, group = np.unique(keys, return_inverse=True)
    return group.astype(np.int64)


def repeated_corner_faces(faces):
    """(m,) bool: triangles that use one vertex twice or three times.

    Parameters
    ----------
    faces : (m, 3) int

    Such a triangle has no area and no normal whatever its coordinates. Its two non-degenerate
    edges are the same edge run both ways, so removing it never unpairs another triangle's
    edge: it can be dropped without opening a hole.
    """
    faces = np.asarray(faces)
    return (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 0] == faces[:, 2])


def duplicate_faces(faces):
    """(m,) bool: triangles to drop because another triangle has the same three corners.

    Of copies with the same orientation all but the first are marked; a triangle and a copy of
    it turned the other way are both marked (together they are a two-sided sheet of no volume,
    and each edge they hold is used once each way, so removing the pair unpairs nothing).

    Parameters
    ----------
    faces : (m, 3) int
    """
    faces = np.asarray(faces, dtype=np.int64)
    drop = np.zeros(len(faces), dtype=bool)
    if not len(faces):
        return drop
    corners = np.sort(faces, axis=1)
    # orientation: read from its smallest corner, does the triangle run (lo, mid, hi)?
    rows = np.arange(len(faces))
    after_lowest = faces[rows, (np.argmin(faces, axis=1) + 1) % 3]
    sign = np.where(after_lowest == corners[:, 1], 1, -1)
    group = row_groups(corners)
    counts = np.bincount(group)
    shared = counts[group] > 1
    if not shared.any():
        return drop
    for g in np.unique(group[shared]):
        members = np.flatnonzero(group == g)
        ups = members[sign[members] > 0]
        downs = members[sign[members] < 0]
        pairs = min(len(ups), len(downs))
        drop[ups[:pairs]] = True
        drop[downs[:pairs]] = True
        rest = ups[pairs:] if len(ups) > pairs else downs[pairs:]
        drop[rest[1:]] = True
    return drop


def clean_faces(faces):
    """Faces without repeated-corner and duplicate triangles.

    Parameters
    ----------
    faces : (m, 3) int
        Indices into welded vertices (one vertex per position), or the test means little.

    Returns
    -------
    faces : (k, 3) int64
        The triangles kept, in their order.
    kept : (m,) bool
        Which of the input's triangles those are.
    """
    faces = np.asarray(faces, dtype=np.int64)
    kept = ~repeated_corner_faces(faces)
    kept[kept] = ~duplicate_faces(faces[kept])
    return faces[kept], kept


def welded(vertices, faces):
    """Vertices merged by exact position, and the faces pointing at them.

    Returns
    -------
    points : (k, 3) float64
        One row per distinct position, in order of first use.
    faces : (m, 3) int64
    ids : (n,) int64
        The point of each input vertex.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    if not len(vertices):
        return vertices.reshape(0, 3), np.asarray(faces, dtype=np.int64).reshape(-1, 3), np.zeros(0, np.int64)
    ids = weld(vertices)  # the index of one vertex at each position
    # renumber in order of first occurrence, so an already shared mesh keeps its vertex order
    first = np.full(len(ids), len(ids), dtype=np.int64)
    np.minimum.at(first, ids, np.arange(len(ids)))
    used = np.flatnonzero(first < len(ids))
    order = used[np.argsort(first[used], kind="stable")]
    rank = np.empty(len(ids), dtype=np.int64)
    rank[order] = np.arange(len(order))
    ids = rank[ids]
    points = np.zeros((len(order), 3))
    points[ids] = vertices
    return points, ids[np.asarray(faces, dtype=np.int64)], ids


def edge_use(faces):
    """How the triangles' edges pair up, as the mesh readers count them.

    Parameters
    ----------
    faces : (m, 3) int
        Triangles on welded vertices; repeated-corner triangles count as they are (their edges
        are what trimesh and FreeCAD see).

    Returns
    -------
    dict
        ``num_edges`` (distinct undirected edges with two distinct ends), ``num_boundary_edges``
        (used by one triangle), ``num_nonmanifold_edges`` (by three or more),
        ``num_misoriented_edges`` (used twice, both times the same way: the two triangles
        disagree on which side is out), ``num_repeated_corner_faces``, ``num_duplicate_faces``.
    """
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    directed = directed[directed[:, 0] != directed[:, 1]]
    undirected = np.sort(directed, axis=1)
    forward = directed[:, 0] < directed[:, 1]
    if len(undirected):
        group = row_groups(undirected)
        counts = np.bincount(group)
        ups = np.bincount(group, weights=forward.astype(float), minlength=len(counts))
    else:
        counts = ups = np.zeros(0)
    repeated = repeated_corner_faces(faces)
    twice = counts == 2
    return {
        "num_edges": int(len(counts)),
        "num_boundary_edges": int(np.sum(counts == 1)),
        "num_nonmanifold_edges": int(np.sum(counts > 2)),
        "num_misoriented_edges": int(np.sum(twice & (ups != 1))),
        "num_repeated_corner_faces": int(repeated.sum()),
        "num_duplicate_faces": int(duplicate_faces(faces[~repeated]).sum()),
    }
