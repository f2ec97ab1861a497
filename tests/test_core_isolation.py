"""The core is numpy only, and works with the numpy 1.24 inside Debian's FreeCAD Python."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

SCRIPT = """
import sys, importlib.abc
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name.split(".")[0] in {"FreeCAD", "FreeCADGui", "Part", "Mesh", "cadquery", "OCP",
                                  "trimesh", "manifold3d", "scipy", "vtk"}:
            raise ImportError("blocked: " + name)
sys.meta_path.insert(0, Block())
sys.path.insert(0, %r)
import numpy as np
from SARWorkbench.core import Mesh, analyze, resize
v = np.array([[x, y, z] for x in (0, 10) for y in (0, 5) for z in (0, 2)], float)
f = np.array([[0,1,3],[0,3,2],[4,6,7],[4,7,5],[0,4,5],[0,5,1],[2,3,7],[2,7,6],[0,2,6],[0,6,4],[1,5,7],[1,7,3]])
mesh = Mesh(v, f)
out = resize(mesh, analyze(mesh), (25, None, 4))
print(np.ptp(out.vertices, axis=0).tolist(), np.__version__)
""" % str(ROOT)


def test_core_imports_numpy_only():
    run = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, encoding="utf-8", timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split("]")[0] == "[25.0, 5.0, 4.0"
    loaded = subprocess.run([sys.executable, "-c", "import sys; sys.path.insert(0, %r); "
                             "import SARWorkbench.core; print(sorted(m for m in sys.modules "
                             "if m.split('.')[0] in ('trimesh', 'FreeCAD', 'cadquery')))" % str(ROOT)],
                            capture_output=True, encoding="utf-8", timeout=60)
    assert loaded.stdout.strip() == "[]", loaded.stdout + loaded.stderr


@pytest.mark.freecad
def test_core_runs_on_debian_numpy_1_24():
    """FreeCAD's own Python is Debian's python3 with numpy 1.24."""
    python = shutil.which("python3", path="/usr/bin")
    probe = subprocess.run([python, "-c", "import numpy; print(numpy.__version__)"],
                           capture_output=True, encoding="utf-8")
    if probe.returncode != 0:
        pytest.fail(f"Debian's python3-numpy (a FreeCAD dependency) is missing: {probe.stderr}")
    assert probe.stdout.startswith("1."), probe.stdout
    run = subprocess.run([python, "-c", SCRIPT], capture_output=True, encoding="utf-8", timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("[25.0, 5.0, 4.0]")
