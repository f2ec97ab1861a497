"""Mesh and scene files in and out, through trimesh.

A file with several parts (objects, materials, scene nodes) loads as one :class:`Asset`: its parts
concatenated into one core :class:`~SARWorkbench.core.Mesh` in the file's world frame (node
transforms applied), so parts stay attached when it is resized as one piece. :func:`save` writes
a resized mesh back with the same parts, materials, textures and vertex order.
"""

import collections
import contextlib
import logging
import os
import re
import stat
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core import Mesh, ResizeError
from .errors import FileError
from . import glbfile, objfile, referenced, stlfile, threemf, topology, units
from .atomic import atomic_write, atomic_write_all, refuse_long_name  # noqa: F401  (part of this module's API)

log = logging.getLogger(__name__)

from .names import MESH_FORMATS, READ_FORMATS, STEP_FORMATS, WRITE_FORMATS  # noqa: F401




@dataclass
class Part:
    """One scene node's geometry inside the combined mesh.

    name : str
        Scene node name.
    geometry : str
        Key of its geometry in the scene.
    vertices, faces : slice
        Its rows in the combined mesh.
    transform : (4, 4) float
        Node to world.
    has_uv : bool
        Whether its vertices carry texture coordinates.
    """

    name: str
    geometry: str
    vertices: slice
    faces: slice
    transform: np.ndarray
    has_uv: bool


@dataclass
class Asset:
    """A loaded file: the combined mesh plus what is needed to write it back.

    mesh : Mesh
        All parts in the world frame, UVs included when any part has them (zeros elsewhere).
    scene : trimesh.Scene or None
        The loaded scene (None for STEP).
    parts : list of Part
    unit : str or None
        The file's unit as the file states it ("millimeters" for STEP, the ``unit`` attribute of
        a 3MF, "meters" for glTF by its specification), None when it states none (OBJ, STL,
        PLY, OFF); :func:`SARWorkbench.io.units.resolve_unit` applies the rule for those.
    warnings : list of str
        What went wrong without stopping the load (e.g. a texture image that is missing, or one
        that is skipped because it lies outside the model's folder).
    kind : str or None
        The file's format (its extension, lower case).
    sources : set of Path
        The input and every file it refers to that exists (resolved): what an output must never
        overwrite.
    """

    path: Path
    mesh: Mesh
    scene: object = None
    parts: list = field(default_factory=list)
    unit: str = None
    warnings: list = field(default_factory=list)
    kind: str = None
    sources: set = field(default_factory=set)
    #: A plain GLB read for a GLB output (:mod:`.glbfile`): written back in place, no scene.
    plain_glb: object = None

    def __post_init__(self):
        if not self.sources and self.path is not None:
            self.sources = {Path(self.path).resolve()}

    @property
    def num_parts(self):
        return len(self.parts)

    def part_masks(self):
        """(n,) int: part index of each vertex of :attr:`mesh`."""
        index = np.zeros(self.mesh.num_vertices, np.int64)  # no parts (a STEP's mesh): one group
        for k, part in enumerate(self.parts):
            index[part.vertices] = k
        return index


def file_format(path, formats, what):
    """The lower-case extension of path, checked against formats.

    A file to read that has no extension (``/etc/passwd``) is not a model file; when its first
    bytes are those of a format we read, the message says which name it wants.
    """
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix in formats:
        return suffix
    name, listed = Path(path).name, ", ".join(formats)
    looks = sniff_format(path) if what == "read" else None
    if looks in formats:
        raise FileError(f"cannot read {name}: it looks like a {looks.upper()} file, so name it *.{looks}")
    if not suffix:
        if what == "read":
            raise FileError(f"{name} is not a model file: it has no extension and is none of {listed}")
        raise FileError(f"cannot write {name}: add the extension of a format ({listed})")
    raise FileError(f"cannot {what} {name}: unknown format .{suffix} (use one of {listed})")


#: First bytes of the formats whose files say what they are.
_MAGIC = ((b"glTF", "glb"), (b"ISO-10303-21", "step"), (b"ply\n", "ply"), (b"ply\r\n", "ply"),
          (b"OFF", "off"), (b"solid ", "stl"))


def sniff_format(path):
    """The format whose signature a file starts with ("glb", "step", ...), or None."""
    try:
        with open(path, "rb") as stream:
            head = stream.read(64)
    except OSError:
        return None
    for magic, kind in _MAGIC:
        if head.startswith(magic):
            return kind
    return None


def load(path, output_kind=None):
    """Read a mesh, scene or STEP file.

    Parameters
    ----------
    path : str or Path
    output_kind : str, optional
        The format the asset will be written in, when that is all it is for: a plain GLB read
        for a GLB output skips trimesh (:mod:`.glbfile`); its asset then writes GLB and STL only.

    Returns
    -------
    Asset

    Raises
    ------
    FileError
        Missing, empty, unreadable or unknown files, with one line saying which and why.
    """
    path = Path(path)
    kind = file_format(path, READ_FORMATS, "read")
    if not path.exists():
        raise FileError(f"no such file: {path}")
    if path.is_dir():
        raise FileError(f"{path} is a folder, not a file")
    if not stat.S_ISREG(path.stat().st_mode):
        raise FileError(f"{path} is not a regular file (a pipe or a device): nothing is read from it")
    if path.stat().st_size == 0:
        raise FileError(f"{path} is empty")
    if kind in STEP_FORMATS:
        from .step import load_step
        return load_step(path)
    if kind == "stl":
        count = stlfile.binary_triangle_count(path, path.stat().st_size)
        if count is not None:
            return _load_binary_stl(path, count)
        problem = stlfile.binary_count_problem(path, path.stat().st_size)
        if problem is not None:
            raise FileError(f"cannot read {path.name} as STL: {problem}")
    if kind == "glb":
        from .glb import check_glb

        try:
            check_glb(path)
        except FileError as error:
            raise FileError(f"cannot read {path.name} as GLB: {error}") from None
    if kind == "glb" and output_kind == "glb":
        asset = _load_plain_glb(path)
        if asset is not None:
            return asset
    if kind == "obj":
        # in a list that the general reader empties: the bytes are not held through its parse
        checked = [path.read_bytes()]
        _refuse_zero_indices(checked[0], path)
        asset = _load_obj(path, checked[0])
        if asset is not None:
            return asset
        return _load_trimesh(path, kind, checked)
    return _load_trimesh(path, kind)


