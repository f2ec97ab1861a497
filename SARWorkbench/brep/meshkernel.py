"""FreeCAD meshes to numpy and back, through FreeCAD's own binary mesh format (.bms).

A ``.bms`` file is MeshCore's ``MeshKernel::Write`` dump: a header, the point and facet counts,
the points as float32, each facet as six uint32 (three point indices, then the three neighbour
facets MeshCore keeps for its topology) and the bounding box. Reading one back is a copy, with
no vertex merging and no topology rebuild, which makes it the fastest way to hand FreeCAD a mesh
(a 45 000-facet mesh loads in about 10 ms; a binary STL of it takes 30 times longer, because
FreeCAD merges its points and rebuilds the neighbours).

A resize keeps the faces and vertex order, so the facets and neighbours of the source's dump
stay valid: :class:`MeshTemplate` keeps the source's bytes and swaps in new points only.
The format is the same in FreeCAD 0.20 and 1.0 (MeshCore/MeshKernel.cpp).
"""

import os
import tempfile

import numpy as np

MAGIC = 0xA0B0C0D0
VERSION = 0x00010000
#: magic and version (2 x uint32), then 256 bytes of free text
HEADER_BYTES = 8 + 256
COUNTS_BYTES = 8
POINT_BYTES = 12    # 3 x float32
FACET_BYTES = 24    # 3 point indices + 3 neighbours, uint32
BOUNDS_BYTES = 24   # min x, max x, min y, max y, min z, max z as float32
#: A facet's neighbour index where it has none (MeshCore's FACET_INDEX_MAX as uint32).
NO_NEIGHBOUR = 0xFFFFFFFF


class MeshFormatError(ValueError):
    """Bytes that are not a FreeCAD binary mesh dump."""


def fast_temp_dir():
    """A folder in memory when the system has one (/dev/shm), else the usual temp folder."""
    shm = "/dev/shm"
    if os.path.isdir(shm) and os.access(shm, os.W_OK):
        return shm
    return tempfile.gettempdir()


