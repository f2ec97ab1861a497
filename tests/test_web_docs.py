"""docs/web.md runs as written: its export commands, the recipe it shows, its pictures."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from SARWorkbench.io.glb import read_glb

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "web.md"


def test_the_export_commands_run_and_write_what_the_page_says(tmp_path):
    pytest.importorskip("cadquery")  # the sideboard is generated
    text = DOC.read_text(encoding="utf-8")
    (tmp_path / "tests").symlink_to(ROOT / "tests")
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    [block] = [m.group(1) for m in re.finditer(r"^```sh\n(.*?)^```$", text, flags=re.M | re.S)]
    run = subprocess.run(["bash", "-e", "-c", block], cwd=tmp_path, env=env, capture_output=True, encoding="utf-8",
                         timeout=300)
    assert run.returncode == 0 and "Traceback" not in run.stderr, run.stderr
    couch = read_glb((tmp_path / "out" / "web" / "couch.glb").read_bytes())[0]["scenes"][0]["extras"]["sar"]
    sideboard = read_glb((tmp_path / "out" / "web" / "sideboard.glb").read_bytes())[0]["scenes"][0]["extras"]["sar"]
    assert (couch["up"], couch["unit"]) == ("y", "cm")
    assert (sideboard["up"], sideboard["unit"]) == ("z", "millimeters")
    # the recipe the page shows is the couch's, field for field (numbers rounded there)
    shown = re.search(r'^  ```json\n(.*?)^  ```$', text, flags=re.M | re.S).group(1)
    shown = json.loads(shown.replace('"y": {...}, "z": {...}', '"y": {}, "z": {}'))
    assert shown["version"] == couch["version"] == 2 and shown["uv"] == couch["uv"]
    assert shown["axes"]["x"]["min_extent"] == couch["axes"]["x"]["min_extent"]
    assert [s[:2] for s in shown["axes"]["x"]["slabs"]] == [s[:2] for s in couch["axes"]["x"]["slabs"]]
    assert [round(s[2], 4) for s in couch["axes"]["x"]["slabs"]] == [s[2] for s in shown["axes"]["x"]["slabs"]]


def test_the_pictures_the_page_shows_exist():
    text = DOC.read_text(encoding="utf-8")
    pictures = re.findall(r"\((images/[\w.-]+\.png)\)", text)
    assert {"images/web-configurator.png", "images/web-configurator-naive.png", "images/web-configurator-phone.png",
            "images/web-configurator-phone-open.png"} <= set(pictures)
    for picture in pictures:
        assert (ROOT / "docs" / picture).read_bytes()[:4] == b"\x89PNG", picture


def test_the_built_examples_are_not_tracked():
    # make web writes web/examples/ (and the tests their own copies): built files, ignored
    import shutil

    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    for name in ("web/examples/bedsideTable2.glb", "web/examples/index.json"):
        run = subprocess.run(["git", "check-ignore", "-q", name], cwd=ROOT)
        assert run.returncode == 0, f"{name} is ignored by git"
