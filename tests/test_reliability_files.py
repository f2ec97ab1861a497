"""Hostile and unlucky input to `sar resize`, `parts`, `check` and `export-runtime`:
every case builds its file here, runs the real command and asserts the exit code, the one line,
that no output or temporary file remains and that the input folder is byte-identical afterwards.
"""

import json
import os
import zipfile

import numpy as np
import pytest
import trimesh

from . import shapes
from .hostile import (deflate_zeros, one_line_error, sar, sar_with_peak_memory, snapshot, temp_files,
                      textured_box, warnings_of, zip_bomb_3mf, zip_bytes)

#: What a `sar` process takes for its imports and a small model (measured: about 150-250 MiB);
#: the hostile files below took 2.75 to 4.3 GiB before they were bounded.
SMALL_PROCESS_MIB = 700


@pytest.fixture
def box_stl(tmp_path):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    path = tmp_path / "in" / "box.stl"
    path.parent.mkdir()
    trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(path)
    return path


@pytest.fixture
def plain_box_stl(tmp_path):
    path = tmp_path / "in" / "plain.stl"
    path.parent.mkdir(exist_ok=True)
    trimesh.creation.box(extents=(100, 50, 30)).export(path)
    return path


def refused_untouched(run, folder, before, code=2):
    """The run failed with one line and left the folder as it was (no output, no temporary)."""
    message = one_line_error(run, code)
    assert snapshot(folder) == before
    assert not temp_files(folder)
    return message


# ------------------------------------------------------------------ data loss


def test_resize_refuses_an_output_whose_mtl_the_input_uses(tmp_path):
    """a.obj uses chair2.mtl; writing chair2.obj beside it would rewrite that MTL."""
    source = textured_box(tmp_path / "r", obj="a.obj", mtl="chair2.mtl")
    before = snapshot(source.parent)
    run = sar("resize", source, "-o", source.parent / "chair2.obj", "--width", 150)
    message = refused_untouched(run, source.parent, before)
    assert "refusing to overwrite" in message and "chair2.mtl" in message


def test_resize_refuses_a_texture_name_the_input_uses(tmp_path):
    """The output's textures are named OUT_material: one the input reads must not be replaced."""
    source = textured_box(tmp_path / "r", texture="wide_wood.png")
    before = snapshot(source.parent)
    run = sar("resize", source, "-o", source.parent / "wide.obj", "--width", 150)
    message = refused_untouched(run, source.parent, before)
    assert "refusing to overwrite" in message and "wide_wood.png" in message


def test_an_output_linked_to_a_file_the_input_uses_is_refused(tmp_path):
    source = textured_box(tmp_path / "r")
    (source.parent / "link.glb").symlink_to("tex.png")
    (source.parent / "link.stl").symlink_to("m.mtl")
    before = snapshot(source.parent)
    run = sar("export-runtime", source, "-o", source.parent / "link.glb")
    assert "refusing to overwrite" in refused_untouched(run, source.parent, before)
    run = sar("resize", source, "-o", source.parent / "link.stl", "--width", 150)
    assert "refusing to overwrite" in refused_untouched(run, source.parent, before)


def test_parts_never_overwrite_the_input(tmp_path, box_stl):
    """An STL's one part is called "part": `sar parts part.stl -o .` would write part.stl."""
    source = box_stl.rename(box_stl.parent / "part.stl")
    before = snapshot(source.parent)
    run = sar("parts", source, "-o", source.parent, "--width", 150)
    assert "refusing to overwrite" in refused_untouched(run, source.parent, before)


def test_step_parts_never_overwrite_the_input(tmp_path):
    """A STEP without product names: its solid is "part 1", its file part-1.step."""
    import cadquery as cq

    folder = tmp_path / "r"
    folder.mkdir()
    source = folder / "part-1.step"
    cq.exporters.export(cq.Workplane().box(100, 50, 30), str(source))
    before = snapshot(folder)
    run = sar("parts", source, "-o", folder)
    assert "refusing to overwrite" in refused_untouched(run, folder, before)


# ------------------------------------------------------------------ files an OBJ names


@pytest.fixture
def hostile_names(tmp_path):
    """Things an MTL or texture name can lead to besides a texture."""
    folder = tmp_path / "r"
    folder.mkdir()
    os.mkfifo(folder / "fifo.mtl")
    (folder / "dir.mtl").mkdir()
    (folder / "zero.mtl").symlink_to("/dev/zero")
    with open(folder / "huge.mtl", "wb") as stream:  # sparse: 3 GiB that take no disk
        stream.truncate(3 << 30)
    (tmp_path / "outside.mtl").write_text("newmtl x\nKd 1 0 0\n")
    return folder


