"""The parts of a mesh and how they sit against each other.

A part is a connected component after welding vertices that share a position (files split
vertices at UV seams, and triangle soups repeat corners), within one group when the caller
knows groups (OBJ objects and groups, glTF nodes): two objects whose corners coincide stay two
parts. Components of only a few triangles are *dust* (a stray quad, one face of a soup): they
follow the map like the surface they lie on and are no part of their own.

Along one axis the analysis asks of the parts: which are small (they never stretch), which move
rigidly, which rigid parts touch (they move together, so no gap opens between them) and which
touch a part that stretches across the axis (then the stretch must stay out of their range).
"""

from dataclasses import dataclass

import numpy as np

from . import tol
from .components import connected_components, group_range, unique_inverse, weld
from .errors import ResizeError


@dataclass(frozen=True)
class Parts:
    """The parts of a mesh.

    vertex_part : (n,) int64
        Part of each vertex; -1 for vertices no face uses and for dust.
    face_part : (m,) int64
        Part of each triangle (its first corner's); -1 for dust.
    lo, hi : (k, 3) float
        Each part's bounding box.
    num_faces : (k,) int64
        Triangles per part.
    """

    vertex_part: np.ndarray
    face_part: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    num_faces: np.ndarray

    @property
    def count(self):
        return len(self.lo)

    @property
    def extents(self):
        return self.hi - self.lo


def find_parts(points, faces, groups=None):
    """Split a mesh into parts.

    Parameters
    ----------
    points : (n, 3) float
    faces : (m, 3) int
    groups : (n,) int, optional
        A group per vertex (OBJ object or group, glTF node); vertices weld only within a group.

    Returns
    -------
    Parts

    Raises
    ------
    ResizeError
        When there are more than :data:`.tol.MAX_PARTS` parts.
    """
    ids = weld(points, groups)
    # 32-bit corners where they fit: half the memory of the (m, 3) array and of its traffic
    welded = ids.astype(np.int32 if len(ids) < 2**31 else np.int64)[faces]
    component = connected_components(welded, int(ids.max()) + 1 if len(ids) else 0)
    face_component = component[welded[:, 0]]
    sizes = np.bincount(face_component, minlength=int(component.max()) + 1 if len(component) else 0)
    real = sizes >= tol.MIN_PART_TRIANGLES
    # parts numbered 0..k-1 in order of their smallest component label, dust -1 (and so are
    # vertices no face uses: each is a component of no triangles)
    number = np.full(len(sizes), -1, np.int64)
    number[real] = np.arange(int(real.sum()))
    vertex_part = number[component][ids]
    face_part = number[face_component]
    count = int(real.sum())
    if count > tol.MAX_PARTS:
        raise ResizeError(f"the model holds {count} separate parts, more than the {tol.MAX_PARTS} one model may "
                          "have (join them into fewer objects, or resize them in smaller files)")
    member = vertex_part >= 0
    if count == 1:  # one part (a big single mesh): no grouping needed
        used = points[member]
        lo, hi = used.min(axis=0, keepdims=True), used.max(axis=0, keepdims=True)
    else:
        lo, hi = group_range(points[member], vertex_part[member]) if count else (np.empty((0, 3)),) * 2
    return Parts(vertex_part, face_part, lo, hi, sizes[real].astype(np.int64))


def signed_volumes(parts, areas, flux):
    """Each part's signed volume (positive when its normals point out), or 0 where the part is
    too open for the sign to mean anything.

    The divergence theorem over flat triangles: V = 1/3 sum A (n . (c - o)), with c a
    triangle's centroid and o any origin (near the mesh keeps the sum well scaled).

    Parameters
    ----------
    parts : Parts
    areas : (m,) float
    flux : (m,) float
        n . (c - o) per triangle, n its unit normal (zero for degenerate triangles):
        :attr:`.mesh.FaceGeometry.flux`.

    Returns
    -------
    (k,) float
    """
    # dust (part -1) sums into a slot of its own, dropped
    volume = np.bincount(parts.face_part + 1, weights=areas * flux, minlength=parts.count + 1)[1:] / 3.0
    box = np.prod(np.maximum(parts.hi - parts.lo, 0.0), axis=1)
    # an open or inconsistently wound part sums to a small fraction of its box: no orientation
    return np.where(np.abs(volume) >= tol.BOARD_CLOSED * box, volume, 0.0)


