"""Wavefront OBJ read with numpy, and written with indices that are right for any mix of parts.

Reading (:func:`read_obj`) gives what trimesh's reader gives, number for number, for the files it
understands (its parts, one per material, named and ordered as trimesh makes them), and None for
the rest, which go to trimesh. The materials (the MTL file and its images) are not read here: the
loader reads them with trimesh's own MTL parser (:func:`SARWorkbench.io.reading.load`).

trimesh's scene export numbers ``vt`` lines with the ``v`` counter, so once an untextured part
comes before a textured one the faces point past the written ``vt`` lines or at another part's;
it also drops the material of untextured parts. Here every part is an ``o`` object with its own
``usemtl``, positions and texture coordinates are counted separately, and the materials and
their images come from trimesh's MTL export.
"""

import warnings
from dataclasses import dataclass

import numpy as np

from ..core.components import first_and_inverse

#: Significant digits of coordinates: below a nanometre on a 10 m model in mm.
DIGITS = 12


def obj_writer(parts, mtl_name=None, header="SARWorkbench"):
    """The OBJ file as a function that writes it, and the files it refers to.

    Parameters
    ----------
    parts : list of dict
        Each with ``name`` (str), ``vertices`` ((n, 3) float), ``faces`` ((m, 3) int), ``uv``
        ((n, 2) float or None) and ``material`` (a trimesh material or None).
    mtl_name : str or None
        The MTL file's name (written beside the OBJ); None writes no materials.
    header : str
        The first comment line.

    Returns
    -------
    write : callable
        ``write(stream)`` writes the OBJ's bytes to a binary stream, :data:`ROWS` lines at a
        time (the text of a large model is never held whole).
    extras : dict of str to bytes
        The MTL file and the texture images it names, by file name.
    """
    materials, mtl_chunks, extras = {}, [], {}
    names = []
    for part in parts:  # the materials first: the MTL is written before the OBJ
        material = part.get("material") if mtl_name else None
        names.append(None if material is None else _material_name(material, materials, mtl_chunks, extras))
    if mtl_chunks:
        extras[mtl_name] = ("\n".join(mtl_chunks) + "\n").encode()

    def write(stream):
        stream.write(f"# {header}\n".encode())
        if mtl_name:
            stream.write(f"mtllib {mtl_name}\n".encode())
        v_count = vt_count = 0
        for part, material_name in zip(parts, names):
            vertices = np.asarray(part["vertices"], dtype=np.float64)
            faces = np.asarray(part["faces"], dtype=np.int64)
            uv = part.get("uv")
            stream.write(f"o {_clean_name(part['name'])}\n".encode())
            if material_name is not None:
                stream.write(f"usemtl {material_name}\n".encode())
            _write_rows(stream, "v" + f" %.{DIGITS}g" * 3, vertices)
            if uv is not None:
                _write_rows(stream, "vt" + f" %.{DIGITS}g" * 2, np.asarray(uv, dtype=np.float64))
                # corner by corner: position/texture index
                _write_rows(stream, "f" + " %d/%d" * 3, faces, lambda f: np.stack(
                    [f + 1 + v_count, f + 1 + vt_count], axis=2))
                vt_count += len(uv)
            else:
                _write_rows(stream, "f %d %d %d", faces, lambda f: f + 1 + v_count)
            v_count += len(vertices)

    return write, extras


#: The colour of a part that has no material (RGBA, 0-255): a light grey.
DEFAULT_COLOUR = (200, 200, 200, 255)


