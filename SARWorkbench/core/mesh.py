"""The triangle mesh the engine works on, and the per-triangle quantities it needs."""

from dataclasses import dataclass

import numpy as np

from . import tol
from .errors import ResizeError


def _read_only(array):
    array.flags.writeable = False
    return array


@dataclass(frozen=True, eq=False)
class Mesh:
    """A triangle mesh in millimetres (or the file's own unit; the engine never converts).

    Parameters
    ----------
    vertices : (n, 3) float
        Points, one per row.
    faces : (m, 3) int
        Vertex indices of each triangle.
    uvs : (n, 2) float or None
        One texture coordinate per vertex (vertices split at UV seams, as trimesh loads them).

    The arrays are copied once and made read-only, so an analysis can cache work against them.
    """

    vertices: np.ndarray
    faces: np.ndarray
    uvs: np.ndarray = None

    def __post_init__(self):
        vertices = np.array(self.vertices, dtype=np.float64)
        if vertices.ndim != 2 or vertices.shape[1] != 3:
            raise ResizeError(f"vertices must be an (n, 3) array, got shape {vertices.shape}")
        if len(vertices) and not np.isfinite(vertices).all():
            row = int(np.flatnonzero(~np.isfinite(vertices).all(axis=1))[0])
            raise ResizeError(f"vertex {row} has a non-finite coordinate {vertices[row].tolist()}")
        faces = np.asarray(self.faces)
        if faces.size == 0:
            faces = faces.reshape(0, 3)
        if faces.ndim != 2 or faces.shape[1] != 3:
            raise ResizeError(f"faces must be an (m, 3) array of vertex indices, got shape {faces.shape}")
        if faces.dtype.kind == "f":
            if not np.all(np.isfinite(faces)) or np.any(faces != np.round(faces)):
                raise ResizeError("faces must hold whole vertex indices")
        elif faces.dtype.kind not in "iu":
            raise ResizeError(f"faces must hold integer vertex indices, got dtype {faces.dtype}")
        faces = faces.astype(np.int64)
        if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
            bad = int(faces.max() if faces.max() >= len(vertices) else faces.min())
            raise ResizeError(f"face index {bad} is out of range for {len(vertices)} vertices")
        uvs = self.uvs
        if uvs is not None:
            uvs = np.array(uvs, dtype=np.float64)
            if uvs.shape != (len(vertices), 2):
                raise ResizeError(
                    f"uvs must be an ({len(vertices)}, 2) array (one per vertex), got shape {uvs.shape}")
            if not np.isfinite(uvs).all():
                row = int(np.flatnonzero(~np.isfinite(uvs).all(axis=1))[0])
                raise ResizeError(f"uv {row} has a non-finite value {uvs[row].tolist()}")
            _read_only(uvs)
        object.__setattr__(self, "vertices", _read_only(vertices))
        object.__setattr__(self, "faces", _read_only(faces))
        object.__setattr__(self, "uvs", uvs)

    @property
    def num_vertices(self):
        return len(self.vertices)

    @property
    def num_faces(self):
        return len(self.faces)

    @property
    def bounds(self):
        """(2, 3) float: minimum and maximum corner of the vertices that faces use."""
        used = referenced_vertices(self)
        if not used.any():
            raise ResizeError("the mesh has no triangles")
        points = self.vertices[used]
        # column by column: numpy reduces an (n, 3) array along its rows several times slower
        return np.array([[points[:, i].min() for i in range(3)], [points[:, i].max() for i in range(3)]])

    @property
    def extents(self):
        """(3,) float: size along x, y and z."""
        lo, hi = self.bounds
        return hi - lo

    def replace(self, vertices=None, uvs=None):
        """A mesh with the same faces and new coordinates (faces are shared, not copied)."""
        new = object.__new__(Mesh)
        vertices = self.vertices if vertices is None else _read_only(np.asarray(vertices, dtype=np.float64))
        object.__setattr__(new, "vertices", vertices)
        object.__setattr__(new, "faces", self.faces)
        object.__setattr__(new, "uvs", self.uvs if uvs is None else _read_only(np.asarray(uvs, dtype=np.float64)))
        return new


def referenced_vertices(mesh):
    """(n,) bool: vertices that at least one face uses."""
    used = np.zeros(mesh.num_vertices, dtype=bool)
    used[mesh.faces.ravel()] = True
    return used


#: Triangles per block of the one pass over them: a block's corner columns and temporaries
#: (some 30 arrays of it) stay in the processor's cache, so each is read from memory once, and
#: no array the size of the mesh is made beyond the results.
BLOCK = 1 << 14


def corner_columns(vertices, faces):
    """Each triangle's corner coordinates, axis by axis.

    Returns
    -------
    list of 3 tuples of 3 (m,) float
        ``columns[i][k]``: coordinate i of corner k of every triangle (contiguous, so the
        normals and the ranges along each axis read them without striding).
    """
    faces = np.asarray(faces)
    out = []
    for i in range(3):
        column = np.ascontiguousarray(vertices[:, i], dtype=np.float64)
        out.append(tuple(column[faces[:, k]] for k in range(3)))
    return out


