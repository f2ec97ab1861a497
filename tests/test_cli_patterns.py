"""`sar analyze` lists rows of congruent parts, `sar resize --patterns` keeps them regular, at
their pitch or stretched, `sar parts` lists the row's new count, and what cannot lay a row out
again says so."""

import json

import numpy as np
import trimesh

from SARWorkbench import io

from .test_cli import one_line_error, sar
from .test_core_patterns import slatted


def slats_obj(tmp_path):
    path = tmp_path / "slats.obj"
    io.write_mesh(slatted(), path)
    return path


def test_analyze_lists_the_row(tmp_path):
    path = slats_obj(tmp_path)
    run = sar("analyze", path)
    assert run.returncode == 0, run.stderr
    assert "pattern: 5 congruent parts at a pitch of 70 mm (each 60 mm, gaps 10 mm)" in run.stdout
    assert "kept regular" in run.stdout
    data = json.loads(sar("analyze", path, "--json").stdout)
    (row,) = data["axes"]["y"]["patterns"]
    assert row["count"] == 5 and row["pitch"] == 70.0 and row["regular"]
    stretched = json.loads(sar("analyze", path, "--json", "--patterns", "stretch").stdout)
    assert not stretched["axes"]["y"]["patterns"][0]["regular"]


def test_resize_by_pitch_writes_more_slats(tmp_path):
    path = slats_obj(tmp_path)
    out = tmp_path / "deeper.obj"
    run = sar("resize", path, "-o", out, "--depth", 540, "--patterns", "pitch")
    assert run.returncode == 0, run.stderr
    scene = trimesh.load(out, force="mesh", process=False)
    assert abs(np.ptp(scene.vertices[:, 1]) - 540.0) < 1e-6
    assert len(scene.split(only_watertight=False)) == 4 + 7  # the frame's four boxes and seven slats
    regular = tmp_path / "regular.obj"
    assert sar("resize", path, "-o", regular, "--depth", 540).returncode == 0
    assert len(trimesh.load(regular, force="mesh", process=False).split(only_watertight=False)) == 4 + 5


def test_what_cannot_copy_elements_refuses_pitch(tmp_path):
    path = slats_obj(tmp_path)
    run = sar("resize", path, "-o", tmp_path / "out.step", "--depth", 540, "--patterns", "pitch")
    one_line_error(run, 2)
    assert "--patterns pitch" in run.stderr


def test_parts_by_pitch_lists_the_new_slats(tmp_path):
    path = slats_obj(tmp_path)
    quantities = {}
    for mode in ("pitch", "regular"):
        run = sar("parts", path, "-o", tmp_path / mode, "--depth", 540, "--patterns", mode, "--json")
        assert run.returncode == 0, run.stderr
        quantities[mode] = sorted(r["quantity"] for r in json.loads(run.stdout)["parts"])
    # as sar resize by pitch writes them: seven slats, or the five kept, beside the frame (its
    # four boxes touch: one piece, welded)
    assert quantities == {"pitch": [1, 7], "regular": [1, 5]}, quantities


def test_the_run_time_keeps_rows_regular_and_says_so(tmp_path):
    path = slats_obj(tmp_path)
    run = sar("export-runtime", path, "-o", tmp_path / "slats.glb", "--patterns", "pitch")
    assert run.returncode == 0, run.stderr
    assert "regular spacing" in run.stderr + run.stdout