class PlainColour:
    """An MTL material of one diffuse colour, written as trimesh's ``SimpleMaterial`` writes one
    made with only a name and a diffuse colour (ambient and specular 0.4, Ns 1): the material a
    part without one gets, for a one-part mesh written without a trimesh scene."""

    def __init__(self, name, diffuse=DEFAULT_COLOUR):
        self.name, self.diffuse = name, tuple(int(c) for c in diffuse)

    def to_obj(self, name=None):
        """``({mtl file name: bytes}, material name)``, as ``SimpleMaterial.to_obj`` returns."""
        name = name or self.name
        kd = [c / 255.0 for c in self.diffuse[:3]]
        mtl = [f"newmtl {name}", "Ka {:0.8f} {:0.8f} {:0.8f}".format(0.4, 0.4, 0.4),
               "Kd {:0.8f} {:0.8f} {:0.8f}".format(*kd), "Ks {:0.8f} {:0.8f} {:0.8f}".format(0.4, 0.4, 0.4),
               f"Ns {1.0:0.8f}"]
        return {f"{name}.mtl": "\n".join(mtl).encode("utf-8")}, name


def obj_text(parts, mtl_name=None, header="SARWorkbench"):
    """The OBJ text and the files it refers to, as :func:`obj_writer` writes them."""
    import io

    write, extras = obj_writer(parts, mtl_name, header)
    stream = io.BytesIO()
    write(stream)
    return stream.getvalue().decode(), extras


#: Lines formatted at a time: the Python numbers of one block are a few megabytes.
ROWS = 1 << 16


def _write_rows(stream, line, array, transform=None):
    """One printf pattern per row of array, a block of rows at a time (``transform`` turns a
    block into the numbers the pattern takes)."""
    for start in range(0, len(array), ROWS):
        block = array[start: start + ROWS]
        stream.write((_format(line, block if transform is None else transform(block)) + "\n").encode())


def _format(line, array):
    """Lines of one printf pattern, one per row of array (one % over the whole array: the
    formatting loop runs in C, three times faster than a Python loop over rows)."""
    if not len(array):
        return ""
    return ((line + "\n") * len(array) % tuple(array.ravel().tolist()))[:-1]


def _clean_name(name):
    # an OBJ name runs to the end of its line
    text = " ".join(str(name).split())
    return text or "part"


def _material_name(material, materials, mtl_chunks, extras):
    """The MTL name of a material, adding its MTL block and images the first time it is seen."""
    simple = material.to_simple() if hasattr(material, "to_simple") else material
    key = id(material)
    if key in materials:
        return materials[key]
    taken = set(materials.values())
    base = _clean_name(getattr(simple, "name", None) or "material").replace(" ", "_")
    name, k = base, 1
    while name in taken:
        name, k = f"{base}_{k}", k + 1
    data, written_name = simple.to_obj(name=name)
    for file_name, blob in data.items():
        if file_name.lower().endswith(".mtl"):
            mtl_chunks.append(blob.decode() if isinstance(blob, bytes) else str(blob))
        elif file_name not in extras:
            extras[file_name] = blob
    materials[key] = written_name
    return written_name


# ------------------------------------------------------------------ reading

#: Lines, and bytes of them, read per step (a longer line is a step of its own): a step's copies
#: are some ten megabytes whatever the model's size.
READ_LINES = 1 << 16
STEP_BYTES = 1 << 21

#: Line kinds, from their first bytes (exactly as trimesh's reader tells them apart).
(UNKNOWN, BLANK, COMMENT, VERTEX, TEXTURE, NORMAL, FACE, OBJECT, GROUP, SMOOTH, POLYLINE,
 USE_MATERIAL, MATERIAL_LIBRARY) = range(13)
_PREFIXES = ((b"v ", VERTEX), (b"vt ", TEXTURE), (b"vn ", NORMAL), (b"f ", FACE), (b"o ", OBJECT),
             (b"g ", GROUP), (b"s ", SMOOTH), (b"l ", POLYLINE), (b"#", COMMENT),
             (b"usemtl ", USE_MATERIAL), (b"mtllib ", MATERIAL_LIBRARY), (b"mtllib\t", MATERIAL_LIBRARY))

#: Control bytes besides tab, newline and carriage return: Python's str.split() takes some of
#: them for spaces where numpy does not, so such a file is left to trimesh. Found by deleting
#: them (bytes.translate, a copy made before any array of the reader's: three times faster than
#: a regular expression's search).
_CONTROL = bytes(range(0x00, 0x09)) + b"\x0b\x0c" + bytes(range(0x0e, 0x20)) + b"\x7f"

