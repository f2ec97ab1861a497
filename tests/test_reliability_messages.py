"""Bad input is bad input (exit 2, never "internal error"), and its one line names the file, the
line or record where it can, and what is wrong in the user's words: never a phrasing of Python's,
numpy's or a library's internals (FORBIDDEN)."""

import json
import struct
import zipfile

import pytest
import trimesh

from .hostile import RELS, run_here, snapshot

#: What the messages said before, speaking Python or a library; none may reach the user.
FORBIDDEN = ("not enough values to unpack", "too many values to unpack", "invalid literal for int()",
             "cannot reshape array", "object has no attribute", "PLY is unexpected length", "XML_PARSE_HUGE",
             "could not be read to its end", "indices must be integers", "codec can't decode", "Traceback",
             "out of bounds for axis", "internal error", "Error:", "Exceeds the limit", "set_int_max_str_digits",
             "holds no triangles", "must be an (n, 3) array")


def _glb(json_bytes, binary, extra=0):
    from SARWorkbench.io.glb import CHUNK_BIN, CHUNK_JSON, GLB_MAGIC

    text = json_bytes + b" " * (-len(json_bytes) % 4)
    chunks = (struct.pack("<II", len(text) + extra, CHUNK_JSON) + text
              + struct.pack("<II", len(binary), CHUNK_BIN) + binary)
    return struct.pack("<III", GLB_MAGIC, 2, 12 + len(chunks)) + chunks


def _3mf(model):
    import io

    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("_rels/.rels", RELS)
        archive.writestr("3D/3dmodel.model", model)
    return out.getvalue()


def hostile_files():
    """(name, bytes, what the message must say) of files each broken in one way."""
    from SARWorkbench.io.glb import read_glb

    box = trimesh.creation.box(extents=(100, 50, 30))
    tree, binary = read_glb(trimesh.Scene(box).export(file_type="glb"))
    good_json = json.dumps(tree).encode()
    ply = box.export(file_type="ply")
    stl = box.export(file_type="stl")
    model_head = (b'<?xml version="1.0"?><model unit="millimeter" xmlns="http://schemas.microsoft.com/'
                  b'3dmanufacturing/core/2015/02">')
    return [
        ("not_utf8.glb", _glb(b'{"asset": "\xff\xfe"}', binary), "not UTF-8 text"),
        ("not_json.glb", _glb(b'{"asset": ', binary), "not valid JSON at line 1, column 13"),
        ("deep.glb", _glb(b"[" * 100_000 + b"]" * 100_000, binary), "nests lists or objects too deeply"),
        ("chunk.glb", _glb(good_json, binary, extra=10 ** 6), "says it is 1000"),
        ("list.glb", _glb(b"[1, 2]", binary), "holds a list where a glTF object belongs"),
        ("meshes.glb", _glb(json.dumps({**tree, "meshes": [[]]}).encode(), binary), "structure is not that"),
        ("abc.ply", ply.replace(b"element vertex 8", b"element vertex abc"), "text where a whole number"),
        ("huge.ply", ply.replace(b"element vertex 8", b"element vertex 2147483647"), "shorter or longer"),
        ("short.ply", ply[:-40], "shorter or longer than its header says"),
        ("count0.stl", stl[:80] + struct.pack("<I", 0) + stl[84:], "says it holds 0 triangles, and its 684 bytes "
                                                                   "hold 12"),
        ("count13.stl", stl[:80] + struct.pack("<I", 13) + stl[84:], "says it holds 13 triangles"),
        ("text.stl", box.export(file_type="stl_ascii").replace("vertex", "vertex abc", 1).encode(),
         "text where a number belongs"),
        ("deep.3mf", _3mf(model_head + b"<resources>" + b"<a>" * 300 + b"</a>" * 300 + b"</resources><build/></model>"),
         "nests too deeply"),
        ("text.3mf", _3mf(model_head + b'<metadata name="x">' + b"x" * (12 << 20) + b"</metadata><resources/><build/>"
                          b"</model>"), "holds a text too long"),
        ("broken.3mf", _3mf(b"<model><<<"), "not well-formed XML (line 1, column 9)"),
        ("short_v.obj", b"v 1\nv 0 0 0\nv 1 0 0\nf 1 2 3\n", "vertices do not have three coordinates"),
        ("abc.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf abc 2 3\n", "text where a number belongs"),
        ("big.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2147483648 2 3\n",
         "line 5 uses index 2147483648, more than any file holds"),
        ("bigger.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n",
         "line 4 uses index 99999999999999999999"),
        ("four.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n# more\nf 1 2 4\n",
         "line 6 names vertex 4, and the file holds 3 vertices"),
    ]


CASES = hostile_files()


@pytest.mark.parametrize("name, data, fragment", CASES, ids=[c[0] for c in CASES])
def test_broken_files_are_bad_input_in_the_users_words(tmp_path, capsys, name, data, fragment):
    folder = tmp_path / "in"
    folder.mkdir()
    (folder / name).write_bytes(data)
    before = snapshot(folder)
    out = tmp_path / ("out.glb" if name.endswith(".glb") else "out.stl")
    for args in (("check", folder / name), ("resize", folder / name, "-o", out, "--width", 150)):
        code, _, err = run_here(capsys, *args)
        lines = [line for line in err.splitlines() if line.strip() and not line.startswith("warning: ")]
        assert code == 2 and len(lines) == 1, (args, code, err)
        assert name in lines[0] and fragment in lines[0], lines[0]
        assert not [phrase for phrase in FORBIDDEN if phrase in lines[0]], lines[0]
    assert snapshot(folder) == before and not out.exists()


def test_every_internal_phrasing_is_said_in_the_users_words():
    from SARWorkbench.io.messages import INTERNAL_PHRASINGS, plain_reason

    for phrase, meaning in INTERNAL_PHRASINGS:
        said = plain_reason(f"something: {phrase} (42)", "ply")
        assert phrase not in said and meaning in said and said.startswith("it is not a valid PLY file")
    assert set(FORBIDDEN) >= {"not enough values to unpack", "invalid literal for int()", "cannot reshape array",
                              "object has no attribute", "XML_PARSE_HUGE"}


def test_huge_numbers_are_bad_input_shown_short(tmp_path, capsys):
    """A width of 5 000 digits: on the command line, and in a parameter-set file (Python refuses
    to read integers that long: it was an internal error)."""
    box = tmp_path / "box.stl"
    trimesh.creation.box(extents=(100, 50, 30)).export(box)
    digits = "9" * 5000
    code, _, err = run_here(capsys, "resize", box, "-o", tmp_path / "o.stl", "--width", digits)
    assert code == 2 and "(5000 characters)" in err and len(err) < 300, err
    sets = tmp_path / "sets.json"
    sets.write_text('{"fileFormatVersion": "1", "parameterSets": {"a": {"width": ' + digits + "}}}")
    code, _, err = run_here(capsys, "catalogue", box, "-p", sets, "-o", tmp_path / "cat", "--formats", "stl")
    assert code == 2 and "sets.json: holds a number too long" in err, err
    assert not [phrase for phrase in FORBIDDEN if phrase in err], err
