"""Read a mesh, scene or STEP file into an :class:`~.asset.Asset`: numpy readers for OBJ, plain GLB and
binary STL, trimesh for the rest, with their parts' names as trimesh gives them."""

import contextlib
import re
import stat
import warnings
from io import BytesIO
from pathlib import Path

import numpy as np

from ..core import Mesh, ResizeError
from . import glbfile, objfile, referenced, stlfile, threemf
from .asset import Asset, LazyScene, Part, _share_arrays
from .errors import FileError
from .glb import check_glb
from .messages import reader_reason
from .names import READ_FORMATS, STEP_FORMATS
from .step import load_step
from .textures import _remember_texture_bytes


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
        return load_step(path)
    if kind == "stl":
        count = stlfile.binary_triangle_count(path, path.stat().st_size)
        if count is not None:
            return _load_binary_stl(path, count)
        problem = stlfile.binary_count_problem(path, path.stat().st_size)
        if problem is not None:
            raise FileError(f"cannot read {path.name} as STL: {problem}")
    if kind == "glb":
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
