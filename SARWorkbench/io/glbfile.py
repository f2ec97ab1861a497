"""A plain GLB resized in place with numpy: read its positions (and texture coordinates) straight
from the binary chunk, write the file back with only those bytes and their bounds changed, and
each part's normals computed again from its resized triangles.

Everything else the file holds (materials, textures, node names, extras) is kept byte for byte,
with no trimesh import and no re-encoding. "Plain" is what furniture exporters write: one
embedded buffer, triangle primitives with float positions and integer indices, each mesh drawn
by one node, no compression, morph targets, skins or files beside it. Any other GLB returns None
here and goes through trimesh, whose reader says what is wrong with a broken file.
"""

import copy
from dataclasses import dataclass, field

import numpy as np

from ..core.mesh import face_normals
from .glb import FLOAT, read_glb, write_glb

UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT = 5121, 5123, 5125
INDEX_TYPES = {UNSIGNED_BYTE: "<u1", UNSIGNED_SHORT: "<u2", UNSIGNED_INT: "<u4"}
TRIANGLES = 4

#: Attributes that no longer fit resized positions: tangents are dropped (viewers compute them);
#: normals are computed again from the resized triangles (:func:`vertex_normals`).
STALE_ATTRIBUTES = ("TANGENT",)


def vertex_normals(vertices, faces):
    """Unit normals at the vertices: the area-weighted mean of their triangles' normals.

    Where an exporter split a vertex to give a hard edge, the copies keep their own faces'
    normal, so edges stay hard; a vertex no triangle uses gets +z (glTF wants unit normals).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int

    Returns
    -------
    (n, 3) float32
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    normals, areas = face_normals(v, f)
    weighted = normals * areas[:, None]
    out = np.zeros((len(v), 3))
    for corner in range(3):
        np.add.at(out, f[:, corner], weighted)
    length = np.linalg.norm(out, axis=1)
    flat = length <= 0
    out[~flat] /= length[~flat, None]
    out[flat] = (0.0, 0.0, 1.0)
    return out.astype(np.float32)


@dataclass
class PlainGlb:
    """A plain GLB's JSON tree and binary chunk, and where each part's arrays lie in it.

    tree : dict
    binary : bytes
    parts : list of dict
        Per drawn primitive, in the order of the combined mesh: ``node`` (name), ``transform``
        ((4, 4) node to world), ``position`` and ``uv`` (accessor index or None), ``count``
        (vertices) and ``faces`` (triangles).
    """

    tree: dict
    binary: bytes
    parts: list = field(default_factory=list)


class NotPlain(Exception):
    """The GLB needs the general reader."""


def read_plain_glb(data):
    """The combined arrays of a plain GLB, or None when it is not one.

    Parameters
    ----------
    data : bytes
        The whole file.

    Returns
    -------
    None, or (vertices (n, 3) float64 in the world frame, faces (m, 3) int64, uvs (n, 2)
    float64 or None with v counted from the top as trimesh counts it, PlainGlb)

    Raises
    ------
    FileError
        When the container itself is broken (:func:`.glb.read_glb`).
    """
    tree, binary = read_glb(data)
    try:
        return _read(tree, binary)
    except NotPlain:
        return None
    except (KeyError, IndexError, TypeError, ValueError, AttributeError):
        return None  # malformed: the general reader says how


def _read(tree, binary):
    _require(isinstance(tree.get("asset", {}), dict), "an asset object")
    _require(not tree.get("extensionsRequired"), "required extensions")
    _require(not tree.get("skins") and not tree.get("animations"), "skins or animations")
    buffers = tree.get("buffers") or []
    _require(len(buffers) == 1 and "uri" not in buffers[0], "one embedded buffer")
    _require(int(buffers[0]["byteLength"]) <= len(binary), "the buffer fits the chunk")
    _require(all("uri" not in image for image in tree.get("images", [])), "embedded images")
    scenes = tree.get("scenes") or []
    _require(len(scenes) == 1, "one scene")
    nodes, meshes = tree.get("nodes", []), tree.get("meshes", [])
    drawn, seen = [], set()
    # depth first, last root and last child first: the order trimesh's reader gives the parts
    stack = [(int(n), np.eye(4)) for n in scenes[int(tree.get("scene", 0))].get("nodes", [])]
    while stack:
        index, parent = stack.pop()
        _require(index not in seen, "a tree of nodes")
        seen.add(index)
        node = nodes[index]
        transform = parent @ _local_matrix(node)
        if "mesh" in node:
            drawn.append((index, int(node["mesh"]), transform))
        stack.extend((int(c), transform) for c in node.get("children", []))
    _require(len({m for _, m, _ in drawn}) == len(drawn), "each mesh drawn once")
    vertices, faces, uvs, parts, used = [], [], [], [], set()
    count = 0
    for index, mesh_index, transform in drawn:
        for primitive in meshes[mesh_index]["primitives"]:
            _require(primitive.get("mode", TRIANGLES) == TRIANGLES and not primitive.get("targets"),
                     "triangles without morph targets")
            _require(not primitive.get("extensions"), "uncompressed primitives")
            attributes = primitive["attributes"]
            position = int(attributes["POSITION"])
            uv = attributes.get("TEXCOORD_0")
            for accessor in (position, uv):
                _require(accessor is None or accessor not in used, "accessors of their own")
                used.add(accessor)
            local = _accessor(tree, binary, position, FLOAT, "VEC3")
            if "indices" in primitive:
                corners = _accessor(tree, binary, int(primitive["indices"]), None, "SCALAR")
            else:
                corners = np.arange(len(local))
            _require(len(corners) % 3 == 0 and (not len(corners) or int(corners.max()) < len(local)),
                     "whole triangles of its own vertices")
            world = local.astype(np.float64)
            if not np.array_equal(transform, np.eye(4)):
                with np.errstate(all="ignore"):  # Mesh reports non-finite input
                    world = world @ transform[:3, :3].T + transform[:3, 3]
            vertices.append(world)
            faces.append(corners.astype(np.int64).reshape(-1, 3) + count)
            texture = None
            if uv is not None:
                texture = _accessor(tree, binary, int(uv), FLOAT, "VEC2").copy()
                # v from the top, as trimesh gives it (in 32 bits, as it does), then in 64
                texture[:, 1] = np.float32(1.0) - texture[:, 1]
                texture = texture.astype(np.float64)
            uvs.append(texture)
            parts.append({"node": nodes[index].get("name") or f"node_{index}", "transform": transform,
                          "position": position, "uv": None if uv is None else int(uv), "count": len(local),
                          "faces": len(corners) // 3, "faces_local": corners.astype(np.int64).reshape(-1, 3),
                          "primitive": (mesh_index, meshes[mesh_index]["primitives"].index(primitive))})
            count += len(local)
    _require(parts, "a mesh")
    any_uv = any(t is not None for t in uvs)
    uv_all = np.vstack([np.zeros((len(v), 2)) if t is None else t for v, t in zip(vertices, uvs)]) if any_uv else None
    return np.vstack(vertices), np.vstack(faces), uv_all, PlainGlb(tree, binary, parts)


def _require(condition, what):
    if not condition:
        raise NotPlain(what)


def _local_matrix(node):
    if "matrix" in node:
        matrix = np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # column-major
        _require(matrix.shape == (4, 4), "a 4x4 matrix")
        return matrix
    matrix = np.eye(4)
    x, y, z, w = (float(v) for v in node.get("rotation", (0, 0, 0, 1)))
    matrix[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    matrix[:3, :3] *= np.array([float(v) for v in node.get("scale", (1, 1, 1))])
    matrix[:3, 3] = [float(v) for v in node.get("translation", (0, 0, 0))]
    return matrix


def _location(tree, binary, index, component, kind):
    """(offset, count, dtype, width) of an accessor's tightly packed data in the binary chunk."""
    accessor = tree["accessors"][index]
    _require("sparse" not in accessor and not accessor.get("normalized") and "bufferView" in accessor,
             "plain accessors")
    _require(accessor["type"] == kind, f"{kind} data")
    ctype = int(accessor["componentType"])
    if component is not None:
        _require(ctype == component, "float data")
        dtype = "<f4"
    else:
        _require(ctype in INDEX_TYPES, "integer indices")
        dtype = INDEX_TYPES[ctype]
    width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[kind]
    itemsize = np.dtype(dtype).itemsize * width
    view = tree["bufferViews"][int(accessor["bufferView"])]
    _require(int(view.get("buffer", 0)) == 0, "the one buffer")
    _require(view.get("byteStride") in (None, itemsize), "tightly packed data")
    count = int(accessor["count"])
    start = int(view.get("byteOffset", 0)) + int(accessor.get("byteOffset", 0))
    inside = int(accessor.get("byteOffset", 0)) + count * itemsize <= int(view["byteLength"])
    _require(count >= 0 and inside and int(view.get("byteOffset", 0)) + int(view["byteLength"]) <= len(binary),
             "data inside its buffer view")
    _require(start % np.dtype(dtype).itemsize == 0, "aligned data")
    return start, count, dtype, width


