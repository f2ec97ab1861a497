"""docs/freecad.md shows a script: it runs as written (in the venv, against the real FreeCAD)."""

import re
import subprocess
import sys

import pytest

from tests.freecad_scripts.support import ROOT, require_freecad

require_freecad()
pytestmark = pytest.mark.freecad


def section():
    text = (ROOT / "docs" / "freecad.md").read_text(encoding="utf-8")
    return text[text.index("### From a script"):]


def script_block():
    return re.search(r"```python\n(.*?)```", section(), re.S).group(1)


def shown_cutlist():
    return re.search(r"```\n(section,name.*?)```", section(), re.S).group(1)


def test_the_script_in_docs_runs_as_written(tmp_path):
    run = subprocess.run([sys.executable, "-c", script_block()], cwd=tmp_path, capture_output=True,
                         encoding="utf-8", timeout=300, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert run.returncode == 0, run.stderr[-3000:]
    lines = run.stdout.splitlines()
    assert lines[0].startswith("OK: 2000 x 800 x 750 mm") and "'Top', 'Leg1'" in lines[0]
    out = tmp_path / "out" / "freecad"
    assert (out / "table-2000.step").stat().st_size > 1000
    assert sorted(p.name for p in out.glob("table-*.step")) == sorted(
        ["table-2000.step"] + [f"table-{name}.step" for name in ("Top", "Leg1", "Leg2", "Leg3", "Leg4")])
    cut = next(k for k, line in enumerate(lines) if line.startswith("section,name"))
    assert all("watertight" in line for line in lines[1:cut])
    # the cut list it prints is the one the page shows, and the one written beside the parts
    assert "\n".join(lines[cut:]) + "\n" == shown_cutlist() == (out / "table-cutlist.csv").read_text("utf-8")
    assert sorted(p.name for p in (out / "tables").iterdir()) == ["large.stl", "small.stl"]