SPACE, TAB, SLASH = 32, 9, 47


@dataclass
class ObjPart:
    """The faces of one material, read as trimesh reads them (one part of its scene).

    material : str or None
        The ``usemtl`` name its faces come after (None: faces before any ``usemtl``).
    vertices : (n, 3) float64
        In the order trimesh gives them: the ``v`` rows its faces reference, split where
        corners name them with different ``vt``/``vn`` rows.
    faces : (m, 3) int64
        Into ``vertices``, triangulated as trimesh triangulates polygons.
    uvs : (n, 2) float64 or None
    normals : (n, 3) float64 or None
        The ``vn`` rows the vertices' corners name (trimesh keeps them as vertex normals).
    """

    material: object
    vertices: np.ndarray
    faces: np.ndarray
    uvs: object = None
    normals: object = None


@dataclass
class ObjModel:
    """An OBJ read as trimesh reads it.

    parts : list of ObjPart
        One per material its faces use, in trimesh's order: the material first used last first.
    name : str or None
        The first ``o`` name when it comes before any face, group, smoothing or ``usemtl`` line,
        else None: trimesh names parts after it (or after the file) unless it names them after
        their materials.
    material_library : str or None
        The file name of the first ``mtllib`` line (the one trimesh reads).
    """

    parts: list
    name: object = None
    material_library: object = None


def read_obj(data):
    """The parts of an OBJ, as trimesh's reader gives them, or None.

    Only files whose every line this reader understands are read here: ``v`` (three to five
    numbers; more carry colours), ``vt``, ``vn``, ``f`` in any corner form (``a``, ``a/b``,
    ``a//c``, ``a/b/c``; polygons of any size), ``o``, ``g``, ``s``, ``l``, ``usemtl``,
    ``mtllib``, comments and blank lines, LF or CRLF. Anything else (other statements, a number
    that does not parse, an index out of range, mixed corner forms in the lines of one part of
    as many numbers, line continuations, text that is not UTF-8, ``usemtl `` or ``mtllib``
    elsewhere than at a line's start) returns None: the general reader (trimesh) reads it, or
    says what is wrong, as it always has. Zero indices are refused before this is called. The
    materials themselves (the MTL file, its images) are not read here.

    What trimesh does, this does: one part per material (``usemtl`` name), however its faces
    are spread through the file, each part's vertices the ``v`` rows its own faces reference;
    texture (normal) indices kept, part by part, only when every corner has one; a face of
    fewer than three corners skipped; a negative index counting back from the end of the
    file's ``v`` (``vt``, ``vn``) rows, not from the face's own line (what the OBJ format says).

    Parameters
    ----------
    data : bytes
        The whole file.

    Returns
    -------
    ObjModel or None
    """
    if not data or len(data.translate(None, _CONTROL)) != len(data):
        return None  # bytes its text split reads apart
    if b"\\\n" in data or b"\\\r\n" in data or data.count(b"\r") != data.count(b"\r\n"):
        return None  # line continuations or lone carriage returns
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy 1.x warns where 2.x raises on text that does not parse
            return _read(data)
    except (_NotRead, ValueError, DeprecationWarning):
        return None


class IndexOutOfRange(Exception):
    """A face names a vertex (texture coordinate, normal) the file does not hold.

    Attributes
    ----------
    value : int
        The index as the file writes it (from 1, or negative from the end).
    what : str
        "vertex", "texture coordinate" or "normal".
    num_rows : int
        How many of those the file holds.
    """

    def __init__(self, value, what=None, num_rows=None):
        super().__init__(f"index {value} names no {what or 'row'} of the file")
        self.value, self.what, self.num_rows = value, what, num_rows


class _NotRead(Exception):
    """The OBJ needs the general reader."""


def _require(condition):
    if not condition:
        raise _NotRead