def touching_pairs(lo, hi, tolerance):
    """Pairs of boxes that overlap or lie within ``tolerance`` of each other on every axis.

    Sweep along the axis where the fewest boxes overlap: each box meets only the boxes whose
    start on that axis lies within its range there. The candidates are tested a block at a
    time, so memory grows with the pairs found, not with the candidates (5 000 cubes in a
    grid overlap some 10^7 times along any one axis).

    Parameters
    ----------
    lo, hi : (k, 3) float
    tolerance : float

    Returns
    -------
    (p, 2) int64
        Index pairs (a < b), sorted.

    Raises
    ------
    ResizeError
        When the candidates or the pairs pass :data:`.tol.MAX_PART_CANDIDATES` or
        :data:`.tol.MAX_TOUCHING_PAIRS` (a heap of parts all on top of each other).
    """
    k = len(lo)
    if k < 2:
        return np.empty((0, 2), np.int64)
    first = np.arange(k) + 1
    sweeps = []
    for axis in range(3):
        order = np.argsort(lo[:, axis], kind="stable")
        reach = np.searchsorted(lo[order, axis], hi[order, axis] + tolerance, side="right")
        count = np.maximum(reach - first, 0)
        sweeps.append((int(count.sum()), axis, order, count))
    total, axis, order, count = min(sweeps, key=lambda sweep: sweep[0])
    if total > tol.MAX_PART_CANDIDATES:
        raise ResizeError(f"the model's {k} parts overlap each other too much to be told apart ({total:.3g} "
                          f"pairs of overlapping boxes along every axis; at most {tol.MAX_PART_CANDIDATES:.0e} "
                          "are examined)")
    others = [c for c in range(3) if c != axis]
    found, num_found = [], 0
    ends = np.cumsum(count)
    rows = np.searchsorted(ends, np.arange(0, total, tol.PAIR_BLOCK), side="right")
    for start, stop in zip(rows, [*rows[1:], k]):
        a, b = index_runs(first[start:stop], count[start:stop])
        a, b = order[a + start], order[b]
        near = np.ones(len(a), bool)
        for c in others:
            near &= (lo[a, c] <= hi[b, c] + tolerance) & (lo[b, c] <= hi[a, c] + tolerance)
        found.append(np.column_stack([np.minimum(a, b)[near], np.maximum(a, b)[near]]))
        num_found += len(found[-1])
        if num_found > tol.MAX_TOUCHING_PAIRS:
            raise ResizeError(f"the model's {k} parts touch each other too often to be told apart (more than "
                              f"{tol.MAX_TOUCHING_PAIRS:.0e} touching pairs)")
    pairs = np.concatenate(found) if found else np.empty((0, 2), np.int64)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def pairs_both_ways(lo, hi, pairs):
    """Parts' boxes and their touching pairs read both ways round, for rules that judge each
    part against the parts it touches.

    Parameters
    ----------
    lo, hi : (k, 3) float
    pairs : (p, 2) int
        Touching parts (:func:`touching_pairs`).

    Returns
    -------
    lo, hi : (k, 3) float64
    p, q : (2p,) int64
        Each pair twice: p the part judged, q the part it touches.
    """
    lo = np.asarray(lo, dtype=np.float64).reshape(-1, 3)
    hi = np.asarray(hi, dtype=np.float64).reshape(-1, 3)
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    return lo, hi, np.r_[pairs[:, 0], pairs[:, 1]], np.r_[pairs[:, 1], pairs[:, 0]]


def index_runs(first, count):
    """Runs of consecutive indices, one run per row: row r stands for first[r] .. first[r] +
    count[r] - 1.

    Parameters
    ----------
    first, count : (r,) int64

    Returns
    -------
    row, index : (sum(count),) int64
        The row of each index and the index, row after row, ascending within a row.
    """
    row = np.repeat(np.arange(len(count)), count)
    offsets = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    return row, np.repeat(first, count) + offsets


def pairs_within_groups(group):
    """Index pairs (a < b) of the rows that share a group, in the order of np.triu_indices.

    Work and memory grow with the number of such pairs, not with the square of the rows (the
    planes of 20 000 parts were 4e8 pairs of which all but 4e4 were across two parts).

    Parameters
    ----------
    group : (p,) int64
        Sorted.

    Returns
    -------
    a, b : (q,) int64
    """
    end = np.searchsorted(group, group, side="right")
    first = np.arange(len(group)) + 1
    return index_runs(first, end - first)