@pytest.mark.parametrize("name, reason", [
    ("/dev/zero", "not inside the model's folder"),
    ("zero.mtl", "not inside the model's folder"),      # a link out of the folder
    ("fifo.mtl", "not a regular file"),
    ("dir.mtl", "not a regular file"),
    ("huge.mtl", "larger than 64 MiB"),
    ("../outside.mtl", "not inside the model's folder"),
])
def test_mtllib_naming_something_else_is_skipped_with_a_warning(hostile_names, tmp_path, name, reason):
    source = textured_box(hostile_names, mtl=None, texture=None, mtl_line=f"mtllib {name}")
    before = snapshot(hostile_names)
    out = tmp_path / "out" / "wide.stl"
    out.parent.mkdir()
    run, peak_mib = sar_with_peak_memory(tmp_path, "resize", source, "-o", out, "--width", 150, timeout=120)
    assert run.returncode == 0, run.stderr
    [warning] = [w for w in warnings_of(run) if "material file" in w]
    assert f"material file {name} is skipped: it is {reason}" in warning
    assert out.is_file() and snapshot(hostile_names) == before
    assert peak_mib < SMALL_PROCESS_MIB


@pytest.mark.parametrize("name, reason", [
    ("/dev/zero", "not inside the model's folder"),
    ("fifo.mtl", "not a regular file"),
    ("huge.mtl", "larger than 1024 MiB"),
])
def test_textures_naming_something_else_are_skipped_with_a_warning(hostile_names, tmp_path, name, reason):
    source = textured_box(hostile_names, mtl="m.mtl", texture=None, texture_line=f"map_Kd {name}")
    before = snapshot(hostile_names)
    out = tmp_path / "out" / "wide.obj"
    out.parent.mkdir()
    run, peak_mib = sar_with_peak_memory(tmp_path, "resize", source, "-o", out, "--width", 150, timeout=120)
    assert run.returncode == 0, run.stderr
    assert any(f"texture {name} named in m.mtl is skipped: it is {reason}" in w for w in warnings_of(run))
    assert out.is_file() and snapshot(hostile_names) == before
    assert peak_mib < SMALL_PROCESS_MIB


@pytest.mark.parametrize("kind", ["fifo", "device"])
def test_an_input_that_is_not_a_regular_file_is_refused_without_reading_it(tmp_path, kind):
    folder = tmp_path / "in"
    folder.mkdir()
    source = folder / "model.obj"
    if kind == "fifo":
        os.mkfifo(source)  # opening it would wait for a writer for ever
    else:
        source.symlink_to("/dev/zero")
    before = snapshot(folder)
    run = sar("analyze", source, timeout=60)
    assert "is not a regular file" in refused_untouched(run, folder, before)


def test_a_missing_texture_is_named_too(tmp_path):
    source = textured_box(tmp_path / "r", texture=None, texture_line="map_Kd gone.png")
    run = sar("analyze", source)
    assert any("texture gone.png named in m.mtl is missing" in w for w in warnings_of(run))


# ------------------------------------------------------------------ bombs and junk


def test_a_3mf_zip_bomb_is_refused_without_unpacking_it(tmp_path):
    """A 2 MiB file whose model part unpacks to 2 GiB (it was read whole: 4.3 GiB)."""
    size = 2 << 30
    bomb = zip_bomb_3mf(size)
    folder = tmp_path / "in"
    folder.mkdir()
    source = folder / "bomb.3mf"
    source.write_bytes(bomb)
    assert len(bomb) < 3 << 20
    with zipfile.ZipFile(source) as archive:  # a real zip to any reader
        assert archive.getinfo("3D/3dmodel.model").file_size == size
    before = snapshot(folder)
    out = tmp_path / "out.stl"
    run, peak_mib = sar_with_peak_memory(tmp_path, "resize", source, "-o", out, "--width", 10)
    message = refused_untouched(run, folder, before)
    assert "refusing to unpack bomb.3mf: its part 3D/3dmodel.model would take 2048 MiB" in message
    assert peak_mib < SMALL_PROCESS_MIB and not out.exists()
    for command in ("check", "analyze"):
        assert "refusing to unpack" in refused_untouched(sar(command, source), folder, before)


def test_a_3mf_member_larger_than_it_says_is_refused(tmp_path):
    """The central directory says 1 kB; the data unpacks to 64 MiB."""
    deflated = deflate_zeros(64 << 20)
    archive = zip_bytes([("3D/3dmodel.model", deflated, 1000, 0)])
    folder = tmp_path / "in"
    folder.mkdir()
    (folder / "liar.3mf").write_bytes(archive)
    before = snapshot(folder)
    run = sar("check", folder / "liar.3mf")
    assert "cannot read liar.3mf as 3MF" in refused_untouched(run, folder, before)


