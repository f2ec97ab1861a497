"""docs/reliability.md runs as written: its shell block, and the lines it shows."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("cadquery")

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "reliability.md"


def test_the_shell_example_runs_and_prints_what_the_page_shows(tmp_path):
    found = [(m.group(1), m.group(2)) for m in
             re.finditer(r"^```(\w*)\n(.*?)^```$", DOC.read_text(encoding="utf-8"), flags=re.M | re.S)]
    [index] = [i for i, (language, _) in enumerate(found) if language == "sh"]
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    run = subprocess.run(["bash", "-ec", found[index][1]], cwd=tmp_path, env=env, capture_output=True,
                         encoding="utf-8", timeout=300)
    printed = run.stdout + run.stderr
    assert run.returncode == 0 and "Traceback" not in printed, printed
    language, shown = found[index + 1]
    assert language == ""
    for line in shown.strip().splitlines():
        assert line in printed.splitlines(), (line, printed)
    folder = tmp_path / "out" / "reliability"
    assert (folder / "wide.stl").is_file() and not (folder / "huge.stl").exists()