def _read(data):
    text = np.frombuffer(data, np.uint8)
    starts, stops = _lines(text)
    kinds = _kinds(text, starts, stops)
    _require(not np.any(kinds == UNKNOWN))
    if not data.isascii():
        _require_utf8(data, starts, stops, text)
    # trimesh splits parts at "usemtl " wherever it stands and reads the first "mtllib" wherever
    # it stands: each must start a line of its own
    _require(data.count(b"usemtl ") == np.count_nonzero(kinds == USE_MATERIAL))
    _require(data.count(b"mtllib") == np.count_nonzero(kinds == MATERIAL_LIBRARY))
    vertices = _numbers(data, text, starts, stops, kinds, VERTEX, 2)
    _require(vertices is not None and 3 <= vertices.shape[1] < 6)  # six or more: colours
    vertices = vertices[:, :3]
    uv_rows = _numbers(data, text, starts, stops, kinds, TEXTURE, 3)
    _require(uv_rows is None or uv_rows.shape[1] >= 2)
    uv_rows = None if uv_rows is None else uv_rows[:, :2]
    normal_rows = _numbers(data, text, starts, stops, kinds, NORMAL, 3)
    _require(normal_rows is None or normal_rows.shape[1] == 3)
    name = _first_object_name(data, starts, stops, kinds)
    library = _first_words(data, starts, stops, kinds, MATERIAL_LIBRARY, len(b"mtllib"))
    face_lines = np.flatnonzero(kinds == FACE)
    _require(len(face_lines))
    material_of_line, materials = _face_materials(data, starts, stops, kinds, face_lines)
    face_starts, face_stops = starts[face_lines], stops[face_lines]
    del starts, stops, kinds, face_lines  # the peak is in reading the faces: only theirs kept
    parts = []
    for k in reversed(range(len(materials))):  # trimesh makes the part of the last material first
        if len(materials) == 1:
            part_starts, part_stops = face_starts, face_stops
        else:
            lines = material_of_line == k
            part_starts, part_stops = face_starts[lines], face_stops[lines]
        parts.append(ObjPart(materials[k], *_part(text, part_starts, part_stops, vertices, uv_rows, normal_rows)))
    return ObjModel(parts, name, library)


def _face_materials(data, starts, stops, kinds, face_lines):
    """The material of each face line: the ``usemtl`` name last before it.

    Returns
    -------
    material_of_line : (faces,) int
        Index into ``materials`` of each face line.
    materials : list of str or None
        The materials the faces use, in the order their faces first come (None for faces
        before any ``usemtl``); as trimesh groups faces into parts.
    """
    use_lines = np.flatnonzero(kinds == USE_MATERIAL)
    names = [data[starts[line] + len(b"usemtl "): stops[line]].decode("utf-8").strip() for line in use_lines]
    _require(all(names))
    # each usemtl line's material, as a number (0: none, before the first usemtl)
    numbers = {}
    number_of_use = np.array([0] + [numbers.setdefault(n, len(numbers) + 1) for n in names], dtype=np.int64)
    number_of_line = number_of_use[np.searchsorted(use_lines, face_lines)]
    used, first, material_of_line = np.unique(number_of_line, return_index=True, return_inverse=True)
    order = np.argsort(first)  # in the order the faces first use them
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    by_number = [None, *numbers]
    return rank[material_of_line.reshape(-1)], [by_number[used[k]] for k in order]


