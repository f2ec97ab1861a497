"""What the texture correction (:mod:`.uv`) reads of a mesh's UVs: its islands (vertices
welded by position and UV), the UV Jacobians of its triangles, the islands that do not tile and
keep their UVs, and a box mapping for meshes that have none."""

import numpy as np

from . import tol
from .components import connected_components, first_and_inverse
from .errors import ResizeError
from .islands import texture_islands
from .mesh import BLOCK, Mesh, face_normals


def uv_islands(mesh):
    """Label the UV islands of a mesh.

    Vertices with the same position and the same UV are one vertex of the texture map (files
    repeat corners in triangle soups and at material boundaries); islands are the connected
    components of the triangles through such welded vertices. A UV seam (same position,
    different UV) separates islands.

    Parameters
    ----------
    mesh : Mesh
        With UVs.

    Returns
    -------
    welded : (n,) int64
        Equal ids for vertices with equal position and UV.
    islands : (n,) int64
        Island of each vertex, 0..k-1.
    """
    if mesh.uvs is None:
        raise ResizeError("the mesh has no UVs")
    welded = _weld_rows(np.hstack([mesh.vertices, mesh.uvs], dtype=np.float64))
    num = int(welded.max()) + 1 if len(welded) else 0
    # 32-bit corners where they fit: what connected_components works in, without a 64-bit copy
    labels = connected_components(welded.astype(np.int32 if num < 2**31 else np.int64)[mesh.faces], num)
    return welded, labels[welded]


