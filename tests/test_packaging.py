"""`pip install sarworkbench` (here: the wheel of this checkout) gives a working command line.

A wheel is built from a copy of the package's sources and installed with its declared
dependencies only (no extras) into a fresh virtual environment, pinned by requirements.lock;
there every mesh format is read and written, and the commands that need an extra say which
one, in one line.
"""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
COUCH = ROOT / "tests" / "data" / "corpus" / "couch2" / "couch2.obj"

pytestmark = pytest.mark.slow


def run(*args, cwd=None, timeout=600):
    return subprocess.run([str(a) for a in args], capture_output=True, encoding="utf-8", timeout=timeout, cwd=cwd)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    source = tmp_path_factory.mktemp("source")
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, source / name)
    for package in ("SARWorkbench", "pipeline"):
        shutil.copytree(ROOT / package, source / package, ignore=shutil.ignore_patterns("__pycache__"))
    out = tmp_path_factory.mktemp("wheel")
    build = run(sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", out, source)
    assert build.returncode == 0, build.stderr[-2000:]
    (path,) = out.glob("sarworkbench-*.whl")
    return path


@pytest.fixture(scope="module")
def venv(wheel, tmp_path_factory):
    folder = tmp_path_factory.mktemp("venv")
    assert run(sys.executable, "-m", "venv", folder).returncode == 0
    install = run(folder / "bin" / "pip", "install", "-q", "-c", ROOT / "requirements.lock", wheel)
    assert install.returncode == 0, install.stderr[-2000:]
    return folder


def test_the_wheel_holds_the_package_its_icons_and_the_command(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    icons = {Path(n).name for n in names if n.startswith("SARWorkbench/freecad/gui/icons/")}
    assert icons == {p.name for p in (ROOT / "SARWorkbench" / "freecad" / "gui" / "icons").glob("*.svg")}
    assert "SARWorkbench/freecad/gui/preferences.ui" in names
    assert "SARWorkbench/cli/__init__.py" in names and "pipeline/families/sofa.py" in names
    assert not [n for n in names if n.startswith("tests/")]
    metadata = zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith("METADATA"))).decode()
    for extra in ("pipeline", "cluster", "all"):
        assert f"Provides-Extra: {extra}" in metadata
    assert "License-Expression: LGPL-2.1-or-later" in metadata
    licence = next(n for n in names if n.endswith(".dist-info/licenses/LICENSE"))
    assert zipfile.ZipFile(wheel).read(licence) == (ROOT / "LICENSE").read_bytes()
    entry_points = zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith("entry_points.txt"))).decode()
    assert "sar = SARWorkbench.cli:main" in entry_points


def test_without_extras_the_files_work(venv, tmp_path):
    sar = venv / "bin" / "sar"
    assert run(venv / "bin" / "python", "-c", "import cadquery").returncode != 0, "no extra installed"
    for fmt in ("stl", "obj", "3mf", "glb", "ply", "off"):
        out = tmp_path / f"couch.{fmt}"
        done = run(sar, "resize", COUCH, "--up", "y", "--unit", "cm", "--width", "300", "-o", out)
        assert done.returncode == 0, (fmt, done.stderr)
        check = run(sar, "check", out, "--json")
        assert check.returncode == 0, (fmt, check.stderr)
    done = run(sar, "export-runtime", COUCH, "--up", "y", "-o", tmp_path / "couch.glb")
    assert done.returncode == 0, done.stderr
    assert run(sar, "completion", "bash").stdout.startswith("# bash completion for sar")


@pytest.mark.parametrize("args, hint", [
    (["families"], "pip install 'sarworkbench[pipeline]'"),
    (["generate", "sofa", "-o", "sofa.stl"], "pip install 'sarworkbench[pipeline]'"),
    (["catalogue", "sofa", "-p", "sets.json", "-o", "out"], "pip install 'sarworkbench[pipeline]'"),
    (["analyze", "sofa.step"], "pip install 'sarworkbench[pipeline]'"),
])
def test_a_missing_extra_is_named_in_one_line(venv, tmp_path, args, hint):
    (tmp_path / "sets.json").write_text('{"fileFormatVersion": "1", "parameterSets": {"a": {}}}', encoding="utf-8")
    (tmp_path / "sofa.step").write_text("ISO-10303-21;\nHEADER;\n", encoding="utf-8")
    done = run(venv / "bin" / "sar", *args, cwd=tmp_path)
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert hint in lines[0] and "internal error" not in lines[0] and "Traceback" not in done.stderr
    assert not (tmp_path / "sofa.stl").exists() and not (tmp_path / "out").exists()


def test_the_readme_shows_what_was_tested_here(venv, tmp_path):
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme.split("## Install with pip\n", 1)[1].split("\n## ", 1)[0]
    for command in ("pip install .", "pip install '.[pipeline]'", "pip install '.[all]'", "source <(sar completion bash)"):
        assert command in section
    done = run(venv / "bin" / "sar", "generate", "sofa", "-o", "sofa.stl", cwd=tmp_path)
    assert done.stderr.strip() in section  # the line it prints is the one shown
