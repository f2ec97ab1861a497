"""docs/pipeline.md runs as written: every shell block, and the output it shows."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("cadquery")

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "pipeline.md"


def blocks(text):
    """(language, body) of each fenced block, in order."""
    return [(m.group(1), m.group(2)) for m in re.finditer(r"^```(\w*)\n(.*?)^```$", text, flags=re.M | re.S)]


@pytest.mark.slow
def test_the_shell_examples_run_and_print_what_the_page_shows(tmp_path):
    (tmp_path / "tests").symlink_to(ROOT / "tests")  # the model-file example reads the test data
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    found = blocks(DOC.read_text(encoding="utf-8"))
    shells = [i for i, (language, _) in enumerate(found) if language == "sh"]
    assert len(shells) >= 3
    for i in shells:
        run = subprocess.run(["bash", "-c", found[i][1]], cwd=tmp_path, env=env, capture_output=True,
                             encoding="utf-8", timeout=600)
        printed = run.stdout + run.stderr
        assert "Traceback" not in printed, printed
        assert run.returncode in (0, 3), printed  # 3: the chair example shows a size out of reach
        following = found[i + 1] if i + 1 < len(found) else ("", "")
        if following[0] == "":  # the output the page shows for this block
            for line in following[1].strip().splitlines():
                assert line in printed, (line, printed)
    assert (tmp_path / "sofa.step").is_file() and (tmp_path / "bookcase.stl").is_file()
    assert (tmp_path / "out" / "sofas" / "index.html").is_file()
    assert (tmp_path / "out" / "chairs" / "wide" / "wide.obj").is_file()