def test_junk_named_step_is_refused_before_it_is_parsed(tmp_path):
    """257 MB that are not STEP at all (OCC took 50 s and 3.9 GB to say so)."""
    folder = tmp_path / "in"
    folder.mkdir()
    junk = folder / "junk.step"
    with open(junk, "wb") as stream:
        stream.write(b"solid not-a-step\n" + os.urandom(4096))
        stream.truncate(257_000_000)
    before = snapshot(folder)
    for out in ("out.step", "out.stl"):
        run, peak_mib = sar_with_peak_memory(tmp_path, "resize", junk, "-o", tmp_path / out, "--width", 10)
        message = refused_untouched(run, folder, before)
        assert "junk.step" in message and "ISO-10303-21 header" in message
        assert peak_mib < SMALL_PROCESS_MIB and not (tmp_path / out).exists()


def test_random_bytes_named_step_exit_2(tmp_path):
    """100 kB of random bytes, with and without a STEP header in front (it was exit 1, an
    "internal error: RuntimeError: FreeCAD exception")."""
    folder = tmp_path / "in"
    folder.mkdir()
    rng = np.random.default_rng(13)
    (folder / "g.step").write_bytes(rng.bytes(100_000))
    (folder / "h.step").write_bytes(b"ISO-10303-21;\nHEADER;\n" + rng.bytes(100_000))
    before = snapshot(folder)
    for name in ("g.step", "h.step"):
        for out in ("g2.step", "g2.stl"):
            run = sar("resize", folder / name, "-o", tmp_path / out, "--width", 10)
            message = refused_untouched(run, folder, before)
            assert message.startswith(f"sar resize: cannot read {name} as STEP")
            assert "internal error" not in message and not (tmp_path / out).exists()
    assert run.stdout == ""  # OCC's own complaint does not reach the terminal either


# ------------------------------------------------------------------ indices, sizes, numbers


@pytest.mark.parametrize("faces", ["f 0 1 2", "f 1/0 2/1 3/1", "f 1 2 3\nf 2 3 0", "f 1//0 2//1 3//1"])
def test_obj_index_zero_is_refused(tmp_path, faces):
    folder = tmp_path / "in"
    folder.mkdir()
    source = folder / "zero.obj"
    source.write_text("v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nvt 0 0\nvn 0 0 1\n" + faces + "\n")
    before = snapshot(folder)
    run = sar("resize", source, "-o", tmp_path / "out.stl", "--width", 20)
    message = refused_untouched(run, folder, before)
    assert "uses index 0 (OBJ indices start at 1)" in message and not (tmp_path / "out.stl").exists()


def test_obj_negative_and_large_indices_still_read(tmp_path):
    """Only 0 is refused: 10, 20 and 100 hold zeros but name vertices; -1 counts from the end."""
    corners = trimesh.creation.box(extents=(100, 50, 30))
    points = np.vstack([corners.vertices + (0, 0, 60 * k) for k in range(13)])  # 104 vertices
    faces = np.vstack([corners.faces + 8 * k for k in range(13)]) + 1
    lines = [f"v {x} {y} {z}" for x, y, z in points] + [f"f {a} {b} {c}" for a, b, c in faces]
    assert any(" 10 " in line or line.endswith(" 100") for line in lines)
    lines.append("f -1 -2 -3")
    source = tmp_path / "many.obj"
    source.write_text("\n".join(lines) + "\n", encoding="utf-8")
    run = sar("resize", source, "-o", tmp_path / "out.stl", "--width", 150)
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize("width, code, fragment", [
    ("1e300", 3, "coordinates that large overflow them"),
    ("1e38", 3, "the features would lose their shape"),
    ("1e-300", 3, "it would come out as 0 mm"),
    ("1e-6", 3, "it would come out as 0 mm"),
    ("inf", 2, "must be a positive, finite number"),
    ("=-1e-300", 2, "must be a positive, finite number"),
])
def test_sizes_a_mesh_file_cannot_hold_are_refused(plain_box_stl, tmp_path, width, code, fragment):
    """A box with sharp edges can shrink to nothing (its minimum width is 0), so only the file's
    32-bit floats bound it; these sizes were written (infinite or zero widths) with exit 0."""
    folder = plain_box_stl.parent
    before = snapshot(folder)
    for ext in ("stl", "glb"):
        out = tmp_path / f"out.{ext}"
        run = sar("resize", plain_box_stl, "-o", out, f"--width{width}" if width[0] == "=" else "--width",
                  *([] if width[0] == "=" else [width]))
        assert fragment in refused_untouched(run, folder, before, code)
        assert not out.exists() and not temp_files(tmp_path)