def _part(text, starts, stops, vertices, uv_rows, normal_rows):
    """The vertices, faces, UVs and normals of one part from its face lines, as trimesh
    makes them of the file's ``v``, ``vt`` and ``vn`` rows."""
    corners, corner_counts, as_array = _faces(text, starts, stops)
    # each index a corner carries must name a row of its kind (trimesh fails, or drops the UVs)
    references = [(rows, index) for rows, index in zip((vertices, uv_rows, normal_rows), corners)
                  if index is not None]
    for rows, index in references:
        _require(rows is not None)
        _require(rows is vertices or (int(index.max()) < len(rows) and int(index.min()) >= -len(rows)))
    # a texture or normal index out of range: trimesh drops the UVs (normals); a vertex index
    # out of range is no model (trimesh fails, in numpy's words)
    index = corners[0]
    if int(index.max()) >= len(vertices):
        raise IndexOutOfRange(int(index.max()) + 1, "vertex", len(vertices))
    if int(index.min()) < -len(vertices):
        raise IndexOutOfRange(int(index.min()), "vertex", len(vertices))
    if len(references) == 1:
        vertex_of_corner, masks = _referenced_rows(corners[0], len(vertices))
    else:
        vertex_of_corner, masks = unmerge_corners([index for _, index in references])
    masks_v = masks[0]
    carried = [index is not None for index in corners[1:]]
    del corners, references
    faces = triangulate(vertex_of_corner, corner_counts, as_array)
    del vertex_of_corner
    masks = iter(masks[1:])
    uvs, normals = (rows[next(masks)] if has else None for rows, has in zip((uv_rows, normal_rows), carried))
    return vertices[masks_v], faces, uvs, normals


def _referenced_rows(index, num_rows):
    """The rows a part's corners name, in file order, and each corner's place among them.

    Work grows with the part's corners, not with the file's rows (20 000 parts each marking
    the whole file's vertices took minutes).

    Parameters
    ----------
    index : (c,) int
        Row of each corner (negative counts from the end).
    num_rows : int

    Returns
    -------
    vertex_of_corner : (c,) int64
    masks : list of one (k,) int64
        The rows, ascending.
    """
    index = np.where(index < 0, index + num_rows, index) if int(index.min()) < 0 else index
    first, last = int(index.min()), int(index.max())
    if last - first >= 4 * len(index):  # a few corners scattered over many rows
        rows, vertex_of_corner = np.unique(index, return_inverse=True)
        return vertex_of_corner.reshape(-1).astype(np.int64), [rows]
    used = np.zeros(last - first + 1, dtype=bool)
    used[index - first] = True
    new_index = np.zeros(len(used), dtype=np.int64)
    new_index[used] = np.arange(np.count_nonzero(used))
    return new_index[index - first], [np.flatnonzero(used) + first]


#: Bytes searched for newlines at a time.
READ_BYTES = 1 << 24


def _lines(text):
    """(starts, stops) of each line's bytes, its newline and any carriage return before it left out."""
    newlines = np.concatenate([np.flatnonzero(text[first: first + READ_BYTES] == 10) + first
                               for first in range(0, len(text), READ_BYTES)])
    ends_with_newline = bool(len(newlines)) and newlines[-1] == len(text) - 1  # no line after it
    starts = np.empty(len(newlines) + (not ends_with_newline), dtype=np.int64)
    starts[0] = 0
    starts[1:] = newlines[: len(starts) - 1] + 1
    stops = newlines if ends_with_newline else np.append(newlines, len(text))
    del newlines
    before = stops - 1
    np.maximum(before, 0, out=before)
    carriage_return = text[before] == 13
    del before
    carriage_return &= stops > starts
    stops -= carriage_return
    return starts, stops


def _byte(text, starts, stops, k):
    """(lines,) uint8: each line's k-th byte, 0 where the line is shorter."""
    return np.where(stops - starts > k, text[np.minimum(starts + k, len(text) - 1)], 0)


def _kinds(text, starts, stops):
    """(lines,) int: the kind of each line (UNKNOWN for any trimesh would read otherwise)."""
    first = [_byte(text, starts, stops, k) for k in range(3)]
    kinds = np.full(len(starts), UNKNOWN, dtype=np.int8)
    kinds[stops == starts] = BLANK
    for prefix, kind in _PREFIXES:
        match = np.ones(len(starts), dtype=bool)
        for k, byte in enumerate(prefix[:3]):
            match &= first[k] == byte
        if len(prefix) > 3:  # the bytes after the third, of the few lines that start alike
            lines = np.flatnonzero(match)
            for k in range(3, len(prefix)):
                match[lines] &= _byte(text, starts[lines], stops[lines], k) == prefix[k]
        kinds[match] = kind
    return kinds