def _load_obj(path, data):
    """An OBJ read with numpy (see :func:`.objfile.read_obj`) from its bytes, checked for zero
    indices: the parts trimesh's reader makes, with the same names, vertices in the same order,
    materials (its MTL parser's, images included) and warnings; its scene made only when used.
    None for a file that needs trimesh."""
    try:
        found = objfile.read_obj(data)
    except objfile.IndexOutOfRange as error:
        raise FileError(f"cannot read {path.name} as OBJ: {_index_problem(data, error)}") from None
    if found is None:
        return None
    problems, materials, sources = [], {}, set()
    if found.material_library is not None:
        folder = referenced.InputFolder(path)
        problems = referenced.obj_references(folder, data)
        warned = set(folder.problems)
        materials = _obj_materials(found.material_library, folder)
        problems += _skipped_files(folder, warned, path)
        sources = folder.files()
    names = _obj_part_names(found, len(materials), path.name)
    parts, v_count, f_count = [], 0, 0
    for name, found_part in zip(names, found.parts):
        count, face_count = len(found_part.vertices), len(found_part.faces)
        parts.append(Part(name, name, slice(v_count, v_count + count), slice(f_count, f_count + face_count),
                          np.eye(4), found_part.uvs is not None))
        v_count, f_count = v_count + count, f_count + face_count
    part_materials = [materials.get(found_part.material) for found_part in found.parts]
    for material in part_materials:
        _remember_texture_bytes(material)
    try:
        mesh = _joined_mesh(parts, [found_part.vertices for found_part in found.parts],
                            [found_part.faces for found_part in found.parts],
                            [found_part.uvs for found_part in found.parts])
    except ResizeError as error:
        raise FileError(f"{path.name}: {error}") from None
    scene = LazyScene(mesh, parts, part_materials, [found_part.normals for found_part in found.parts])
    return Asset(path, mesh, scene, parts, None, problems, "obj", sources)


NEWLINE = b"\n"


def _index_problem(data, error):
    """What is wrong with an OBJ face index, and on which line, in the user's words."""
    face = rb"(?m)^[ \t]*f[ \t][^\n]*?(?<![\d.+-])"
    if error.what is None:  # past 32 bits: found as written (numpy clamps what it parses)
        token = re.search(face + rb"(-?\d{10,})", data)
        shown = token.group(1).decode() if token else str(error.value)
    else:  # the index in its place in a corner: v, v/t, v/t/n or v//n
        value = re.escape(str(error.value).encode())
        slot = {"vertex": rb"(?<![\d./+-])" + value + rb"(?![\d.])",
                "texture coordinate": rb"(?<![\d./+-])-?\d+/" + value + rb"(?![\d.])",
                "normal": rb"(?<![\d./+-])-?\d+/-?\d*/" + value + rb"(?![\d.])"}[error.what]
        token = re.search(rb"(?m)^[ \t]*f[ \t][^\n]*?" + slot, data)
        shown = str(error.value)
    where = f"line {data.count(NEWLINE, 0, token.start()) + 1}" if token else "a face"
    if error.what is None:
        return f"{where} uses index {shown}, more than any file holds"
    plural = {"vertex": "vertices", "texture coordinate": "texture coordinates", "normal": "normals"}[error.what]
    return f"{where} names {error.what} {shown}, and the file holds {error.num_rows} {plural}"


def _obj_materials(library, folder):
    """The materials of an OBJ's MTL file by name, as trimesh's reader makes them (its own MTL
    parser, images read through ``folder``); none when the file does not load, as there."""
    from trimesh.exchange.obj import parse_mtl
    from trimesh.visual.material import SimpleMaterial

    resolver = referenced.trimesh_resolver(folder)
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            found = parse_mtl(resolver[library], resolver=resolver)
            return {name: SimpleMaterial(**values) for name, values in found.items()}
    except MemoryError:
        raise
    except Exception:  # trimesh's reader loads the parts without materials then
        return {}


def _obj_part_names(found, num_materials, file_name):
    """The names trimesh's reader gives an OBJ's parts (nodes and geometry alike): a part's
    material when the MTL holds more than one, else the first object's name, else the file's;
    made unique in the order the parts are made (``name_1``, ...)."""
    names = [part.material if num_materials > 1 and part.material is not None else found.name or file_name
             for part in found.parts]
    return unique_names(names) if len(names) > 1 else names


def unique_names(names):
    """Names made unique in order, as trimesh's ``util.unique_name`` makes them one at a time
    (``name``, ``name_1``, ``name_2``; ``part_7`` goes on as ``part_8``), in time linear in the
    names (:class:`ResumingUniqueName`).

    Parameters
    ----------
    names : list of str or None

    Returns
    -------
    list of str
    """
    taken, out, unique_name = set(), [], ResumingUniqueName()
    for start in names:
        out.append(unique_name(start, taken))
        taken.add(out[-1])
    return out


