"""Helpers of the texture tests (no tests here): box-mapped shapes, UV layouts, measures."""

import functools

import numpy as np

from SARWorkbench.core import Mesh, analyze, face_normals, resize
from SARWorkbench.core.uv import box_uvs, jacobian_error, uv_islands

from . import shapes

#: A triangle keeps its Jacobian when it moved by at most this share of its size (the issue's
#: relative 1e-4).
KEPT = 1e-4


def plain_box(extents=(120.0, 60.0, 40.0), divisions=2):
    """A box whose faces are split into a grid (so slabs cut through triangles' corners)."""
    import trimesh

    box = trimesh.creation.box(extents=extents)
    for _ in range(divisions):
        box = box.subdivide()
    return Mesh(box.vertices, box.faces)


@functools.lru_cache(maxsize=None)
def textured(name, texel=25.0):
    """Box-mapped test shapes, cached per process."""
    if name == "box":
        return box_uvs(plain_box(), texel)
    if name == "rounded_box":
        return box_uvs(shapes.rounded_box(), texel)
    if name == "bench":
        return box_uvs(shapes.bench(), 4 * texel)
    if name == "stepped_bar":
        return box_uvs(shapes.stepped_bar(), texel)
    if name == "knob_box":
        return box_uvs(shapes.box_with_knob(), 4 * texel)
    raise KeyError(name)


def relayout(mesh, seed, mirror=True):
    """The same mesh with every UV island turned, scaled (u and v apart) and moved at random.

    Returns
    -------
    Mesh
        Same vertices and faces; per island uv' = A uv + t with A = rotation * diag(su, sv).
    """
    rng = np.random.default_rng(seed)
    _, islands = uv_islands(mesh)
    k = int(islands.max()) + 1
    angle = rng.uniform(0, 2 * np.pi, k)
    su = rng.uniform(0.3, 3.0, k)
    sv = rng.uniform(0.3, 3.0, k) * (np.where(rng.random(k) < 0.5, -1.0, 1.0) if mirror else 1.0)
    c, s = np.cos(angle), np.sin(angle)
    a = np.stack([np.stack([c * su, -s * sv], axis=1), np.stack([s * su, c * sv], axis=1)], axis=1)
    shift = rng.uniform(-5, 5, (k, 2))
    uvs = np.einsum("nij,nj->ni", a[islands], mesh.uvs) + shift[islands]
    return Mesh(mesh.vertices, mesh.faces, uvs)


def soup(mesh):
    """Every triangle with its own three vertices (as many exported files are)."""
    index = mesh.faces.ravel()
    faces = np.arange(len(index)).reshape(-1, 3)
    return Mesh(mesh.vertices[index], faces, None if mesh.uvs is None else mesh.uvs[index])


def is_continuous(before, after):
    """True when vertices that shared position and UV before share their UV after."""
    welded, _ = uv_islands(before)
    order = np.argsort(welded, kind="stable")
    w = welded[order]
    same = w[1:] == w[:-1]
    uv = after.uvs[order]
    return bool(np.all(uv[1:][same] == uv[:-1][same]))


def kept_share(before, after, mask=None, along_surface=True):
    """Area share of triangles (in mask) whose UV Jacobian was kept to ``KEPT``."""
    error, valid = jacobian_error(before, after, along_surface)
    _, areas = face_normals(before.vertices, before.faces)
    use = valid if mask is None else valid & mask
    total = areas[use].sum()
    if total == 0:
        return 1.0
    return float(areas[use & (error <= KEPT)].sum() / total)


def patterned(mesh, min_span=0.01):
    """(m,) bool: triangles covering at least ``min_span`` of the texture in u or in v."""
    corners = mesh.uvs[mesh.faces]
    span = corners.max(axis=1) - corners.min(axis=1)
    return (span >= min_span).any(axis=1)


def resized(mesh, axis, factor, mode="gradient", anchor="min", an=None, **options):
    """Resize one axis by a factor; the analysis may be passed in (it caches the rates)."""
    an = analyze(mesh, **options) if an is None else an
    size = [None] * 3
    size[axis] = an.extents[axis] * factor
    out = resize(mesh, an, size, anchor=anchor, uv=mode)
    if out.uvs is None:  # uv="off" on a mesh without UV correction keeps the input's
        out = out.replace(uvs=mesh.uvs)
    return out, an