def _require_utf8(data, starts, stops, text):
    """Refuse text that is not UTF-8 (trimesh would guess its encoding): each line holding a
    byte above 127 decodes on its own, and a sequence never spans a newline."""
    lines = np.unique(np.searchsorted(starts, np.flatnonzero(text > 127), side="right") - 1)
    for line in lines:
        try:
            data[starts[line]: stops[line]].decode("utf-8")
        except UnicodeDecodeError:
            raise _NotRead from None
    _require(not data.startswith(b"\xef\xbb\xbf"))


def _gathered(text, starts, stops, prefix):
    """The words of lines [starts, stops) after their first ``prefix`` bytes, spaces between.

    Returns
    -------
    words : (bytes,) uint8
        A copy: lines one after another, line ends and prefixes turned to spaces.
    line_offsets : (lines,) int64
        Where each line's part begins in ``words``.
    """
    first, last = int(starts[0]), int(stops[-1])
    if len(starts) == 1 or np.all(starts[1:] - stops[:-1] <= 2):
        # consecutive lines (only line ends between, or a blank line): one slice, no index arrays
        words = text[first:last].copy()
        line_offsets = starts - first
        for k in range(prefix):
            words[line_offsets + k] = SPACE
        words[(words == 10) | (words == 13)] = SPACE
        return words, line_offsets
    lengths = stops - starts - prefix + 1
    ends = np.cumsum(lengths)
    index = np.arange(ends[-1]) - np.repeat(ends - lengths - starts - prefix, lengths)
    words = text[np.minimum(index, len(text) - 1)]
    words[ends - 1] = SPACE
    return words, ends - lengths


def _steps(lengths):
    """(first, last) ranges of lines, each at most READ_LINES lines and STEP_BYTES bytes (or one
    line), covering ``lengths`` ((lines,) int, bytes of each line) in order."""
    total = np.cumsum(lengths + 1)
    first = 0
    while first < len(lengths):
        before = int(total[first - 1]) if first else 0
        last = min(first + READ_LINES, int(np.searchsorted(total, before + STEP_BYTES, side="right")))
        last = max(last, first + 1)
        yield first, last
        first = last


def _numbers(data, text, starts, stops, kinds, kind, prefix):
    """(rows, columns) float64 of the lines of one kind, or None when there are none.

    The columns are those of the first such line (as trimesh counts them); each step's lines
    must hold exactly as many numbers, every word a number.
    """
    chosen = np.flatnonzero(kinds == kind)
    if not len(chosen):
        return None
    columns = len(data[starts[chosen[0]] + prefix: stops[chosen[0]]].split())
    _require(columns > 0)
    rows = np.empty((len(chosen), columns))
    for first, last in _steps(stops[chosen] - starts[chosen]):
        lines = chosen[first: last]
        block = _gathered(text, starts[lines], stops[lines], prefix)[0].tobytes()
        _require(b"+e" not in block and b"-e" not in block)  # trimesh rewrites those first
        values = np.fromstring(block, sep=" ")
        _require(len(values) == len(lines) * columns)
        rows[first: first + len(lines)] = values.reshape(-1, columns)
    return rows


def _first_object_name(data, starts, stops, kinds):
    """The ``o`` name trimesh gives the parts: the first object, face, group, smoothing or
    ``usemtl`` line's when it is an object line, else None (parts are named after the file)."""
    directives = np.flatnonzero(np.isin(kinds, (OBJECT, FACE, GROUP, SMOOTH, USE_MATERIAL)))
    if not len(directives) or kinds[directives[0]] != OBJECT:
        return None
    name = _first_words(data, starts, stops, kinds[: directives[0] + 1], OBJECT, len(b"o"))
    _require(name)
    return name


def _first_words(data, starts, stops, kinds, kind, prefix):
    """The text after the first ``prefix`` bytes of the first line of a kind, stripped as
    Python strips it, or None when there is none."""
    lines = np.flatnonzero(kinds == kind)
    if not len(lines):
        return None
    return data[starts[lines[0]] + prefix: stops[lines[0]]].decode("utf-8").strip()