def test_parts_refuse_sizes_their_files_cannot_hold(plain_box_stl, tmp_path):
    out = tmp_path / "parts"
    run = sar("parts", plain_box_stl, "-o", out, "--width", "1e-300")
    assert "would come out as 0 mm" in one_line_error(run, 3)
    assert not out.exists()


def test_sizes_that_overflow_in_the_unit_conversion_are_refused(box_stl, tmp_path):
    run = sar("resize", box_stl, "-o", tmp_path / "out.stl", "--width", "1e308", "--unit", "m")
    assert "cannot make the width 1e+308 m" in one_line_error(run, 3)
    assert not (tmp_path / "out.stl").exists()


def test_sizes_an_exact_solid_cannot_take_are_refused(tmp_path):
    import cadquery as cq

    folder = tmp_path / "in"
    folder.mkdir()
    source = folder / "box.step"
    cq.exporters.export(cq.Workplane().box(100, 50, 30), str(source))
    before = snapshot(folder)
    for width, fragment in (("1e-6", "it must stay above 1e-05 mm"), ("1e300", "it must stay below")):
        run = sar("resize", source, "-o", tmp_path / "out.step", "--width", width)
        assert fragment in refused_untouched(run, folder, before, 3)
        assert not (tmp_path / "out.step").exists()


def test_out_of_memory_is_an_internal_fault_not_bad_input(box_stl, tmp_path, monkeypatch, capsys):
    """The write of a 20M-triangle STL ran out of memory and said "bad input" (exit 2). Here the
    real command runs in this process and the STL exporter meets numpy's own MemoryError, from an
    allocation no machine grants (``make bench`` runs the real 20M-triangle file under a memory
    limit instead)."""
    from SARWorkbench.cli import main
    from SARWorkbench.io import stlfile

    def records_out_of_memory(vertices, faces):
        return np.empty((20_000_000_000_000,), np.float32)  # raises numpy's _ArrayMemoryError

    monkeypatch.setattr(stlfile, "stl_records", records_out_of_memory)
    before = snapshot(box_stl.parent)
    out = tmp_path / "big.stl"
    code = main(["resize", str(box_stl), "-o", str(out), "--width", "150"])
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip() and not line.startswith("warning: ")]
    assert code == 1 and len(lines) == 1, err
    assert lines[0].startswith("sar resize: out of memory (could not allocate 72.8 TiB)"), lines[0]
    assert "cannot write" not in lines[0] and "internal error" not in lines[0]
    assert not out.exists() and not temp_files(tmp_path) and snapshot(box_stl.parent) == before


# ------------------------------------------------------------------ messages


def gltf_with_buffer(folder, uri):
    """A .gltf whose geometry lives in an external buffer named ``uri``."""
    box = trimesh.creation.box(extents=(100, 50, 30))
    files = trimesh.Scene(box).export(file_type="gltf")
    tree = json.loads(files["model.gltf"])
    first = tree["buffers"][0]["uri"]
    tree["buffers"][0]["uri"] = uri
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        if name.endswith(".bin") and name != first:
            (folder / name).write_bytes(data)
    (folder / "model.gltf").write_text(json.dumps(tree))
    return folder / "model.gltf", files[first]


def test_readers_speak_in_sentences(tmp_path):
    folder = tmp_path / "in"
    source, data = gltf_with_buffer(folder, "missing.bin")
    (tmp_path / "outside.bin").write_bytes(data)
    before = snapshot(folder)
    message = refused_untouched(sar("check", source), folder, before)
    assert "missing.bin" in message and not message.rstrip().endswith(("'missing.bin'", ": missing.bin"))
    assert "Errno" not in message
    source, _ = gltf_with_buffer(folder, "../outside.bin")
    before = snapshot(folder)
    message = refused_untouched(sar("check", source), folder, before)
    assert "not inside the model's folder" in message and "FilePathResolver" not in message
    # a GLB whose buffer view claims more bytes than the buffer has: the reader asserts
    glb = trimesh.Scene(trimesh.creation.box()).export(file_type="glb")
    from SARWorkbench.io.glb import read_glb, write_glb

    tree, binary = read_glb(glb)
    tree["bufferViews"][0]["byteLength"] += 4096
    (folder / "liar.glb").write_bytes(write_glb(tree, binary))
    before = snapshot(folder)
    message = refused_untouched(sar("check", folder / "liar.glb"), folder, before)
    assert "AssertionError" not in message and "liar.glb" in message