class ResumingUniqueName:
    """trimesh's ``util.unique_name(start, contains)``, giving the same names, for callers that
    add each name it gives to ``contains`` and never remove one: the search for a free number
    goes on where the last one for that name stopped, where trimesh's starts again from 1 (its
    3MF reader took 80 s on the names of 20 000 build items, quadratic in them)."""

    def __init__(self):
        from trimesh.util import unique_name

        self._trimesh = unique_name
        self._resume = {}

    def __call__(self, start, contains, counts=None):
        if counts is not None:  # trimesh's own resumes already
            return self._trimesh(start, contains, counts)
        if start and start not in contains:
            return start
        formatter, increment = (start + "_{}", 0) if start else ("geometry_{}", 0)
        if start and "_" in start:  # name_7 goes on from 7
            head, tail = start.rsplit("_", 1)
            with contextlib.suppress(ValueError):
                increment, formatter = int(tail), head + "_{}"
        # every number below the last one given for this name is taken already
        key = (id(contains), formatter, increment)
        number = max(increment + 1, self._resume.get(key, 0))
        while formatter.format(number) in contains:
            number += 1
        self._resume[key] = number + 1
        return formatter.format(number)


def _joined_mesh(parts, vertices, faces, uvs):
    """The core Mesh of a file's parts one after another (UVs zero where a part has none, when
    any has them): a one-part file's arrays as they are.

    Parameters
    ----------
    parts : list of Part
    vertices, faces, uvs : lists, one entry per part
        Its (n, 3) vertices, its (m, 3) faces into them, its (n, 2) UVs or None.
    """
    if len(parts) == 1:
        return Mesh(vertices[0], faces[0], uvs[0])
    joined = np.concatenate(vertices)
    all_faces = np.concatenate([part_faces + part.vertices.start for part_faces, part in zip(faces, parts)])
    all_uvs = None
    if any(part.has_uv for part in parts):
        all_uvs = np.zeros((len(joined), 2))
        for part_uvs, part in zip(uvs, parts):
            if part.has_uv:
                all_uvs[part.vertices] = part_uvs
    return Mesh(joined, all_faces, all_uvs)


def _load_plain_glb(path):
    """A plain GLB's asset (see :mod:`.glbfile`), or None for one that needs trimesh."""
    from . import glbfile

    try:
        found = glbfile.read_plain_glb(path.read_bytes())
    except FileError as error:
        raise FileError(f"cannot read {path.name} as GLB: {error}") from None
    if found is None:
        return None
    vertices, faces, uvs, model = found
    try:
        mesh = Mesh(vertices, faces, uvs)
    except ResizeError as error:
        raise FileError(f"{path.name}: {error}") from None
    parts, v_count, f_count = [], 0, 0
    for k, part in enumerate(model.parts):
        parts.append(Part(part["node"], f"mesh_{k}", slice(v_count, v_count + part["count"]),
                          slice(f_count, f_count + part["faces"]), part["transform"], part["uv"] is not None))
        v_count += part["count"]
        f_count += part["faces"]
    return Asset(path, mesh, None, parts, "meters", [], "glb", plain_glb=model)


def _load_binary_stl(path, count):
    """A binary STL read with numpy (see :mod:`.stlfile`): one part named after the file, as
    trimesh names it; no scene (an STL has no materials or nodes to write back)."""
    if count == 0:
        raise FileError(f"{path.name} holds no triangles")
    try:
        vertices, faces = stlfile.read_binary_stl(path, count)
    except OSError as error:
        raise FileError(f"cannot read {path.name}: {error.strerror or error}") from None
    try:
        mesh = Mesh(vertices, faces)
    except ResizeError as error:
        raise FileError(f"{path.name}: {error}") from None
    part = Part(path.name, path.name, slice(0, mesh.num_vertices), slice(0, mesh.num_faces), np.eye(4), False)
    return Asset(path, mesh, LazyScene(mesh, [part]), [part], None, [], "stl")


class LazyScene:
    """The trimesh scene of a mesh read without trimesh's reader (an STL, an OBJ), made when
    first used (writing another format, a picture, parts): a command that reads an STL or an
    OBJ without materials and writes STL never imports trimesh.

    Behaves as the ``trimesh.Scene`` it stands for, which is what trimesh's reader makes of such
    a file: one node and geometry per part, of the part's rows of the mesh (views, where the
    numbers are the same), its UVs and material as a texture visual (UVs without a material: a
    visual without an image), and the vertex normals the file gave. Pickles as its parts.

    Parameters
    ----------
    mesh : Mesh
    parts : list of Part
    materials : list of (trimesh material or None), optional
        Each part's.
    normals : list of ((n, 3) float or None), optional
        Each part's vertex normals.
    """

    _OWN = ("_mesh", "_parts", "_materials", "_normals", "_scene")

    def __init__(self, mesh, parts, materials=None, normals=None):
        self._mesh, self._parts, self._scene = mesh, list(parts), None
        self._materials = list(materials) if materials is not None else [None] * len(self._parts)
        self._normals = list(normals) if normals is not None else [None] * len(self._parts)

    @property
    def plain_name(self):
        """The name of the one part, when there is one part and it has no material (it writes
        as OBJ without a scene), else None."""
        if len(self._parts) == 1 and self._materials[0] is None:
            return self._parts[0].name
        return None

    def __getattr__(self, attribute):
        if attribute.startswith("__") or attribute in self._OWN:
            raise AttributeError(attribute)
        if self._scene is None:
            self._scene = self._make()
        return getattr(self._scene, attribute)

    def _make(self):
        """The scene, made as trimesh's loader makes it of its reader's parts."""
        import trimesh

        mesh, geometry = self._mesh, {}
        for part, material, normals in zip(self._parts, self._materials, self._normals):
            faces = mesh.faces[part.faces]
            if part.vertices.start:
                faces = faces - part.vertices.start
            uv = mesh.uvs[part.vertices] if part.has_uv else None
            if material is not None:
                visual = trimesh.visual.TextureVisuals(uv=uv, material=material)
            elif uv is not None:
                visual = trimesh.visual.TextureVisuals(uv=uv)
            else:
                visual = None
            geometry[part.geometry] = trimesh.Trimesh(mesh.vertices[part.vertices], faces, visual=visual,
                                                      vertex_normals=normals, process=False)
        scene = trimesh.Scene()
        scene.geometry.update(geometry)
        for part in self._parts:
            scene.graph.update(frame_to=part.name, geometry=part.geometry)
        return scene

    def __getstate__(self):
        return {name: getattr(self, name) for name in self._OWN if name != "_scene"} | {"_scene": None}

    def __setstate__(self, state):
        self.__dict__.update(state)