def _faces(text, starts, stops):
    """Corner indices of the face lines, as trimesh counts them (positive ones from 0,
    negative ones kept), and the corners of each face.

    A corner is ``a``, ``a/b``, ``a//c`` or ``a/b/c``. trimesh keeps the texture (normal)
    indices only when every corner has one. When every face line has as many numbers it reads
    them as one array in the first line's form: with mixed forms that misreads the file, so
    such a file is left to it.

    Returns
    -------
    corners : tuple of 3 (c,) int32 or None
        Vertex, texture and normal index of each corner in file order (None for what not
        every corner carries).
    corner_counts : (faces,) int32
    as_array : bool
        Whether every face line has as many numbers (trimesh then triangulates otherwise).
    """
    _require(len(starts))
    indices, counts = ([], [], []), []
    fewest_numbers, most_numbers = np.inf, 0  # in a face line
    all_texture = all_normal = True
    any_texture = any_normal = False
    for first, last in _steps(stops - starts):
        block, line_offsets = _gathered(text, starts[first: last], stops[first: last], 2)
        blank = (block == SPACE) | (block == TAB)
        word_starts = np.flatnonzero(~blank & np.concatenate([[True], blank[:-1]]))
        del blank
        slashes = np.flatnonzero(block == SLASH)
        doubles = slashes[:-1][np.diff(slashes) == 1]
        bounds = np.concatenate([word_starts, [len(block)]])
        slash_counts = np.diff(np.searchsorted(slashes, bounds))
        double_counts = np.diff(np.searchsorted(doubles, bounds))
        _require(len(word_starts) and slash_counts.max() <= 2 and double_counts.max() <= 1)
        _require(not np.any((slash_counts < 2) & (double_counts > 0)))
        line_corners = np.diff(np.searchsorted(word_starts, np.concatenate([line_offsets, [len(block)]])))
        has_texture = (slash_counts >= 1) & (double_counts == 0)
        has_normal = slash_counts == 2
        widths = 1 + has_texture + has_normal  # numbers in each corner
        block[slashes] = SPACE
        values = np.fromstring(block.tobytes(), sep=" ", dtype=np.int64)
        del block
        _require(len(values) == widths.sum())
        if len(values) and not (values.min() > -2 ** 31 and values.max() < 2 ** 31):  # no file holds so many
            raise IndexOutOfRange(int(values.max()) if values.max() >= 2 ** 31 else int(values.min()))
        values = values.astype(np.int32)  # half the memory of the corners until they are merged
        ends = np.concatenate([[0], np.cumsum(widths)])
        line_word_ends = np.cumsum(line_corners)
        numbers = ends[line_word_ends] - ends[line_word_ends - line_corners]
        fewest_numbers, most_numbers = min(fewest_numbers, numbers.min()), max(most_numbers, numbers.max())
        # trimesh skips a face of fewer than three corners when it reads line by line
        kept = np.repeat(line_corners >= 3, line_corners)
        offsets, widths = ends[:-1][kept], widths[kept]
        has_texture, has_normal = has_texture[kept], has_normal[kept]
        indices[0].append(values[offsets])
        all_texture &= bool(has_texture.all())
        all_normal &= bool(has_normal.all())
        any_texture |= bool(has_texture.any())
        any_normal |= bool(has_normal.any())
        indices[1].append(values[offsets + 1] if all_texture else None)
        indices[2].append(values[offsets + widths - 1] if all_normal else None)
        counts.append(line_corners[line_corners >= 3].astype(np.int32))
    as_array = fewest_numbers == most_numbers
    mixed = (any_texture and not all_texture) or (any_normal and not all_normal)
    _require(not (as_array and mixed))  # trimesh reads them all in the first line's form
    counts = np.concatenate(counts)
    _require(len(counts) and not (as_array and len(counts) < len(starts)))
    corners = []
    for kept, parts in zip((True, all_texture, all_normal), indices):
        if not kept:
            corners.append(None)
            continue
        column = np.concatenate(parts) if len(parts) > 1 else parts[0]
        parts.clear()
        column[column > 0] -= 1  # OBJ counts from 1; trimesh keeps negative indices as they are
        corners.append(column)
    return tuple(corners), counts, as_array


