"""Binary STL read and written with numpy: 50-byte records (a normal, three corners, an attribute),
no Python loop over triangles and no trimesh import.

An ASCII STL, or a file whose size is not that of the triangle count it states, goes to the
general reader (trimesh), which says what is wrong with it.
"""

import numpy as np

#: One triangle of a binary STL (little-endian, as the format fixes).
RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])

HEADER_BYTES = 80

#: Triangles read, or converted and written, per step: bounds the memory a step adds (about 150
#: bytes a triangle in flight, some 40 MB) whatever the model's size.
CHUNK_TRIANGLES = 1 << 18


def binary_triangle_count(path, size):
    """The triangle count of a binary STL, or None when the file is not one.

    A binary STL is exactly 84 + 50 n bytes for the n its header states; an ASCII file (which
    starts with "solid") practically never matches that, and a binary one whose header happens
    to start with "solid" still does.
    """
    if size < HEADER_BYTES + 4:
        return None
    with open(path, "rb") as stream:
        stream.seek(HEADER_BYTES)
        count = int(np.frombuffer(stream.read(4), "<u4")[0])
    return count if size == HEADER_BYTES + 4 + RECORD.itemsize * count else None


def binary_count_problem(path, size):
    """What is wrong with a binary-looking STL whose size does not match its triangle count, or
    None when the file may be ASCII (it starts with "solid") or is too short to tell."""
    if size < HEADER_BYTES + 4:
        return None
    with open(path, "rb") as stream:
        head = stream.read(HEADER_BYTES + 4)
    if head.lstrip()[:5].lower() == b"solid":
        return None
    count = int(np.frombuffer(head[HEADER_BYTES:], "<u4")[0])
    room, over = divmod(size - HEADER_BYTES - 4, RECORD.itemsize)
    return (f"its header says it holds {count} triangles, and its {size} bytes hold {room}"
            + (f" and {over} bytes more" if over else "") + " (a binary STL is 84 bytes and 50 a triangle)")


def read_binary_stl(path, count):
    """The triangles of a binary STL, corners welded.

    Parameters
    ----------
    path : Path
    count : int
        From :func:`binary_triangle_count`.

    Returns
    -------
    vertices : (n, 3) float64
        One per distinct position (an STL repeats every corner; the engine welds them anyway,
        and a sixth of the memory is what lets a 20M-triangle file resize on one machine).
    faces : (count, 3) int64
        In the file's order, corners in the file's order.
    """
    corners = np.empty((3 * count, 3), np.float32)
    with open(path, "rb") as stream:
        stream.seek(HEADER_BYTES + 4)
        for start in range(0, count, CHUNK_TRIANGLES):  # the records a piece at a time
            block = np.fromfile(stream, dtype=RECORD, count=min(CHUNK_TRIANGLES, count - start))
            corners[3 * start: 3 * (start + len(block))] = block["corners"].reshape(-1, 3)
            if len(block) < min(CHUNK_TRIANGLES, count - start):
                raise OSError(f"{path.name} became shorter while it was read")
    corners += np.float32(0.0)  # -0.0 becomes 0.0: one position, one weld
    ids, first = weld_float32(corners)
    return corners[first].astype(np.float64), ids.reshape(-1, 3)


def weld_float32(points):
    """Equal 32-bit positions found by one sort of a 64-bit key of their bits (as
    :func:`SARWorkbench.core.components.weld` does for 64-bit ones, on a third of the bytes).

    Parameters
    ----------
    points : (k, 3) float32, C-contiguous, no -0.0

    Returns
    -------
    ids : (k,) int64
        Equal ids for equal positions, numbered 0..n-1 in the order of their first point.
    first : (n,) int64
        The first point of each id (increasing).
    """
    bits = points.view(np.uint32)
    key = bits[:, 0].astype(np.uint64) << np.uint64(32)
    key |= bits[:, 1]
    low = bits[:, 2].astype(np.uint64)
    low *= np.uint64(0x9E3779B97F4A7C15)  # spreads the third over all 64 bits
    key ^= low
    del low
    # components.unique_inverse, with each temporary let go as soon as it is used: a 20M-triangle
    # file has 60M corners, and every 8 bytes a corner is 480 MB
    order = np.argsort(key)
    ordered = key[order]
    del key
    starts = np.empty(len(ordered), bool)
    starts[:1] = True
    np.not_equal(ordered[1:], ordered[:-1], out=starts[1:])
    del ordered
    first = np.minimum.reduceat(order, np.flatnonzero(starts))  # each position's first corner
    rank = np.cumsum(starts, dtype=np.int64)
    del starts
    rank -= 1
    ids = np.empty(len(rank), np.int64)
    ids[order] = rank
    del order, rank
    # vertices numbered in the order the file first names them, as the engine's weld keeps a
    # mesh's order: triangles near in the file read vertices near in memory
    appearance = np.argsort(first)
    number = np.empty_like(appearance)
    number[appearance] = np.arange(len(appearance))
    ids = number[ids]
    first = first[appearance]
    del appearance, number
    for start in range(0, len(ids), VERIFY_CHUNK):  # two positions met on one key: rows, exactly
        rows = slice(start, start + VERIFY_CHUNK)
        if not np.array_equal(bits[first[ids[rows]]], bits[rows]):
            _, first, ids = np.unique(bits.view(np.dtype((np.void, 12))).ravel(), return_index=True,
                                      return_inverse=True)
            return ids.ravel().astype(np.int64, copy=False), first
    return ids, first


#: Corners compared with their key's first corner at a time.
VERIFY_CHUNK = 1 << 20


def binary_stl_writer(vertices, faces, header):
    """A function that writes a binary STL of the triangles to a stream, a chunk at a time.

    Parameters
    ----------
    vertices : (n, 3) float
        In the file's unit and frame already.
    faces : (m, 3) int
    header : str
        Up to 80 ASCII characters; never starting with "solid" (readers would take the file
        for ASCII).
    """
    text = header.encode("ascii", "replace")[:HEADER_BYTES]
    if text.lower().startswith(b"solid"):
        text = b"binary " + text
    head = text.ljust(HEADER_BYTES, b" ")[:HEADER_BYTES] + np.array([len(faces)], "<u4").tobytes()

    def write(stream):
        stream.write(head)
        for start in range(0, len(faces), CHUNK_TRIANGLES):
            stream.write(stl_records(vertices, faces[start: start + CHUNK_TRIANGLES]))

    return write


def stl_records(vertices, faces):
    """(m,) :data:`RECORD`: the triangles with their unit normals (zero where degenerate), in
    32-bit floats (sizes that 32-bit floats cannot hold are refused before a write)."""
    faces = np.asarray(faces)
    records = np.zeros(len(faces), RECORD)
    corners = records["corners"]
    with np.errstate(all="ignore"):
        corners[...] = np.asarray(vertices).astype(np.float32)[faces]
        # the normal of the corners as written, worked out in 64 bits: column by column
        a, b, c = (corners[:, k].astype(np.float64) for k in range(3))
        b -= a
        c -= a
        normal = records["normal"]
        x = b[:, 1] * c[:, 2] - b[:, 2] * c[:, 1]
        y = b[:, 2] * c[:, 0] - b[:, 0] * c[:, 2]
        z = b[:, 0] * c[:, 1] - b[:, 1] * c[:, 0]
        length = np.sqrt(x * x + y * y + z * z)
        good = np.isfinite(length) & (length > 0)
        length[~good] = np.inf  # zero normals for degenerate triangles
        normal[:, 0], normal[:, 1], normal[:, 2] = x / length, y / length, z / length
    return records