def _accessor(tree, binary, index, component, kind):
    start, count, dtype, width = _location(tree, binary, index, component, kind)
    array = np.frombuffer(binary, dtype=dtype, count=count * width, offset=start)
    return array.reshape(count, width) if width > 1 else array


def plain_glb_bytes(model, vertices, uvs, generator):
    """The GLB with new positions (and texture coordinates) in place of the old.

    Parameters
    ----------
    model : PlainGlb
    vertices : (n, 3) float
        World coordinates, in the order :func:`read_plain_glb` gave them.
    uvs : (n, 2) float or None
        Texture coordinates in trimesh's convention, or None to keep the file's.
    generator : str
        Written as ``asset.generator``.
    """
    tree = copy.deepcopy(model.tree)
    binary = np.frombuffer(model.binary, np.uint8).copy()
    start = 0
    for part in model.parts:
        rows = slice(start, start + part["count"])
        start += part["count"]
        world = np.asarray(vertices[rows], dtype=np.float64)
        transform = part["transform"]
        if not np.array_equal(transform, np.eye(4)):
            inverse = np.linalg.inv(transform)
            world = world @ inverse[:3, :3].T + inverse[:3, 3]
        with np.errstate(all="ignore"):
            local = world.astype(np.float32)
        _put(tree, binary, part["position"], local, "VEC3", bounds=True)
        if uvs is not None and part["uv"] is not None:
            texture = np.array(uvs[rows], dtype=np.float64)
            texture[:, 1] = 1.0 - texture[:, 1]
            _put(tree, binary, part["uv"], texture.astype(np.float32), "VEC2",
                 bounds="min" in tree["accessors"][part["uv"]])
    for mesh in tree.get("meshes", []):
        for primitive in mesh["primitives"]:
            for name in STALE_ATTRIBUTES:
                primitive["attributes"].pop(name, None)
    tree.setdefault("asset", {"version": "2.0"})["generator"] = generator
    return _with_normals(tree, binary.tobytes(), model, vertices)


