"""The GLB container (glTF 2.0, "GLB File Format Specification"): a JSON chunk and a BIN chunk."""

import json
import struct

from .errors import FileError

GLB_MAGIC = 0x46546C67  # b"glTF"
CHUNK_JSON = 0x4E4F534A  # b"JSON"
CHUNK_BIN = 0x004E4942  # b"BIN\0"


def read_glb(data):
    """Split GLB bytes into the JSON tree (dict) and the binary chunk (bytes, b"" if none)."""
    data = bytes(data)
    if len(data) < 20 or struct.unpack_from("<I", data, 0)[0] != GLB_MAGIC:
        raise FileError("not a GLB: the data does not start with a glTF header")
    _, version, length = struct.unpack_from("<III", data, 0)
    if version != 2 or length > len(data):
        raise FileError(f"not a GLB 2.0 file (version {version}, {length} of {len(data)} bytes)")
    tree, binary, offset = None, b"", 12
    while offset + 8 <= length:
        size, kind = struct.unpack_from("<II", data, offset)
        body = data[offset + 8: offset + 8 + size]
        if kind == CHUNK_JSON and tree is None:
            tree = json.loads(body.decode("utf-8"))
        elif kind == CHUNK_BIN and not binary:
            binary = body
        offset += 8 + size
    if tree is None:
        raise FileError("not a GLB: no JSON chunk")
    return tree, binary


def write_glb(tree, binary):
    """GLB bytes of a JSON tree and a binary chunk (each padded to 4 bytes, as the spec asks)."""
    text = json.dumps(tree, separators=(",", ":"), allow_nan=False).encode("utf-8")
    text += b" " * (-len(text) % 4)
    binary = bytes(binary) + b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), CHUNK_JSON) + text
    if binary:
        chunks += struct.pack("<II", len(binary), CHUNK_BIN) + binary
    return struct.pack("<III", GLB_MAGIC, 2, 12 + len(chunks)) + chunks