def group_labels(count, pairs):
    """(count,) int64: connected groups of the graph with the given edges, 0..g-1."""
    if not len(pairs):
        return np.arange(count, dtype=np.int64)
    return connected_components(np.column_stack([pairs[:, 0], pairs[:, 1], pairs[:, 1]]), count)


@dataclass(frozen=True)
class RigidGroups:
    """Parts that move rigidly along one axis, gathered into groups of touching parts.

    part_group : (k,) int64
        Group of each part, -1 for parts that deform with the map.
    lo, hi : (g,) float
        Each group's range along the axis.
    anchored : (g,) bool
        Groups whose range the stretch must stay out of: they hold an end of the extent, or
        they touch a deforming part that lies to one side of the group's centre (an arm beside
        the seat, a leg at the end of a rail), so a stretch between the two would open a gap.
        The others sit on or in a deforming part that spans their centre (a cushion on a seat,
        slats between rails, a knob on a door, a pedestal under a top) and ride along with the
        map at their centre: the part under them moves with them there.
    """

    part_group: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    anchored: np.ndarray

    @property
    def count(self):
        return len(self.lo)


def rigid_groups(parts, rigid, i, extent_lo, extent_hi, pairs, tolerance):
    """Group the rigid parts along axis i and find which of the groups are anchored.

    Parameters
    ----------
    parts : Parts
    rigid : (k,) bool
        Parts that move rigidly along the axis.
    i : int
    extent_lo, extent_hi : float
        The whole mesh's range along the axis.
    pairs : (p, 2) int
        Touching parts (:func:`touching_pairs`).
    tolerance : float
        Lengths this close count as touching.

    Returns
    -------
    RigidGroups
    """
    k = parts.count
    index = np.flatnonzero(rigid)
    part_group = np.full(k, -1, np.int64)
    if not len(index):
        return RigidGroups(part_group, np.empty(0), np.empty(0), np.empty(0, bool))
    both = rigid[pairs[:, 0]] & rigid[pairs[:, 1]] if len(pairs) else np.zeros(0, bool)
    local = np.full(k, -1, np.int64)
    local[index] = np.arange(len(index))
    labels = group_labels(len(index), local[pairs[both]] if both.any() else np.empty((0, 2), np.int64))
    part_group[index] = labels
    g = int(labels.max()) + 1
    lo = np.full(g, np.inf)
    hi = np.full(g, -np.inf)
    np.minimum.at(lo, labels, parts.lo[index, i])
    np.maximum.at(hi, labels, parts.hi[index, i])
    anchored = (lo <= extent_lo + tolerance) | (hi >= extent_hi - tolerance)
    mixed = rigid[pairs[:, 0]] != rigid[pairs[:, 1]] if len(pairs) else np.zeros(0, bool)
    if mixed.any():
        a, b = pairs[mixed, 0], pairs[mixed, 1]
        group_part = np.where(rigid[a], a, b)
        other = np.where(rigid[a], b, a)
        group = part_group[group_part]
        centre = 0.5 * (lo[group] + hi[group])
        spans = (parts.lo[other, i] <= centre + tolerance) & (parts.hi[other, i] >= centre - tolerance)
        np.logical_or.at(anchored, group[~spans], True)
    return RigidGroups(part_group, lo, hi, anchored)


def part_areas(parts, areas, solid):
    """The solid triangles that belong to a part, and each part's area of them.

    Returns
    -------
    member : (m,) bool
    part_area : (k,) float
    """
    member = solid & (parts.face_part >= 0)
    return member, np.bincount(parts.face_part[member], weights=areas[member], minlength=parts.count)