class MeshTemplate:
    """A FreeCAD mesh's binary dump, to rebuild the mesh with the same facets and new points.

    Parameters
    ----------
    data : bytes
        A ``.bms`` dump, as FreeCAD writes it.
    """

    def __init__(self, data):
        data = bytes(data)
        if len(data) < HEADER_BYTES + COUNTS_BYTES + BOUNDS_BYTES:
            raise MeshFormatError(f"a FreeCAD mesh dump has at least "
                                  f"{HEADER_BYTES + COUNTS_BYTES + BOUNDS_BYTES} bytes, got {len(data)}")
        magic, version = np.frombuffer(data, "<u4", count=2)
        if magic != MAGIC or version != VERSION:
            raise MeshFormatError(f"not a FreeCAD mesh dump (magic {magic:#x}, version {version:#x})")
        self.num_points, self.num_facets = (int(n) for n in np.frombuffer(data, "<u4", count=2,
                                                                            offset=HEADER_BYTES))
        expected = self.bounds_offset + BOUNDS_BYTES
        if len(data) != expected:
            raise MeshFormatError(f"a dump of {self.num_points} points and {self.num_facets} facets "
                                  f"has {expected} bytes, got {len(data)}")
        self.data = data

    @property
    def points_offset(self):
        return HEADER_BYTES + COUNTS_BYTES

    @property
    def facets_offset(self):
        return self.points_offset + POINT_BYTES * self.num_points

    @property
    def bounds_offset(self):
        return self.facets_offset + FACET_BYTES * self.num_facets

    def points(self):
        """(n, 3) float64: the dump's points (float32 in FreeCAD, exactly representable)."""
        return np.frombuffer(self.data, "<f4", count=3 * self.num_points,
                             offset=self.points_offset).reshape(-1, 3).astype(np.float64)

    def faces(self):
        """(m, 3) int64: point indices of each facet."""
        facets = np.frombuffer(self.data, "<u4", count=6 * self.num_facets,
                               offset=self.facets_offset).reshape(-1, 6)
        return facets[:, :3].astype(np.int64)

    def bounds(self):
        """(2, 3) float: the bounding box stored in the dump (min row, max row)."""
        box = np.frombuffer(self.data, "<f4", count=6, offset=self.bounds_offset).astype(np.float64)
        return np.array([box[0::2], box[1::2]])

    def with_points(self, points, bounds=None):
        """The dump with new points (and bounding box), same facets.

        Parameters
        ----------
        points : (n, 3) float
            One row per point of the template, same order.
        bounds : (2, 3) float, optional
            The points' bounding box when the caller knows it (a monotonic map takes the box's
            corners along); computed from the points otherwise.

        Returns
        -------
        bytearray
        """
        points = np.asarray(points, dtype=np.float64)
        if points.shape != (self.num_points, 3):
            raise ValueError(f"points must be ({self.num_points}, 3) like the template, got {points.shape}")
        out = bytearray(self.data)
        target = np.frombuffer(out, "<f4", count=3 * self.num_points, offset=self.points_offset)
        target[:] = points.ravel()
        box = np.frombuffer(out, "<f4", count=6, offset=self.bounds_offset)
        if bounds is not None:
            bounds = np.asarray(bounds, dtype=np.float64)
            box[0::2], box[1::2] = bounds[0], bounds[1]
        elif self.num_points:
            as_float = target.reshape(-1, 3)
            box[0::2] = as_float.min(axis=0)
            box[1::2] = as_float.max(axis=0)
        return out

    @classmethod
    def concatenate(cls, templates):
        """One dump holding the facets of several, one after the other (points and facets
        renumbered, neighbours kept within each); no point is merged, so rows stay in order.

        Parameters
        ----------
        templates : sequence of MeshTemplate

        Returns
        -------
        MeshTemplate
        """
        templates = list(templates)
        if not templates:
            raise ValueError("nothing to concatenate")
        points = np.concatenate([np.frombuffer(t.data, "<f4", count=3 * t.num_points,
                                               offset=t.points_offset) for t in templates])
        facets, start_point, start_facet = [], 0, 0
        for t in templates:
            rows = np.frombuffer(t.data, "<u4", count=6 * t.num_facets,
                                 offset=t.facets_offset).reshape(-1, 6).astype(np.uint64)
            rows = rows.copy()
            rows[:, :3] += start_point
            neighbours = rows[:, 3:]
            has = neighbours != NO_NEIGHBOUR
            neighbours[has] += start_facet
            facets.append(rows.astype("<u4"))
            start_point += t.num_points
            start_facet += t.num_facets
        head = bytearray(templates[0].data[:HEADER_BYTES])
        counts = np.array([start_point, start_facet], dtype="<u4").tobytes()
        bounds = np.zeros(6, dtype="<f4")
        data = bytes(head) + counts + points.astype("<f4").tobytes() + np.concatenate(facets).tobytes() \
            + bounds.tobytes()
        out = cls(data)
        if start_point:
            as_float = points.reshape(-1, 3)
            out.data = bytes(out.with_points(as_float.astype(np.float64)))
        return out

    def mesh_object(self, points, bounds=None):
        """A new ``Mesh.Mesh`` with the template's facets and these points."""
        return load_dump(self.with_points(points, bounds))


def load_dump(data):
    """A ``Mesh.Mesh`` from a binary dump, through a file in memory (FreeCAD reads files only)."""
    import Mesh

    handle, path = tempfile.mkstemp(prefix="sar-", suffix=".bms", dir=fast_temp_dir())
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        return Mesh.Mesh(path)
    finally:
        os.unlink(path)


def dump(mesh_object):
    """The binary dump of a ``Mesh.Mesh``, in its own (local) coordinates.

    Returns
    -------
    MeshTemplate
    """
    handle, path = tempfile.mkstemp(prefix="sar-", suffix=".bms", dir=fast_temp_dir())
    os.close(handle)
    try:
        mesh_object.write(path)
        with open(path, "rb") as stream:
            return MeshTemplate(stream.read())
    finally:
        os.unlink(path)