def _with_normals(tree, binary, model, vertices):
    """The GLB with each part's normals computed again from its resized triangles: written over
    the file's own (same count and layout) where it has them, appended where it has none."""
    start, extra = 0, []
    tail = len(binary) + (-len(binary)) % 4
    for part in model.parts:
        rows = slice(start, start + part["count"])
        start += part["count"]
        primitive = part.get("primitive")
        if primitive is None or part.get("faces_local") is None:
            continue
        world = np.asarray(vertices[rows], dtype=np.float64)
        normals = vertex_normals(world, part["faces_local"])
        linear = part["transform"][:3, :3]
        if not np.array_equal(linear, np.eye(3)):
            # world normals into the node's frame: a node's M takes normals by M^-T, so back by M^T
            local = normals.astype(np.float64) @ linear
            normals = (local / np.linalg.norm(local, axis=1)[:, None]).astype(np.float32)
        attributes = tree["meshes"][primitive[0]]["primitives"][primitive[1]]["attributes"]
        data = np.ascontiguousarray(normals, dtype="<f4").tobytes()
        offset = tail + sum(len(d) for d in extra)
        extra.append(data)
        tree.setdefault("bufferViews", []).append({"buffer": 0, "byteOffset": offset, "byteLength": len(data)})
        tree.setdefault("accessors", []).append({"componentType": FLOAT, "type": "VEC3", "count": len(normals),
                                                 "bufferView": len(tree["bufferViews"]) - 1,
                                                 "max": normals.max(axis=0).tolist(),
                                                 "min": normals.min(axis=0).tolist()})
        attributes["NORMAL"] = len(tree["accessors"]) - 1
    if not extra:
        return write_glb(tree, binary)
    binary = binary + b"\0" * (tail - len(binary)) + b"".join(extra)
    tree["buffers"][0]["byteLength"] = len(binary)
    return write_glb(tree, binary)