def unmerge_corners(indices):
    """One vertex per distinct (v, vt[, vn]) index tuple, ordered as trimesh orders them.

    trimesh (``visual.texture.unmerge_faces``) sorts the distinct tuples by a packed hash, then
    by vertex index with numpy's default (unstable) sort; the same steps on the same numbers
    give the same order.

    Parameters
    ----------
    indices : list of 2 or 3 (c,) int
        Per corner: its vertex index, then its texture and/or normal index.

    Returns
    -------
    vertex_of_corner : (c,) int64
    masks : list of (n,) int64
        Per new vertex: the row of each index list it takes (vertex row first).
    """
    columns = [np.asarray(index) for index in indices]
    unique, inverse = first_and_inverse(_hashable_rows(columns))
    tuples = [column[unique].astype(np.int64) for column in columns]  # int64, as trimesh sorts them
    order = tuples[0].argsort()
    remap = np.zeros(len(order), dtype=np.int64)
    remap[order] = np.arange(len(order))
    return remap[inverse], [column[order] for column in tuples]


def _hashable_rows(columns):
    """(n,) keys of integer rows given as their 2 to 4 columns, as
    ``trimesh.grouping.hashable_rows`` packs the rows: the columns side by side in one 64-bit
    integer when they fit, else the rows' bytes. Packed a column at a time, without the (n, k)
    int64 copy of the rows and its offset copy (the reader's peak on textured corners)."""
    bits = 64 // len(columns)
    threshold = 2 ** (bits - 1) - 1
    if len(columns) <= 4 and max(int(c.max()) for c in columns) < threshold \
            and min(int(c.min()) for c in columns) > -threshold:
        packed = None
        for offset, column in enumerate(columns):
            key = column.astype(np.int64)
            key += threshold + 1  # non-negative: its bits are its unsigned value
            key = key.view(np.uint64)
            key <<= np.uint64(offset * bits)
            packed = key if packed is None else np.bitwise_xor(packed, key, out=packed)
        return packed
    rows = np.column_stack([column.astype(np.int64) for column in columns])
    return rows.view(np.dtype((np.void, rows.itemsize * rows.shape[1]))).reshape(-1)


def triangulate(corner_vertices, corner_counts, as_array):
    """(m, 3) int64 triangles of polygons, as trimesh makes them.

    When trimesh reads the faces as one array (``as_array``: every face line has as many
    numbers, so as many corners), quads become all (0, 1, 2) triangles then all (2, 3, 0)
    ones and larger polygons fans (0, k+1, k+2) polygon by polygon. Otherwise it reads line by
    line: each quad its (0, 1, 2) and (2, 3, 0) in place, each larger polygon its fan.

    Parameters
    ----------
    corner_vertices : (c,) int64
        Each corner's vertex, faces one after another.
    corner_counts : (faces,) int
        Corners of each face (at least 3).
    as_array : bool
    """
    corner_counts = np.asarray(corner_counts, dtype=np.int64)
    if as_array:
        polygons = corner_vertices.reshape(len(corner_counts), -1)
        if polygons.shape[1] == 3:
            return polygons
        if polygons.shape[1] == 4:
            return np.vstack((polygons[:, [0, 1, 2]], polygons[:, [2, 3, 0]]))
    first = np.cumsum(corner_counts) - corner_counts  # each face's first corner
    triangles = corner_counts - 2
    face = np.repeat(np.arange(len(corner_counts)), triangles)
    k = np.arange(len(face)) - np.repeat(np.cumsum(triangles) - triangles, triangles)
    base = first[face]
    corners = np.stack([base, base + k + 1, base + k + 2], axis=1)
    # a quad read line by line: (0, 1, 2) then (2, 3, 0)
    second = (corner_counts[face] == 4) & (k == 1)
    corners[second] = np.stack([base[second] + 2, base[second] + 3, base[second]], axis=1)
    return corner_vertices[corners]
