"""The library layer: the use cases on paths, as the CLI, the catalogue and scripts call them."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from SARWorkbench import io, ops
from SARWorkbench.core import ResizeError

from . import shapes

DATA = Path(__file__).parent / "data" / "corpus"
COUCH = DATA / "couch2" / "couch2.obj"


def test_resize_file_returns_a_report_and_prints_nothing(tmp_path, capsys):
    steps = []
    report = ops.resize_file(COUCH, tmp_path / "couch.obj", up="y", unit="cm", width=250, status=steps.append)
    assert capsys.readouterr() == ("", "")
    assert steps[0] == "reading couch2.obj" and steps[-1] == "writing couch.obj"
    assert report.names == ("width", "height", "depth") and report.resized == (True, False, False)
    assert report.size_after[0] == pytest.approx(250, abs=1e-6)
    assert report.size_after[1:] == pytest.approx(report.size_before[1:], abs=1e-9)
    written = io.load(tmp_path / "couch.obj").mesh.vertices
    assert np.ptp(written[:, 0]) == pytest.approx(250, abs=1e-4)
    assert report.to_dict()["size_after"]["width"] == report.size_after[0]


@pytest.mark.parametrize("typed", ["2.5m", "2500mm", "250 cm", f"{2500 / 25.4!r}in"])
def test_a_size_with_its_unit_is_the_same_resize(tmp_path, typed):
    plain = ops.resize_file(COUCH, tmp_path / "cm.stl", up="y", unit="cm", width=250)
    with_unit = ops.resize_file(COUCH, tmp_path / "typed.stl", up="y", unit="cm", width=typed)
    assert with_unit.size_after == pytest.approx(plain.size_after, abs=1e-9)
    assert (tmp_path / "typed.stl").read_bytes() == (tmp_path / "cm.stl").read_bytes()


def test_a_bare_size_out_of_scale_gets_the_reading_it_probably_meant(tmp_path):
    glb = tmp_path / "box.glb"  # glTF states metres: a 2.2 m wide box
    io.write_mesh(shapes.rounded_box(2200, 900, 800, 40), glb, unit="mm")
    found = ops.analyze_file(glb)
    assert found.unit == "m" and np.ptp(found.asset.mesh.vertices, axis=0)[0] == pytest.approx(2.2, rel=1e-6)
    with pytest.raises(ResizeError) as error:
        ops.resize_file(glb, tmp_path / "out.glb", width=2600)
    assert not error.value.unreachable  # bad input (exit 2), not a size the model cannot reach
    assert "the model is 2.2 m wide" in str(error.value) and "did you mean 2.6 or 2600mm?" in str(error.value)
    assert not (tmp_path / "out.glb").exists()
    report = ops.resize_file(glb, tmp_path / "out.glb", width="2600mm")
    assert report.size_after[0] == pytest.approx(2.6, abs=1e-6)


def test_a_refusal_names_the_size_in_the_users_unit(tmp_path):
    minimum = ops.analyze_file(COUCH, up="y", unit="cm").analysis.axis("y").min_extent
    with pytest.raises(ResizeError) as error:
        ops.resize_file(COUCH, tmp_path / "x.obj", up="y", unit="cm", height="10mm")
    refusal = error.value
    assert refusal.unreachable and refusal.axis == 1 and refusal.reason == "protected"
    assert str(refusal) == (f"cannot make the height 1 cm: it must stay above {minimum:.6g} cm "
                            "(protected features take that much)")


def test_check_and_analyze_file(tmp_path):
    stl = tmp_path / "box.stl"
    io.write_mesh(shapes.rounded_box(), stl)
    report = ops.check_file(stl)
    assert report["is_watertight"] and report["unit"] == "mm" and report["input"] == str(stl)
    found = ops.analyze_file(stl)
    assert found.unit == "mm" and not found.unit_stated and found.unit_note
    assert found.to_dict()["extents"] == pytest.approx([100, 50, 30], abs=1e-3)


def test_the_command_line_takes_sizes_with_units(tmp_path):
    glb = tmp_path / "box.glb"
    io.write_mesh(shapes.rounded_box(2200, 900, 800, 40), glb, unit="mm")
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(glb), "-o", str(tmp_path / "o.glb"),
                          "--width", "2600"], capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert "did you mean 2.6 or 2600mm?" in run.stderr
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(glb), "-o", str(tmp_path / "o.glb"),
                          "--width", "2600mm", "--depth", "1m"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    extents = np.ptp(io.load(tmp_path / "o.glb").mesh.vertices, axis=0)
    assert extents[0] == pytest.approx(2.6, abs=1e-6) and extents[2] == pytest.approx(1.0, abs=1e-6)


def test_a_refused_shrink_says_which_unit_a_bare_size_probably_meant(tmp_path):
    stl = tmp_path / "box.stl"  # an STL states no unit: mm; 30 for a 1000 mm wide box means 30 cm?
    io.write_mesh(shapes.rounded_box(1000, 400, 300, 100), stl)
    with pytest.raises(ResizeError) as error:
        ops.resize_file(stl, tmp_path / "out.stl", width=30)
    message = str(error.value)
    assert error.value.unreachable and message.startswith("cannot make the width 30 mm: it must stay above")
    assert message.endswith("the model is 1000 mm wide and bare sizes are in mm, the file's unit; "
                            "did you mean 300 or 30cm?")
    with pytest.raises(ResizeError) as error:  # a unit the user chose is taken as meant
        ops.resize_file(stl, tmp_path / "out.stl", width=30, unit="mm")
    assert "did you mean" not in str(error.value)