def mesh_glb_bytes(vertices, faces, name, generator, color=None):
    """A GLB of one mesh drawn by one node, with its vertex normals, laid out as trimesh's
    exporter lays it out with ``include_normals``, without importing trimesh.

    Parameters
    ----------
    vertices : (n, 3) float
        In the file's frame (metres, y up: :func:`SARWorkbench.io.units.output_frame`).
    faces : (m, 3) int
    name : str
        The node's and the mesh's name.
    generator : str
        Written as ``asset.generator``.
    color : (4,) uint8, optional
        RGBA, written as every vertex's ``COLOR_0`` (as trimesh writes face colours).
    """
    indices = np.ascontiguousarray(faces, dtype="<u4").ravel()
    positions = np.asarray(vertices, dtype="<f4")
    normals = vertex_normals(vertices, faces)
    views = [indices.tobytes(), positions.tobytes(), normals.astype("<f4").tobytes()]
    accessors = [
        {"componentType": UNSIGNED_INT, "type": "SCALAR", "bufferView": 0, "count": len(indices),
         "max": [int(indices.max())] if len(indices) else [0], "min": [int(indices.min())] if len(indices) else [0]},
        {"componentType": FLOAT, "type": "VEC3", "byteOffset": 0, "bufferView": 1, "count": len(positions),
         "max": positions.max(axis=0).tolist(), "min": positions.min(axis=0).tolist()},
        {"componentType": FLOAT, "type": "VEC3", "byteOffset": 0, "bufferView": 2, "count": len(normals),
         "max": normals.max(axis=0).tolist(), "min": normals.min(axis=0).tolist()},
    ]
    attributes = {"POSITION": 1, "NORMAL": 2}
    if color is not None:
        rgba = np.asarray(color, dtype=np.uint8).ravel()[:4].tolist()
        views.append(np.tile(np.asarray(rgba, np.uint8), (len(positions), 1)).tobytes())
        accessors.append({"componentType": UNSIGNED_BYTE, "normalized": True, "type": "VEC4", "byteOffset": 0,
                          "bufferView": 3, "count": len(positions), "max": rgba, "min": rgba})
        attributes["COLOR_0"] = 3
    offsets = np.cumsum([0] + [len(v) for v in views])
    tree = {
        "scene": 0, "scenes": [{"nodes": [0]}], "asset": {"version": "2.0", "generator": generator},
        "accessors": accessors,
        "meshes": [{"name": name, "extras": {}, "primitives": [{"attributes": attributes, "indices": 0, "mode": TRIANGLES}]}],
        "nodes": [{"name": name, "mesh": 0}],
        "buffers": [{"byteLength": int(offsets[-1])}],
        "bufferViews": [{"buffer": 0, "byteOffset": int(offsets[k]), "byteLength": len(v)} for k, v in enumerate(views)],
    }
    return write_glb(tree, b"".join(views))


def _put(tree, binary, index, values, kind, bounds):
    start, count, dtype, width = _location(tree, binary, index, FLOAT, kind)
    binary[start: start + values.nbytes] = values.view(np.uint8).ravel()
    if bounds and count:
        accessor = tree["accessors"][index]
        accessor["min"] = values.min(axis=0).tolist()
        accessor["max"] = values.max(axis=0).tolist()