def uv_jacobians(vertices, faces, uvs, axes=(0, 1, 2)):
    """Per-triangle UV Jacobians d(uv)/d(world).

    J solves J e1 = d1, J e2 = d2 and J n = 0 for the edges e1, e2 (world) and d1, d2 (UV) from
    the first corner: J = D (E^T E)^-1 E^T with E = [e1 e2] and D = [d1 d2].

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    uvs : (n, 2) float
    axes : sequence of int
        The world axes whose columns are wanted.

    Returns
    -------
    jacobians : (m, 2, len(axes)) float
        Zero for slivers.
    valid : (m,) bool
        False for slivers (no trustworthy Jacobian).
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    uvs = np.asarray(uvs, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    axes = list(axes)
    jacobians, valid = np.empty((len(faces), 2, len(axes))), np.empty(len(faces), dtype=bool)
    # a block of triangles at a time: a dozen (m, 3) temporaries at once were some 300 bytes a
    # triangle, the peak of a textured resize
    for start in range(0, len(faces), BLOCK):
        block = slice(start, start + BLOCK)
        full, valid[block] = _jacobians(vertices, faces[block], uvs)
        jacobians[block] = full[:, :, axes]
    return jacobians, valid


def _jacobians(vertices, faces, uvs):
    """:func:`uv_jacobians` of some triangles."""
    p0 = vertices[faces[:, 0]]
    e1 = vertices[faces[:, 1]] - p0
    e2 = vertices[faces[:, 2]] - p0
    t0 = uvs[faces[:, 0]]
    d1 = uvs[faces[:, 1]] - t0
    d2 = uvs[faces[:, 2]] - t0
    g11 = np.einsum("ij,ij->i", e1, e1)
    g12 = np.einsum("ij,ij->i", e1, e2)
    g22 = np.einsum("ij,ij->i", e2, e2)
    det = g11 * g22 - g12 * g12
    valid = det > tol.UV_SLIVER * g11 * g22
    with np.errstate(invalid="ignore", divide="ignore"):
        inv = np.where(valid, 1.0 / det, 0.0)
    # (E^T E)^-1 E^T, rows: the dual vectors of e1 and e2 in the triangle's plane
    dual1 = (g22 * inv)[:, None] * e1 - (g12 * inv)[:, None] * e2
    dual2 = (g11 * inv)[:, None] * e2 - (g12 * inv)[:, None] * e1
    jacobians = d1[:, :, None] * dual1[:, None, :] + d2[:, :, None] * dual2[:, None, :]
    return jacobians, valid


def jacobian_error(before, after, along_surface=True):
    """How far each triangle's UV Jacobian moved in a resize, relative to its size.

    The Jacobian is compared along the resized surface: e = ||J' - J P'|| / ||J|| (Frobenius),
    where J, J' are :func:`uv_jacobians` before and after and P' projects onto the resized
    triangle's plane. e = 0 exactly when the resized UVs are the old texture map, J, applied to
    the resized triangle: the texture keeps its density and orientation on the surface. (A face
    that tilts slightly as it stretches, |n . a| <= epsilon, changes J off its plane, where the
    texture is not defined; P' leaves that out.)

    Parameters
    ----------
    before, after : Mesh
        Same faces, both with UVs.
    along_surface : bool
        False compares the full 2 x 3 matrices, ||J' - J|| / ||J||: stricter for faces that tilt.

    Returns
    -------
    error : (m,) float
        0 where kept; inf where J was zero (one UV at every corner) and J' is not.
    valid : (m,) bool
        Triangles with a trustworthy Jacobian before and after.
    """
    if before.uvs is None or after.uvs is None:
        raise ResizeError("jacobian_error needs UVs before and after")
    if before.num_faces != after.num_faces or not np.array_equal(before.faces, after.faces):
        raise ResizeError("jacobian_error needs the same faces before and after")
    j0, valid0 = uv_jacobians(before.vertices, before.faces, before.uvs)
    j1, valid1 = uv_jacobians(after.vertices, after.faces, after.uvs)
    expected = j0
    if along_surface:
        normals, _ = face_normals(after.vertices, after.faces)
        # J P' = J - (J n') n'^T
        jn = np.einsum("mij,mj->mi", j0, normals)
        expected = j0 - jn[:, :, None] * normals[:, None, :]
    change = np.sqrt(np.einsum("mij,mij->m", j1 - expected, j1 - expected))
    size = np.sqrt(np.einsum("mij,mij->m", j0, j0))
    with np.errstate(invalid="ignore", divide="ignore"):
        error = np.where(size > 0, change / np.where(size > 0, size, 1.0),
                         np.where(change > 0, np.inf, 0.0))
    return error, valid0 & valid1


def kept_islands(mesh, analysis=None):
    """The mesh's UV islands and which of them keep their UVs in a resize (atlas regions and
    placed prints, :func:`.islands.texture_islands`), judged per the analysis' groups.

    Cached on the analysis for its own mesh.

    Returns
    -------
    found : TextureIslands
    islands : (n,) int64
        Island of each vertex.
    """
    if mesh.uvs is None:
        raise ResizeError("the mesh has no UVs")
    own = analysis is not None and analysis._own(mesh) and same_array(analysis.mesh.uvs, mesh.uvs)
    if own and "_kept_islands" in analysis.__dict__:
        return analysis.__dict__["_kept_islands"]
    _, islands = uv_islands(mesh)
    used = np.zeros(mesh.num_vertices, bool)
    used[mesh.faces.ravel()] = True
    groups = analysis._groups if analysis is not None else None
    result = texture_islands(mesh.uvs, islands, groups, used), islands
    if own:
        analysis.__dict__["_kept_islands"] = result
    return result


def box_uvs(mesh, texel=100.0, scale=(1.0, 1.0)):
    """Give a mesh box-mapped UVs (cube projection), as a texture artist would for furniture.

    Each triangle is projected along the axis its normal is closest to; vertices are split where
    triangles projected along different axes meet (a seam, as in any box-mapped file). Seen from
    outside, no face's texture is mirrored: +x maps (y, z), -x (-y, z), +y (-x, z), -y (x, z),
    +z (x, y), -z (x, -y). Each projection's UVs are offset by a different fraction of a repeat,
    so that faces of two projections do not weld into one island where their UVs happen to
    coincide at a shared corner (as UV islands laid apart in a real file do not).

    Parameters
    ----------
    mesh : Mesh
    texel : float
        World length of one texture repeat (UV distance 1), in the mesh's unit.
    scale : (float, float)
        Extra factors on u and v (u and v densities that differ when unequal).

    Returns
    -------
    Mesh
        New vertices (split at the seams), faces re-indexed in the same order, UVs.
    """
    faces = mesh.faces
    normals, _ = face_normals(mesh.vertices, faces)
    dominant = np.abs(normals).argmax(axis=1)
    positive = normals[np.arange(len(faces)), dominant] >= 0
    direction = 2 * dominant + positive  # 0: -x, 1: +x, 2: -y, 3: +y, 4: -z, 5: +z
    key = faces * 6 + direction[:, None]  # one new vertex per (old vertex, projection)
    unique, new_faces = np.unique(key.ravel(), return_inverse=True)
    new_faces = new_faces.reshape(faces.shape)
    old = unique // 6
    side = unique % 6
    p = mesh.vertices[old]
    # (u axis, u sign, v axis, v sign) per projection
    table = np.array([[1, -1, 2, 1], [1, 1, 2, 1], [0, 1, 2, 1], [0, -1, 2, 1],
                      [0, 1, 1, -1], [0, 1, 1, 1]])
    rows = np.arange(len(old))
    t = table[side]
    u = t[:, 1] * p[rows, t[:, 0]]
    v = t[:, 3] * p[rows, t[:, 2]]
    uvs = np.column_stack([u * scale[0], v * scale[1]]) / float(texel)
    uvs += side[:, None] * np.array([0.1234567, 0.0765433])
    return Mesh(p, new_faces, uvs)


def _weld_rows(rows):
    """(n,) int64 ids, equal for byte-equal rows of a float array (-0.0 folded into 0.0).

    ``rows``, (n, k) float64 and C-contiguous, is the caller's to give up: its -0.0 become 0.0
    in place (copies of the rows were most of the islands' peak)."""
    np.add(rows, 0.0, out=rows)
    if not len(rows):
        return np.zeros(0, np.int64)
    # np.unique(return_inverse=True) of the rows' bytes without its copies of them: the same ids
    _, ids = first_and_inverse(rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).ravel())
    return ids


def same_array(a, b):
    """Whether two arrays (or Nones) are one array, or equal in shape and values."""
    return a is b or (a is not None and b is not None and a.shape == b.shape and np.array_equal(a, b))
