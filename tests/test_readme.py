"""README.md runs as written: the command-line block and the Python API block."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")


def section_blocks(title, language):
    """Bodies of the fenced blocks of one language inside a '## title' section."""
    section = README.split(f"## {title}\n", 1)[1].split("\n## ", 1)[0]
    return [m.group(1) for m in re.finditer(rf"^```{language}\n(.*?)^```$", section, flags=re.M | re.S)]


def environment():
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"
    return dict(os.environ, PATH=path, PYTHONPATH=str(ROOT))


@pytest.mark.slow
@pytest.mark.freecad  # the STEP resize is the exact B-rep resize, through FreeCAD's Part
def test_command_line_examples_run_as_written(tmp_path):
    (tmp_path / "tests").symlink_to(ROOT / "tests")
    commands, catalogue = section_blocks("The command line", "sh")
    for line in commands.strip().splitlines():
        run = subprocess.run(["bash", "-c", line], cwd=tmp_path, env=environment(),
                             capture_output=True, encoding="utf-8", timeout=300)
        assert run.returncode == 0 and "Traceback" not in run.stderr, (line, run.stdout, run.stderr)
    run = subprocess.run(["bash", "-c", catalogue], cwd=tmp_path, env=environment(),
                         capture_output=True, encoding="utf-8", timeout=600)
    assert run.returncode == 0 and "Traceback" not in run.stderr, (run.stdout, run.stderr)
    made = tmp_path / "out" / "readme"
    for name in ("sofa.step", "sofa-2600.step", "sofa-2600.stl", "couch.json", "couch-280.obj", "couch.glb",
                 "sofas/manifest.json", "sofas/index.html"):
        assert (made / name).stat().st_size > 0, name
    manifest = json.loads((made / "sofas" / "manifest.json").read_text(encoding="utf-8"))
    assert [v["name"] for v in manifest["variants"]] == ["compact", "standard", "grand"]
    assert all(v["watertight"] for v in manifest["variants"])
    # the truth check's sample: the two sets farthest from the base size, STEP and mesh alike
    checked = [v for v in manifest["variants"] if v["truth_checked"]]
    assert [v["name"] for v in checked] == manifest["truth"]["checked"] == ["compact", "grand"]
    assert all(v["deviation_mm"] < 0.1 and v["step_deviation_mm"] < 0.1 for v in checked)


def test_python_example_runs_as_written(tmp_path):
    [block] = section_blocks("The Python API", "python")
    run = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, env=environment(),
                         capture_output=True, encoding="utf-8", timeout=120)
    assert run.returncode == 0, run.stderr
    first, second = run.stdout.strip().splitlines()
    assert first.startswith("slabs 0.0 [(0.0, 100.0, 1.0, True)]")
    assert "positive" in second


@pytest.mark.slow
def test_parts_example_runs_as_written(tmp_path):
    [block] = section_blocks("Parts and cut lists", "sh")
    run = subprocess.run(["bash", "-ec", block], cwd=tmp_path, env=environment(),
                         capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 0 and "Traceback" not in run.stderr, (run.stdout, run.stderr)
    assert ("\nsection,name,label,material,quantity,length_mm,width_mm,thickness_mm,grain,can_rotate,"
            "band_L1,band_L2,band_W1,band_W2,volume_mm3,is_board,files\n") in run.stdout
    assert "board,top,top,oak veneered board,1,1200.00,450.00,18.00" in run.stdout
    assert "board,door,door L / door R,oak veneered board,2,739.00,575.50,16.00" in run.stdout
