"""The `sar` command line as users run it: real processes, real files, every bad input."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from . import shapes

DATA = Path(__file__).parent / "data" / "corpus"
COUCH = DATA / "couch2" / "couch2.obj"


def sar(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "SARWorkbench", *map(str, args)],
                          capture_output=True, encoding="utf-8", timeout=120, cwd=cwd)


def one_line_error(run, code):
    assert run.returncode == code, (run.returncode, run.stdout, run.stderr)
    assert "Traceback" not in run.stderr
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, run.stderr
    return lines[-1]


@pytest.fixture
def box_stl(tmp_path):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    path = tmp_path / "box.stl"
    trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(path)
    return path


def test_help_teaches():
    run = sar("--help")
    assert run.returncode == 0
    for word in ("analyze", "resize", "check", "examples", "--up y", "Exit codes"):
        assert word in run.stdout
    run = sar("resize", "--help")
    assert "--anchor" in run.stdout and "exit code 3" in run.stdout


def test_analyze_table_and_json():
    run = sar("analyze", COUCH, "--up", "y")
    assert run.returncode == 0, run.stderr
    assert "width (x)" in run.stdout and "height (y)" in run.stdout and "depth (z)" in run.stdout
    run = sar("analyze", COUCH, "--up", "y", "--json")
    data = json.loads(run.stdout)
    assert data["sizes"] == {"width": "x", "height": "y", "depth": "z"}
    x = data["axes"]["x"]
    assert x["strategy"] == "slabs" and x["min_extent"] < x["extent"]
    assert sum(s["ratio"] for s in x["slabs"] if s["active"]) == pytest.approx(1.0)


def test_resize_real_model_keeps_parts_and_reports(tmp_path):
    out = tmp_path / "wide.obj"
    run = sar("resize", COUCH, "-o", out, "--up", "y", "--width", 300, "--depth", 180,
              "--anchor", "center", "--json")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert report["size_after"]["width"] == pytest.approx(300, abs=1e-6)
    assert report["size_after"]["depth"] == pytest.approx(180, abs=1e-6)
    assert report["size_after"]["height"] == pytest.approx(report["size_before"]["height"])
    back = trimesh.load_scene(out, process=False)
    assert len(back.geometry) >= 1
    np.testing.assert_allclose(back.extents[[0, 2]], (300, 180), atol=1e-4)


@pytest.mark.parametrize("ext", ["stl", "ply", "off", "glb", "3mf", "obj"])
def test_resize_writes_every_format_watertight(box_stl, tmp_path, ext):
    out = tmp_path / f"out.{ext}"
    run = sar("resize", box_stl, "-o", out, "--width", 180, "--height", 45)
    assert run.returncode == 0, run.stderr
    check = json.loads(sar("check", out, "--json").stdout)
    assert check["is_watertight"], check
    assert check["num_parts"] == 1 and check["genus"] == 0


def test_check_reports_volume(box_stl):
    run = sar("check", box_stl)
    assert run.returncode == 0 and "watertight" in run.stdout and "genus 0" in run.stdout
    data = json.loads(sar("check", box_stl, "--json").stdout)
    # box with rounded edges: 100 x 50 x 30 minus the rounding, a little less than the box
    assert 100 * 50 * 30 * 0.95 < data["volume"] < 100 * 50 * 30
    run = sar("check", DATA / "bedsideTable2" / "bedsideTable2.obj", "--json")
    data = json.loads(run.stdout)
    assert data["is_watertight"] is False and data["status"] == "NotManifold"


def test_unreachable_size_exits_3_naming_the_minimum(box_stl, tmp_path):
    out = tmp_path / "small.stl"
    run = sar("resize", box_stl, "-o", out, "--width", 8)
    message = one_line_error(run, 3)
    assert "above 10" in message
    assert not out.exists()


def _write(path, data):
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return path


BAD_FILES = {
    "empty.obj": "",
    "garbage.stl": bytes(range(256)) * 3,
    "garbage.obj": "this is not\na mesh at all\n",
    "truncated.stl": b"\0" * 80 + (1000).to_bytes(4, "little") + b"\1" * 120,
    "nan.obj": "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n",
    "inf.obj": "v 0 0 0\nv 1 0 0\nv inf 1 0\nf 1 2 3\n",
    "range.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    "points.ply": "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n0 0 0\n",
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_files_exit_2_with_one_line_and_no_output(tmp_path, name):
    source = _write(tmp_path / name, BAD_FILES[name])
    before = source.read_bytes()
    out = tmp_path / "out.stl"
    run = sar("resize", source, "-o", out, "--width", 10)
    message = one_line_error(run, 2)
    assert source.name in message or "no triangles" in message or "empty" in message
    assert not out.exists()
    assert source.read_bytes() == before
    for command in ("analyze", "check"):
        one_line_error(sar(command, source), 2)


def test_degenerate_triangles_are_fine(tmp_path):
    text = "v 0 0 0\nv 10 0 0\nv 10 5 0\nv 0 5 0\nv 5 0 0\nf 1 2 3\nf 1 3 4\nf 1 5 2\n"
    source = _write(tmp_path / "flat.obj", text)
    run = sar("resize", source, "-o", tmp_path / "out.obj", "--width", 20)
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize("args, fragment", [
    (["--width", "-5"], "positive"), (["--width", "0"], "positive"), (["--width", "abc"], "not a size"),
    (["--width", "nan"], "positive"), ([], "at least one of"), (["--anchor", "left", "--width", "5"], "invalid choice"),
])
def test_bad_sizes_exit_2(box_stl, tmp_path, args, fragment):
    out = tmp_path / "out.stl"
    run = sar("resize", box_stl, "-o", out, *args)
    assert fragment in one_line_error(run, 2)
    assert not out.exists()


def test_unknown_formats_missing_input_same_path_and_unwritable(box_stl, tmp_path):
    message = one_line_error(sar("resize", box_stl, "-o", tmp_path / "out.xyz", "--width", 150), 2)
    assert "unknown format .xyz" in message
    message = one_line_error(sar("analyze", tmp_path / "model.dwg"), 2)
    assert "unknown format .dwg" in message
    message = one_line_error(sar("analyze", tmp_path / "missing.obj"), 2)
    assert "no such file" in message
    before = box_stl.read_bytes()
    message = one_line_error(sar("resize", box_stl, "-o", box_stl, "--width", 150), 2)
    assert "refusing to overwrite the input" in message and box_stl.read_bytes() == before
    message = one_line_error(sar("resize", box_stl, "-o", tmp_path / "nope" / "out.stl", "--width", 150), 2)
    assert "does not exist" in message
    message = one_line_error(sar("resize", box_stl, "-o", "/proc/sar-out.stl", "--width", 150), 2)
    assert "cannot write" in message
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_outputs_in_one_folder_keep_their_own_textures(tmp_path):
    """Two textured OBJ variants written side by side must not share (overwrite) images."""
    source = DATA / "chair2" / "chair2.obj"
    out = tmp_path / "variants"
    out.mkdir()
    for name, width in (("narrow", 40), ("wide", 60)):
        run = sar("resize", source, "-o", out / f"{name}.obj", "--up", "y", "--width", width)
        assert run.returncode == 0, run.stderr
    images = sorted(p.name for p in out.iterdir() if p.suffix.lower() in (".png", ".jpg", ".jpeg"))
    assert images and all(p.startswith(("narrow_", "wide_")) for p in images), images
    for name in ("narrow", "wide"):
        mtl = (out / f"{name}.mtl").read_text(encoding="utf-8")
        for line in mtl.splitlines():
            if line.split() and line.split()[0].startswith("map_"):
                assert line.split()[-1].startswith(f"{name}_") and (out / line.split()[-1]).exists()


def test_output_that_is_a_folder_leaves_nothing_behind(tmp_path):
    folder = tmp_path / "dir.obj"
    folder.mkdir()
    run = sar("resize", DATA / "chair2" / "chair2.obj", "-o", folder, "--up", "y", "--width", 50)
    assert "it is a folder" in one_line_error(run, 2)
    assert [p.name for p in tmp_path.iterdir()] == ["dir.obj"] and not list(folder.iterdir())


def test_refusals_speak_the_users_words(tmp_path):
    run = sar("resize", COUCH, "-o", "/tmp/never-written.obj", "--up", "y", "--height", 1, "--unit", "cm")
    message = one_line_error(run, 3)
    minimum = json.loads(sar("analyze", COUCH, "--up", "y", "--json").stdout)["axes"]["y"]["min_extent"]
    assert message.startswith("sar resize: cannot make the height 1 cm:") and f"above {minimum:.6g} cm" in message
    # a file that states its unit (3MF: mm), sizes typed in cm: the refusal speaks cm
    from SARWorkbench import io

    box = tmp_path / "box.3mf"
    io.write_mesh(shapes.rounded_box(100, 50, 30, 5), box)
    run = sar("resize", box, "-o", tmp_path / "out.3mf", "--width", "0.5", "--unit", "cm")
    assert "cannot make the width 0.5 cm: it must stay above 1 cm" in one_line_error(run, 3)


def test_usage_errors_are_one_line(box_stl):
    for args in (["resize", box_stl], ["resize", box_stl, "-o", "x.stl", "--width", "abc"], ["frobnicate"]):
        message = one_line_error(sar(*args), 2)
        assert "--help" in message


def test_export_runtime_bad_outputs_exit_2(tmp_path):
    for target, fragment in ((tmp_path / "none" / "x.glb", "does not exist"), ("/proc/x.glb", "cannot write"),
                             (tmp_path, "GLB")):
        run = sar("export-runtime", COUCH, "-o", target, "--up", "y")
        assert fragment in one_line_error(run, 2)


def test_step_output_onto_its_input_is_refused(tmp_path):
    import cadquery as cq

    path = tmp_path / "box.step"
    cq.exporters.export(cq.Workplane().box(100, 50, 30).edges().fillet(5), str(path))
    before = path.read_bytes()
    assert "refusing to overwrite the input" in one_line_error(
        sar("resize", path, "-o", path, "--width", 150), 2)
    assert path.read_bytes() == before
    assert "does not exist" in one_line_error(sar("resize", path, "-o", tmp_path / "no" / "b.step", "--width", 150), 2)
