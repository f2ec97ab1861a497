"""The GLB container (glTF 2.0, "GLB File Format Specification"): a JSON chunk and a BIN chunk."""

import json
import os
import struct

import numpy as np

from .errors import FileError

GLB_MAGIC = 0x46546C67  # b"glTF"
CHUNK_JSON = 0x4E4F534A  # b"JSON"
CHUNK_BIN = 0x004E4942  # b"BIN\0"
FLOAT = 5126
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963


def read_glb(data):
    """Split GLB bytes into the JSON tree (dict) and the binary chunk (bytes, b"" if none).

    Raises
    ------
    FileError
        The container is broken: no glTF header, a chunk longer than the file, a JSON chunk that
        is not UTF-8 text, not JSON, nested too deeply or not a JSON object. The message says
        what, in the user's words (the caller adds the file's name).
    """
    data = bytes(data)
    if len(data) < 20 or struct.unpack_from("<I", data, 0)[0] != GLB_MAGIC:
        raise FileError("not a GLB: the data does not start with a glTF header")
    _, version, length = struct.unpack_from("<III", data, 0)
    if version != 2 or length > len(data):
        raise FileError(f"not a GLB 2.0 file (version {version}, {length} of {len(data)} bytes)")
    tree, binary, offset = None, b"", 12
    while offset + 8 <= length:
        size, kind = struct.unpack_from("<II", data, offset)
        if offset + 8 + size > length:
            raise FileError(f"a chunk at byte {offset} says it is {size} bytes long, and the file ends "
                            f"{length - offset - 8} bytes after its start")
        body = data[offset + 8: offset + 8 + size]
        if kind == CHUNK_JSON and tree is None:
            tree = _json_chunk(body)
        elif kind == CHUNK_BIN and not binary:
            binary = body
        offset += 8 + size
    if tree is None:
        raise FileError("not a GLB: no JSON chunk")
    return tree, binary


def check_glb(path):
    """Refuse a GLB file whose header or JSON chunk is broken (as :func:`read_glb` would), reading
    only those: the binary chunk, most of the file, is not read.

    Raises
    ------
    FileError
        Without the file's name (the caller adds it).
    """
    with open(path, "rb") as stream:
        head = stream.read(20)
        size = os.fstat(stream.fileno()).st_size
        if len(head) < 20 or struct.unpack_from("<I", head, 0)[0] != GLB_MAGIC:
            raise FileError("not a GLB: the data does not start with a glTF header")
        _, version, length, chunk, kind = struct.unpack_from("<IIIII", head, 0)
        if version != 2 or length > size:
            raise FileError(f"not a GLB 2.0 file (version {version}, {length} of {size} bytes)")
        if kind != CHUNK_JSON:
            raise FileError("not a GLB: its first chunk is not the JSON chunk")
        if 20 + chunk > length:
            raise FileError(f"its JSON chunk says it is {chunk} bytes long, and the file ends {length - 20} bytes "
                            "after its start")
        _json_chunk(stream.read(chunk))


def _json_chunk(body):
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError as error:
        raise FileError(f"its JSON chunk is not UTF-8 text (byte {error.start} of the chunk)") from None
    try:
        tree = json.loads(text)
    except RecursionError:
        raise FileError("its JSON chunk nests lists or objects too deeply to be a model") from None
    except ValueError as error:  # json.JSONDecodeError
        position = f" at line {error.lineno}, column {error.colno}" if hasattr(error, "lineno") else ""
        raise FileError(f"its JSON chunk is not valid JSON{position} ({getattr(error, 'msg', error)})") from None
    if not isinstance(tree, dict):
        raise FileError(f"its JSON chunk holds a {type(tree).__name__ if tree is not None else 'null'} where a "
                        "glTF object belongs")
    return tree


def write_glb(tree, binary):
    """GLB bytes of a JSON tree and a binary chunk (each padded to 4 bytes, as the spec asks)."""
    text = json.dumps(tree, separators=(",", ":"), allow_nan=False).encode("utf-8")
    text += b" " * (-len(text) % 4)
    binary = bytes(binary) + b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), CHUNK_JSON) + text
    if binary:
        chunks += struct.pack("<II", len(binary), CHUNK_BIN) + binary
    return struct.pack("<III", GLB_MAGIC, 2, 12 + len(chunks)) + chunks


_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
_DTYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32,
           5126: np.float32}


def read_accessor(tree, binary, index):
    """An accessor's data as a (count, components) array (no sparse accessors)."""
    accessor = tree["accessors"][index]
    if "sparse" in accessor:
        raise FileError(f"accessor {index} is sparse, which is not supported here")
    dtype = np.dtype(_DTYPES[accessor["componentType"]])
    width = _COMPONENTS[accessor["type"]]
    count = accessor["count"]
    if "bufferView" not in accessor:
        return np.zeros((count, width), dtype)
    view = tree["bufferViews"][accessor["bufferView"]]
    if view.get("buffer", 0) != 0:
        raise FileError("only GLBs whose data lies in their own binary chunk are supported")
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    stride = view.get("byteStride") or dtype.itemsize * width
    rows = np.ndarray((count, width), dtype, buffer=binary, offset=start,
                      strides=(stride, dtype.itemsize))
    return np.array(rows)


class Appender:
    """Appends float arrays to a GLB's binary chunk as new bufferViews and accessors."""

    def __init__(self, tree, binary):
        self.tree = tree
        self.data = bytearray(binary)
        if tree.get("buffers") and "uri" in tree["buffers"][0]:
            raise FileError("the GLB keeps its data in an external file, not in its binary chunk")

    def add(self, array, kind):
        array = np.ascontiguousarray(array, dtype="<f4")
        self.data += b"\0" * (-len(self.data) % 4)
        views = self.tree.setdefault("bufferViews", [])
        views.append({"buffer": 0, "byteOffset": len(self.data), "byteLength": array.nbytes,
                      "target": ARRAY_BUFFER})
        self.data += array.tobytes()
        accessors = self.tree.setdefault("accessors", [])
        accessors.append({"bufferView": len(views) - 1, "componentType": FLOAT,
                          "count": int(len(array)), "type": kind})
        return len(accessors) - 1

    def finish(self):
        self.data += b"\0" * (-len(self.data) % 4)
        buffers = self.tree.setdefault("buffers", [{}])
        if not buffers:
            buffers.append({})
        buffers[0]["byteLength"] = len(self.data)
        return bytes(self.data)