def board_ranges(parts, volumes, part_area, normals, gamma, areas, member, centroid, across, i, extent):
    """Ranges along axis i across the thickness of a board inside a part.

    A panel of a mesh that holds a whole carcass (side boards welded to top and bottom) is no
    part of its own, but it still must keep its thickness: its two faces across the axis protect
    zero-length ranges, so the thickness between them would be a free run. A board is two flat
    faces across the axis in one part, facing away from each other (material between, judged by
    the part's orientation where it is closed), whose footprints overlap, closer than
    ``tol.SMALL_PART`` of the axis and thin against their width.

    Parameters
    ----------
    parts : Parts
    volumes : (k,) float
        :func:`signed_volumes` of the parts.
    part_area : (k,) float
        :func:`part_areas` of the parts.
    normals : (m, 3) float
    gamma : (m,) float
        |normals[:, i]|, which the caller has.
    areas : (m,) float
    member : (m,) bool
        Solid triangles of a part (:func:`part_areas`).
    centroid : callable
        (t,) int triangle indices -> (t,) float their centroids along axis i (asked only for
        the triangles that face the axis).
    across : two pairs of (m,) float
        Each triangle's lowest and highest corner along the two other axes.
    i : int
    extent : float

    Returns
    -------
    (b, 2) float
    """
    index = np.flatnonzero(member & (gamma >= 1.0 - tol.BOARD_FACING))
    if len(index) < 2:
        return np.empty((0, 2))
    x = centroid(index)
    part = parts.face_part[index]
    side = np.sign(normals[index, i]).astype(np.int64)
    # one plane per part, side and position (to a millionth of the extent)
    step = tol.MIN_SLAB * extent
    cell = np.rint((x - x.min()) / step).astype(np.int64)  # < 2^21 cells across the extent
    # (part, side, cell) packed into one integer: a 1-d unique is several times faster than rows
    key = (part * 2 + (side > 0)) << 22 | cell
    keys, plane_of, _ = unique_inverse(key)
    planes = np.column_stack([keys >> 23, np.where((keys >> 22) & 1, 1, -1), keys & ((1 << 22) - 1)])
    count = len(planes)
    area = np.bincount(plane_of, weights=areas[index], minlength=count)
    big = area >= tol.BOARD_FACE * part_area[planes[:, 0]]
    if big.sum() < 2:
        return np.empty((0, 2))
    box = np.full((count, 4), np.inf)
    box[:, 2:] = -np.inf
    for c, (low, high) in enumerate(across):
        np.minimum.at(box[:, c], plane_of, low[index])
        np.maximum.at(box[:, 2 + c], plane_of, high[index])
    position = np.bincount(plane_of, weights=x * areas[index], minlength=count) / np.maximum(area, 1e-300)
    keep = np.flatnonzero(big)
    planes, box, position, area = planes[keep], box[keep], position[keep], area[keep]
    # which way is out in each part: the sign of its volume (closed parts), else unknown
    orientation = np.sign(volumes)[planes[:, 0]]
    # planes come sorted by part (its bits lead the key): pairs within a part only
    a, b = pairs_within_groups(planes[:, 0])
    low = np.where(position[a] <= position[b], a, b)
    high = np.where(position[a] <= position[b], b, a)
    thickness = position[high] - position[low]
    # outward normals point away from the material: -axis on its low face, +axis on its high face
    outward_low = planes[low, 1] * orientation[low]
    outward_high = planes[high, 1] * orientation[high]
    apart = ((outward_low < 0) & (outward_high > 0)) | (orientation[low] == 0)
    overlap = np.ones(len(low))
    for c in range(2):
        overlap *= np.clip(np.minimum(box[low, 2 + c], box[high, 2 + c]) - np.maximum(box[low, c], box[high, c]),
                           0.0, None)
    smaller = np.minimum(area[low], area[high])
    width = np.sqrt(smaller)
    board = (apart & (planes[low, 1] != planes[high, 1]) & (thickness > 0)
             & (thickness <= tol.SMALL_PART * extent) & (overlap >= 0.5 * smaller)
             & (width >= tol.BOARD_ASPECT * thickness))
    low, high = low[board], high[board]
    # a board is two faces with nothing of its part across the axis between them: faces of
    # two slats a gap apart are no board (each board against the planes of its own part)
    part_first = np.searchsorted(planes[:, 0], planes[low, 0], side="left")
    part_end = np.searchsorted(planes[:, 0], planes[low, 0], side="right")
    board, other = index_runs(part_first, part_end - part_first)
    lo_face, hi_face = low[board], high[board]
    between = (position[other] > position[lo_face]) & (position[other] < position[hi_face])
    for c in range(2):
        between &= (np.minimum(box[other, 2 + c], np.minimum(box[lo_face, 2 + c], box[hi_face, 2 + c]))
                    > np.maximum(box[other, c], np.maximum(box[lo_face, c], box[hi_face, c])))
    alone = np.bincount(board[between], minlength=len(low)) == 0
    return np.column_stack([position[low][alone], position[high][alone]])