@dataclass(frozen=True)
class FaceGeometry:
    """What the analysis reads of each triangle, made in one pass (:func:`face_geometry`).

    Attributes
    ----------
    normals : (m, 3) float
        Unit normals, zero for degenerate triangles; column-major, each component contiguous.
    areas : (m,) float
        In the square of the mesh's unit.
    lo, hi : (3, m) float
        Each triangle's lowest and highest corner along x, y, z (rows contiguous).
    flux : (m,) float
        normal . (centroid - origin): a triangle's term of the divergence theorem's volume.
    """

    normals: np.ndarray
    areas: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    flux: np.ndarray


def face_geometry(vertices, faces, origin=(0.0, 0.0, 0.0)):
    """Normals, areas, ranges along each axis and volume terms of every triangle, computed a
    block of :data:`BLOCK` triangles at a time (the same figures as :func:`face_normals` and
    :func:`corner_columns`, bit for bit, at about the cost of the normals alone).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    origin : (3,) float
        Where the volume terms are measured from (near the mesh keeps their sum well scaled).

    Returns
    -------
    FaceGeometry
    """
    faces = np.asarray(faces)
    m = len(faces)
    rows, areas = np.empty((3, m)), np.empty(m)
    lo, hi, flux = np.empty((3, m)), np.empty((3, m)), np.zeros(m)
    for block, columns in _corner_blocks(vertices, faces):
        _normals_into(columns, rows[:, block], areas[block])
        for i, (a, b, c) in enumerate(columns):
            low, high = lo[i, block], hi[i, block]
            np.minimum(a, b, out=low)
            np.minimum(low, c, out=low)
            np.maximum(a, b, out=high)
            np.maximum(high, c, out=high)
            centre = a + b
            centre += c
            centre /= 3.0
            centre -= origin[i]
            centre *= rows[i, block]
            flux[block] += centre
    areas *= 0.5
    return FaceGeometry(rows.T, areas, lo, hi, flux)


def face_normals(vertices, faces, columns=None):
    """Unit normals and areas of triangles.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    columns : optional
        :func:`corner_columns` of the same, when the caller has them; without, the corners are
        gathered a block of :data:`BLOCK` triangles at a time.

    Returns
    -------
    normals : (m, 3) float
        Unit normals; rows of degenerate triangles are zero. Column-major (the transpose of a
        contiguous (3, m) array), so each component is contiguous.
    areas : (m,) float
        Triangle areas in the square of the mesh's unit.
    """
    faces = np.asarray(faces)
    m = len(faces) if columns is None else len(columns[0][0])
    rows, areas = np.empty((3, m)), np.empty(m)
    if columns is not None:
        _normals_into(columns, rows, areas)
    else:
        for block, columns in _corner_blocks(vertices, faces):
            _normals_into(columns, rows[:, block], areas[block])
    areas *= 0.5
    return rows.T, areas


def _corner_blocks(vertices, faces):
    """(slice, corner columns) of each block of :data:`BLOCK` triangles: the columns as
    :func:`corner_columns` gives them, for the block's triangles only."""
    coordinates = [np.ascontiguousarray(vertices[:, i], dtype=np.float64) for i in range(3)]
    for start in range(0, len(faces), BLOCK):
        block = slice(start, min(start + BLOCK, len(faces)))
        corners = faces[block]
        yield block, [tuple(c[corners[:, k]] for k in range(3)) for c in coordinates]


def _normals_into(columns, rows, double_area):
    """Write unit normals into rows (3, t) and twice the areas into double_area (t,), from the
    corner columns of t triangles; degenerate rows become zero."""
    (ax, bx, cx), (ay, by, cy), (az, bz, cz) = columns
    # huge coordinates overflow to inf: those rows become zero like degenerate ones
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        e1x, e1y, e1z = bx - ax, by - ay, bz - az
        e2x, e2y, e2z = cx - ax, cy - ay, cz - az
        nx, ny, nz = rows
        np.multiply(e1y, e2z, out=nx)
        nx -= e1z * e2y
        np.multiply(e1z, e2x, out=ny)
        ny -= e1x * e2z
        np.multiply(e1x, e2y, out=nz)
        nz -= e1y * e2x
        np.multiply(nx, nx, out=double_area)
        double_area += ny * ny
        double_area += nz * nz
        np.sqrt(double_area, out=double_area)
        inverse = np.divide(1.0, double_area)
        nx *= inverse
        ny *= inverse
        nz *= inverse
    # a finite, non-zero length leaves a finite normal; every other row is degenerate
    degenerate = ~(np.isfinite(double_area) & np.isfinite(inverse))
    if degenerate.any():
        rows[:, degenerate] = 0.0


def nondegenerate(areas, extent):
    """(m,) bool: triangles whose area is big enough for a trustworthy normal."""
    scale = max(float(extent), tol.TINY)
    return areas > tol.DEGENERATE_AREA * scale * scale