@contextlib.contextmanager
def _names_in_linear_time(kind):
    """trimesh's 3MF reader names its build items with :class:`ResumingUniqueName` meanwhile
    (the same names, without the quadratic search)."""
    if kind != "3mf":
        yield
        return
    from trimesh.exchange import threemf as reader

    original = reader.unique_name
    reader.unique_name = ResumingUniqueName()
    try:
        yield
    finally:
        reader.unique_name = original


def _load_trimesh(path, kind, obj_bytes=None):
    """The asset of a file read by trimesh; ``obj_bytes``, a list holding an OBJ's bytes already
    read and checked for zero indices (emptied here, so that they are not held through the parse)."""
    import trimesh

    folder = referenced.InputFolder(path)
    problems = []
    source = str(path)
    if kind == "obj":
        if obj_bytes:
            data = obj_bytes.pop()
        else:
            data = path.read_bytes()
            _refuse_zero_indices(data, path)
        problems = referenced.obj_references(folder, data)
        del data
    elif kind == "3mf":
        from io import BytesIO

        source = BytesIO(threemf.bounded_archive(path))  # only the model parts, within bounds
    warned = set(folder.problems)
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"), _names_in_linear_time(kind):
            warnings.simplefilter("ignore")
            scene = trimesh.load_scene(source, file_type=kind, process=False,
                                       resolver=referenced.trimesh_resolver(folder))
    except MemoryError:
        raise
    except Exception as error:  # trimesh raises anything from KeyError to struct.error
        raise FileError(f"cannot read {path.name} as {kind.upper()}: {reader_reason(error, kind)}") from None
    problems += _skipped_files(folder, warned, path)
    parts, vertices, faces, uvs = [], [], [], []
    v_count = f_count = 0
    for node in scene.graph.nodes_geometry:
        transform, key = scene.graph[node]
        geometry = scene.geometry[key]
        if not isinstance(geometry, trimesh.Trimesh) or len(geometry.faces) == 0:
            continue  # point clouds and paths have no surface to resize
        _remember_texture_bytes(getattr(geometry.visual, "material", None))
        v = np.asarray(geometry.vertices, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != 3:
            raise FileError(f"cannot read {path.name} as {kind.upper()}: its vertices do not have three "
                            "coordinates each")
        if not np.allclose(transform, np.eye(4)):
            with np.errstate(invalid="ignore", over="ignore"):  # Mesh reports non-finite input
                v = v @ transform[:3, :3].T + transform[:3, 3]
        uv = getattr(geometry.visual, "uv", None)
        has_uv = uv is not None and len(uv) == len(v)
        parts.append(Part(node, key, slice(v_count, v_count + len(v)),
                          slice(f_count, f_count + len(geometry.faces)), np.asarray(transform), has_uv))
        vertices.append(v)
        faces.append(np.asarray(geometry.faces, dtype=np.int64))
        uvs.append(np.asarray(uv, dtype=np.float64) if has_uv else None)
        v_count += len(v)
        f_count += len(geometry.faces)
    if not parts:
        raise FileError(f"{path.name} holds no triangles")
    try:
        mesh = _joined_mesh(parts, vertices, faces, uvs)
    except ResizeError as error:
        raise FileError(f"{path.name}: {error}") from None
    _share_arrays(scene, parts, mesh)
    unit = scene.units or ({"3mf": "millimeter", "glb": "meters", "gltf": "meters"}.get(kind))
    return Asset(path, mesh, scene, parts, unit, problems, kind, folder.files())


def _skipped_files(folder, warned, path):
    """Warnings on the files a reader asked for and was refused (a glTF's buffers, a texture
    named otherwise than its MTL line reads), besides those already ``warned`` of."""
    return [f"file {name} named in {path.name} is skipped: {problem}"
            for name, problem in folder.problems.items() if name not in warned]


def _share_arrays(scene, parts, mesh):
    """Let the scene's geometry hold views of the mesh's (read-only) arrays where they are the
    same numbers, instead of copies of its own: a part drawn once, in place (its vertices), and
    the first part (its faces too). The scene is kept for writing the file back, through the
    analysis' peak: a one-part file holds its triangles once instead of twice."""
    drawn = collections.Counter(part.geometry for part in parts)
    for part in parts:
        geometry = scene.geometry[part.geometry]
        if drawn[part.geometry] > 1 or not np.array_equal(part.transform, np.eye(4)):
            continue
        geometry.vertices = mesh.vertices[part.vertices]
        if part.vertices.start == 0:
            geometry.faces = mesh.faces[part.faces]


#: An OBJ face (or line) corner whose vertex, texture or normal index is 0: OBJ counts from 1
#: (negative counts back from the end), so 0 names no vertex. trimesh would read it as -1, the
#: last vertex, and the model would silently change. Found by one C-speed search for a run of
#: zeros as a whole token (separators and signs turned into spaces first), whose line is then
#: looked at: a regular expression over every face line took 0.6 s on a million triangles.
_AS_SPACE = bytes.maketrans(b"\t/\r+-", b"     ")
_ZERO_TOKEN = re.compile(rb" 0+(?=[ \n]|\Z)")


def _zero_index_offset(data):
    """Offset of the first face or line corner whose index is 0 in OBJ bytes, or None."""
    text = data.translate(_AS_SPACE)
    position = 0
    while True:
        match = _ZERO_TOKEN.search(text, position)
        if match is None:
            return None
        start = text.rfind(b"\n", 0, match.start()) + 1
        head = text[start: match.start() + 1].lstrip(b" ")
        if head[:1] in (b"f", b"l") and head[1:2] == b" ":
            return match.start() + 1
        position = text.find(b"\n", match.end())  # a vertex line: on to the next line
        if position < 0:
            return None


def _refuse_zero_indices(data, path):
    offset = _zero_index_offset(data)
    if offset is not None:
        line = data.count(b"\n", 0, offset) + 1
        raise FileError(f"cannot read {path.name} as OBJ: line {line} uses index 0 "
                        "(OBJ indices start at 1)")


#: What readers (Python, numpy, trimesh, lxml) say that speaks of their own internals, each with
#: what it means for the file, in the user's words. Checked in order; a test runs hostile files
#: of every format and finds none of the left-hand phrasings in what `sar` prints.
INTERNAL_PHRASINGS = (
    ("not enough values to unpack", "a line or record holds fewer values than it needs"),
    ("too many values to unpack", "a line or record holds more values than it may"),
    ("invalid literal for int()", "it holds text where a whole number belongs"),
    ("could not convert string to float", "it holds text where a number belongs"),
    ("could not be read to its end due to unmatched data", "it holds text where a number belongs"),
    ("cannot reshape array", "its data is shorter or longer than its header says"),
    ("is unexpected length", "its data is shorter or longer than its header says"),
    ("buffer is smaller than requested size", "its data is shorter than its header says"),
    ("object has no attribute", "its structure is not that of the format (a value of the wrong kind where "
                                "a table belongs)"),
    ("indices must be integers", "its structure is not that of the format (a list where a table belongs, or "
                                 "the other way round)"),
    ("object is not subscriptable", "its structure is not that of the format (a value where a list or table "
                                    "belongs)"),
    ("object is not iterable", "its structure is not that of the format (a value where a list belongs)"),
    ("XML_PARSE_HUGE", "its XML nests too deeply or holds a text too long to be a model"),
    ("is out of bounds for axis", "a face or triangle names a vertex the file does not hold"),
    ("codec can't decode", "it holds bytes that are not text where text belongs"),
    ("unpack requires a buffer", "it ends before the data its header announces"),
)


def plain_reason(text, kind):
    """``text`` unless it speaks a reader's internals (:data:`INTERNAL_PHRASINGS`), else what
    that means for a ``kind`` file."""
    lowered = text.lower()
    for phrase, meaning in INTERNAL_PHRASINGS:
        if phrase.lower() in lowered:
            return f"it is not a valid {kind.upper()} file: {meaning}"
    return text


def reader_reason(error, kind):
    """One line for a person from what a reader raised: never a bare exception name, a bare file
    name, or advice meant for a programmer."""
    text = " ".join(str(error).split())
    if isinstance(error, referenced.ReferencedFileError):
        return text
    if isinstance(error, RecursionError):
        return "its structure is nested too deeply to be a model"
    if type(error).__name__ == "XMLSyntaxError":  # lxml's, which says where
        where = re.search(r"line (\d+), column (\d+)", text)
        problem = plain_reason(text, kind)
        if problem != text:
            return problem
        return ("its model part is not well-formed XML" + (f" (line {where[1]}, column {where[2]})" if where else ""))
    if isinstance(error, (KeyError, FileNotFoundError)) and text:
        name = text.strip("'\"")
        if re.search(r"[/\\]|\.\w{1,5}$", name):  # a file's name
            return f"it names {name}, which it does not hold or which cannot be found"
        return f"it is not a valid {kind.upper()} file (it lacks {name}, which it needs)"
    if "FilePathResolver" in text or "escapes resolver root" in text:
        return "it names a file outside its own folder"
    if not text or isinstance(error, AssertionError) or text.lower() in ("none", type(error).__name__.lower()):
        return f"it is not a valid {kind.upper()} file (its data contradicts itself)"
    return plain_reason(text, kind)


def save(asset, mesh, path, overwrite_input=False, unit=None, up=None):
    """Write a resized mesh with the asset's parts, materials and textures.

    Parameters
    ----------
    asset : Asset
        What ``mesh`` was resized from (same vertex count and order).
    mesh : Mesh
    path : str or Path
        Format from the extension. Written atomically: a temporary file renamed into place, so
        a failure leaves no partial file.
    unit : str, optional
        The unit of the asset's numbers (see :func:`.units.resolve_unit`); by default what the
        file states, else millimetres.
    up : "y" or "z", optional
        The asset's up axis; by default what its format fixes, else z.

    Returns
    -------
    dict
        ``unit`` and ``up`` of the written file and ``matrix``, the (4, 4) similarity applied
        (:func:`.units.output_frame`: the format's unit and up axis).
    """
    path = Path(path)
    kind = file_format(path, WRITE_FORMATS, "write")
    if overwrite_input:
        check_output(path)
    else:
        check_output(path, asset.path, sources=asset.sources)
    if mesh.num_vertices != asset.mesh.num_vertices:
        raise FileError("the mesh does not match the file it came from (vertex count differs)")
    unit = unit or units.resolve_unit(asset.unit)[0]
    up = units.up_of(asset.kind, up)
    matrix, out_unit, out_up = units.output_frame(kind, unit, up)
    protect = None if overwrite_input else asset.sources
    if asset.path is not None and Path(asset.path).suffix.lower() in (".step", ".stp") and kind in ("3mf", "glb", "obj"):
        from .stepxcaf import part_meshes

        parts = part_meshes(asset.path, units.apply(matrix, mesh.vertices), mesh.faces)
        if parts is not None:  # one object per solid, named, coloured, with its material
            _write_step_parts(parts, path, kind, out_unit, protect)
            return {"unit": out_unit, "up": out_up, "matrix": matrix}
    if kind == "stl":  # triangles only: no scene needed
        _write_stl(units.apply(matrix, mesh.vertices), mesh.faces, path, protect)
    elif asset.plain_glb is not None:
        from .glbfile import plain_glb_bytes

        if kind != "glb" or not np.array_equal(matrix, np.eye(4)):
            raise ValueError("an asset read for a GLB output writes GLB (or STL) only")
        data = plain_glb_bytes(asset.plain_glb, mesh.vertices, mesh.uvs, _generator())
        atomic_write_all({path: data}, protect)
    elif kind == "obj" and isinstance(asset.scene, LazyScene) and asset.scene.plain_name is not None \
            and mesh.uvs is None:
        # one part without a material or UVs (a plain OBJ's, an STL's): no trimesh scene needed;
        # + 0.0 writes -0 as 0, as the scene's node transform does
        name = asset.scene.plain_name
        part = {"name": name, "vertices": units.apply(matrix, mesh.vertices) + 0.0, "faces": mesh.faces,
                "uv": None, "material": objfile.PlainColour(f"{name}_colour")}
        _write_parts([part], path, kind, out_unit, protect)
    else:
        _write_scene(scene_with(asset, mesh, convert=matrix), path, kind, out_unit, protect=protect)
    return {"unit": out_unit, "up": out_up, "matrix": matrix}


def _write_stl(vertices, faces, path, protect=None):
    """A binary STL, written atomically a chunk of triangles at a time."""
    writer = stlfile.binary_stl_writer(vertices, faces, header=f"binary STL written by {_generator()}")
    atomic_write_all({path: writer}, protect)


def scene_with(asset, mesh, bake=False, convert=None):
    """The asset's scene with the mesh's coordinates and UVs put back into each part.

    With ``bake`` every node transform becomes the identity and vertices stay in world
    coordinates (what a run time that resizes in file space needs). ``convert``, a (4, 4)
    similarity (scale and turn, :func:`.units.output_frame`), is applied to the world: each
    part's vertices are converted and its node transform conjugated, so transforms stay rigid
    and the vertices are in the new unit and frame.
    """
    import trimesh

    convert = np.eye(4) if convert is None else np.asarray(convert, dtype=np.float64)
    if asset.scene is None:
        return trimesh.Scene(trimesh.Trimesh(units.apply(convert, mesh.vertices), mesh.faces, process=False))
    scene = trimesh.Scene(base_frame=asset.scene.graph.base_frame)
    scene.metadata.update(asset.scene.metadata)
    inverse_convert = np.linalg.inv(convert)
    for part in asset.parts:
        source = asset.scene.geometry[part.geometry]
        world = np.asarray(mesh.vertices[part.vertices])
        if bake:
            local, transform = units.apply(convert, world), np.eye(4)
        else:
            inverse = np.linalg.inv(part.transform)
            local = units.apply(convert, world @ inverse[:3, :3].T + inverse[:3, 3])
            transform = part.transform if convert is None or np.array_equal(convert, np.eye(4)) else \
                convert @ part.transform @ inverse_convert
        geometry = source.copy()
        geometry.vertices = local
        if part.has_uv and mesh.uvs is not None:
            geometry.visual.uv = np.asarray(mesh.uvs[part.vertices])
        # instanced geometry becomes one copy per node: the copies now differ
        name = part.geometry if part.geometry not in scene.geometry else f"{part.geometry}_{part.name}"
        scene.add_geometry(geometry, geom_name=name, node_name=part.name, transform=transform)
    return scene


#: Key in a texture image's ``info`` under which the file's own encoded bytes are kept.
ENCODED_TEXTURE = "sar_encoded"


def _remember_texture_bytes(material):
    """Keep the encoded bytes of a material's texture images, as read from the file.

    PIL drops them once a picture is decoded; ``info`` travels with every copy of the image.
    """
    from io import BytesIO

    for attribute in ("image", "baseColorTexture"):
        image = getattr(material, attribute, None)
        encoded = getattr(image, "fp", None)
        if image is not None and isinstance(encoded, BytesIO) and image.format:
            image.info[ENCODED_TEXTURE] = encoded.getvalue()


@contextlib.contextmanager
def _texture_bytes_kept():
    """While exporting, texture images read from a file write the file's own bytes.

    Exporters re-encode every image: a JPEG loses quality at each save, and a texture written
    next to its input would change that file. Within this block an image that
    :func:`_remember_texture_bytes` saw, still in its file's format (images derived from it
    by PIL have no format), writes its original bytes when asked for that format; every other
    image is encoded as usual. The exporters copy images into their own scenes, so the hook sits
    on ``PIL.Image.Image.save`` for the duration of the export.
    """
    from PIL import Image

    plain = Image.Image.save

    def save(self, fp, format=None, **params):
        data = self.info.get(ENCODED_TEXTURE)
        kind = (self.format or "").upper()
        asked = str(format or kind).upper().replace("JPG", "JPEG")
        if data is None or not kind or asked != kind or params or not hasattr(fp, "write"):
            return plain(self, fp, format, **params)
        fp.write(data)

    Image.Image.save = save
    try:
        yield
    finally:
        Image.Image.save = plain


def write_mesh(mesh, path, unit="mm", up="z", name=None, color=None):
    """Write a plain core Mesh, atomically; format from the extension.

    Parameters
    ----------
    mesh : Mesh
    path : str or Path
    unit : str
        The unit of the mesh's numbers (a family's build is in mm).
    up : "y" or "z"
        The mesh's up axis: written turned to the format's own where it fixes one.
    name : str, optional
        The object's name in formats that keep one (default: the file's stem).
    color : (4,) uint8, optional
        RGBA colour, kept by the formats that hold one (3MF, GLB, OBJ's material).

    Returns
    -------
    dict
        As :func:`save`.
    """
    path = Path(path)
    kind = file_format(path, WRITE_FORMATS, "write")
    check_output(path)
    matrix, out_unit, out_up = units.output_frame(kind, unit, up)
    if kind == "stl":  # an STL holds neither names nor colours
        _write_stl(units.apply(matrix, mesh.vertices), mesh.faces, path)
        return {"unit": out_unit, "up": out_up, "matrix": matrix}
    if kind in ("glb", "3mf"):  # one mesh written by our own code: no trimesh (and scipy) import
        vertices, name = units.apply(matrix, mesh.vertices), name or path.stem
        if kind == "glb":
            data = glbfile.mesh_glb_bytes(vertices, mesh.faces, name, _generator(), color)
        else:
            data = threemf.threemf_bytes([{"name": name, "vertices": vertices, "faces": mesh.faces,
                                           "color": color}], unit=units.unit_name(out_unit),
                                         application=_generator())
        atomic_write(path, data)
        return {"unit": out_unit, "up": out_up, "matrix": matrix}
    import trimesh

    geometry = trimesh.Trimesh(units.apply(matrix, mesh.vertices), mesh.faces, process=False)
    if color is not None:
        geometry.visual.face_colors = np.asarray(color, dtype=np.uint8)
    scene = trimesh.Scene()
    scene.add_geometry(geometry, geom_name=name or path.stem, node_name=name or path.stem)
    _write_scene(scene, path, kind, out_unit)
    return {"unit": out_unit, "up": out_up, "matrix": matrix}


def check_output(path, source=None, sources=None):
    """Refuse an output path before anything is written.

    Parameters
    ----------
    path : str or Path
        Where the output goes.
    source : str or Path, optional
        The input: writing over it, or over any file it uses (an OBJ's MTL and textures, a
        glTF's buffers), is refused, through links too; for an OBJ output its MTL as well.
    sources : iterable of Path, optional
        The files the input uses, when known already (:attr:`Asset.sources`); else they are
        looked up (:func:`.referenced.input_files`).

    Raises
    ------
    FileError
        The path is the input or one of its files, a folder, or in a folder that does not exist
        or is not writable.
    """
    path = Path(path)
    refuse_long_name(path)
    folder = path.parent if str(path.parent) else Path(".")
    if source is not None and path.exists() and path.resolve() == Path(source).resolve():
        raise FileError(f"refusing to overwrite the input {path.name}: choose another output")
    if source is not None:
        check_sidecars(path, referenced.input_files(source) if sources is None else sources)
    if path.is_dir():
        raise FileError(f"cannot write {path}: it is a folder")
    if not folder.is_dir():
        raise FileError(f"cannot write {path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise FileError(f"cannot write {path}: folder {folder} is not writable")


def sidecars(path):
    """The files written beside an output whose names are known before writing (an OBJ's MTL)."""
    path = Path(path)
    return [path.with_suffix(".mtl")] if path.suffix.lower() == ".obj" else []


def check_sidecars(path, sources):
    """Refuse an output that, or whose MTL, would overwrite a file the input reads.

    Parameters
    ----------
    path : str or Path
    sources : iterable of Path
        The input and the files it refers to (:attr:`Asset.sources`,
        :func:`.referenced.input_files`).
    """
    from .atomic import refuse_protected

    refuse_protected([Path(path), *sidecars(path)], sources)


def _write_scene(scene, path, kind, unit="mm", protect=None):
    """Export and rename into place; OBJ also writes its MTL and texture images beside it.

    Nothing is written when any of the files would overwrite one of ``protect``.
    """
    if kind == "obj":
        with _texture_bytes_kept():
            _write_parts(_scene_parts(scene), path, kind, unit, protect)
        return
    extras = {}
    try:
        with _texture_bytes_kept():
            if kind == "3mf":
                data = threemf.threemf_bytes(_scene_parts(scene), unit=units.unit_name(unit),
                                             application=_generator())
            elif kind in ("stl", "ply", "off"):
                data = _as_bytes(_shared(scene.to_mesh(), kind).export(file_type=kind))
            else:
                dielectric_materials(scene)
                # normals from the triangles (trimesh's vertex normals, area weighted): a
                # viewer shades what it is given, and the Khronos validator expects them
                data = _glb_with_generator(_as_bytes(scene.export(file_type=kind, include_normals=True)))
    except (FileError, MemoryError):
        raise  # out of memory is the machine's limit, not bad input
    except Exception as error:
        raise FileError(f"cannot write {path.name} as {kind.upper()}: {error}") from None
    files = {path.parent / name: _as_bytes(blob) for name, blob in extras.items()}
    files[path] = data  # textures and MTL first, the main file last
    atomic_write_all(files, protect)


def _write_parts(parts, path, kind, unit="mm", protect=None):
    """Write the parts of :func:`_scene_parts` as OBJ (with its MTL and textures), atomically."""
    try:
        mtl_name = path.stem + ".mtl"
        data, extras = objfile.obj_writer(parts, mtl_name=mtl_name, header=f"written by {_generator()}")
        extras = _own_texture_names(extras, mtl_name, path.stem)
    except (FileError, MemoryError):
        raise
    except Exception as error:
        raise FileError(f"cannot write {path.name} as {kind.upper()}: {error}") from None
    files = {path.parent / name: _as_bytes(blob) for name, blob in extras.items()}
    files[path] = data  # textures and MTL first, the main file last
    atomic_write_all(files, protect)


def _write_step_parts(parts, path, kind, unit, protect):
    """A STEP's solids (:func:`.stepxcaf.part_meshes`, in the output's frame) as one object per
    part: 3MF mesh objects, glTF nodes, OBJ groups, each with its name and material."""
    if kind == "3mf":
        data = threemf.threemf_bytes(parts, unit=units.unit_name(unit), application=_generator())
        atomic_write_all({path: data}, protect)
        return
    import trimesh

    scene = trimesh.Scene()
    for part in parts:
        color = part["color"] if part["color"] is not None else objfile.DEFAULT_COLOUR
        material = trimesh.visual.material.SimpleMaterial(name=part["material_name"] or f"{part['name']}_colour",
                                                          diffuse=color)
        geometry = trimesh.Trimesh(part["vertices"], part["faces"], process=False,
                                   visual=trimesh.visual.TextureVisuals(material=material))
        scene.add_geometry(geometry, node_name=part["name"], geom_name=part["name"])
    _write_scene(scene, path, kind, unit, protect=protect)


def _generator():
    from .. import __version__

    return f"SARWorkbench {__version__}"


def _scene_parts(scene):
    """Each node of a scene as a dict of world-space vertices, faces, UVs, material, colour."""
    import trimesh

    parts = []
    for node in scene.graph.nodes_geometry:
        transform, key = scene.graph[node]
        geometry = scene.geometry[key]
        if not isinstance(geometry, trimesh.Trimesh):
            continue
        vertices = units.apply(np.asarray(transform, dtype=np.float64), geometry.vertices)
        visual = geometry.visual
        uv = getattr(visual, "uv", None)
        uv = np.asarray(uv) if uv is not None and len(uv) == len(vertices) else None
        material = getattr(visual, "material", None)
        color = _main_color(visual)
        if material is None:
            # an OBJ reader keeps the last usemtl for a part that names none: give every part one
            material = trimesh.visual.material.SimpleMaterial(
                name=f"{node}_colour", diffuse=color if color is not None else objfile.DEFAULT_COLOUR)
        parts.append({"name": node, "vertices": vertices, "faces": np.asarray(geometry.faces),
                      "uv": uv, "material": material, "color": color,
                      "material_name": getattr(material, "name", None)})
    return parts


def _main_color(visual):
    """(4,) uint8 RGBA of a part's surface, or None when it has none of its own."""
    material = getattr(visual, "material", None)
    if material is not None:
        for attribute in ("baseColorFactor", "diffuse", "main_color"):
            value = getattr(material, attribute, None)
            if value is not None:
                value = np.asarray(value, dtype=np.float64).ravel()
                if value.max() <= 1.0 and attribute == "baseColorFactor":
                    value = np.round(value * 255)
                return np.clip(np.r_[value, 255][:4], 0, 255).astype(np.uint8)
        return None
    if getattr(visual, "kind", None) in ("face", "vertex"):
        return np.asarray(visual.main_color, dtype=np.uint8)[:4]
    return None


def _shared(geometry, kind):
    """A mesh with one vertex per position for the indexed formats (PLY, OFF) when it carries
    no texture coordinates, so a triangle soup (an STL's) comes out as one surface."""
    import trimesh

    if kind == "stl" or getattr(geometry.visual, "uv", None) is not None:
        return geometry
    points, faces, ids = topology.welded(geometry.vertices, geometry.faces)
    if len(points) == len(geometry.vertices):
        return geometry
    shared = trimesh.Trimesh(points, faces, process=False)
    if getattr(geometry.visual, "kind", None) == "face":
        shared.visual.face_colors = geometry.visual.face_colors
    return shared


def dielectric_materials(scene):
    """Give the scene's OBJ-style materials their glTF form, as dielectrics, in place.

    trimesh turns such a material (OBJ's Kd, Ns, map_Kd) into a PBR one without a metallic
    factor, and glTF's default for that is 1: every viewer would draw OBJ furniture as
    polished metal. OBJ has no metals, so the factor is 0; the name is kept as well.
    """
    import trimesh

    for geometry in scene.geometry.values():
        material = getattr(geometry.visual, "material", None)
        if isinstance(material, trimesh.visual.material.SimpleMaterial):
            pbr = material.to_pbr()
            pbr.metallicFactor = 0.0
            pbr.name = material.name
            geometry.visual.material = pbr


def _glb_with_generator(data):
    """GLB bytes with ``asset.generator`` naming this project, not the library that packed it."""
    from .glb import read_glb, write_glb

    tree, binary = read_glb(data)
    tree.setdefault("asset", {"version": "2.0"})["generator"] = _generator()
    return write_glb(tree, binary)


def _own_texture_names(extras, mtl_name, stem):
    """Texture files named after the output (``stem_name``), references in the MTL to match.

    trimesh names textures after their materials, so two outputs in one folder (a catalogue's
    variants) would overwrite each other's images, or an output beside its input the input's.
    """
    renamed = {name: f"{stem}_{name}" for name in extras if name != mtl_name}
    mtl = _as_bytes(extras.get(mtl_name, b"")).decode("utf-8", errors="replace")
    lines = []
    for line in mtl.splitlines():
        words = line.split()
        if len(words) >= 2 and words[0].lower() != "newmtl" and words[-1] in renamed:
            line = line[: line.rfind(words[-1])] + renamed[words[-1]]
        lines.append(line)
    out = {renamed.get(name, name): blob for name, blob in extras.items() if name != mtl_name}
    if mtl_name in extras:
        out[mtl_name] = ("\n".join(lines) + "\n").encode()
    return out


def _as_bytes(data):
    return data.encode() if isinstance(data, str) else bytes(data)
