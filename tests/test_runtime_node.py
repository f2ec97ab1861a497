"""Node's test runner on web/test/*.test.mjs, with the shared vectors Python writes here.

The vectors (tests/runtime_vectors.py) are models exported by ``sar export-runtime`` and the
Python engine's resize of each at several sizes and anchors; ``web/test/vectors.test.mjs``
checks ``web/sar-runtime.js`` against them.
"""

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from . import runtime_vectors

ROOT = Path(__file__).resolve().parent.parent
NODE_TESTS = sorted((ROOT / "web" / "test").glob("*.test.mjs"))


@pytest.fixture(scope="module")
def vectors(tmp_path_factory):
    folder = tmp_path_factory.mktemp("runtime-vectors")
    return folder, runtime_vectors.write_vectors(folder)


def test_vectors_cover_what_the_issue_asks(vectors):
    _, index = vectors
    assert len(index) >= 8
    assert sum(m["textured"] for m in index) >= 4, "textured models, corpus ones among them"
    assert any(m["rigid"] for m in index), "rigid parts (chair2's height)"
    assert any(m["frame"] for m in index), "a natural frame"
    assert {m["up"] for m in index} == {"y", "z"}
    for model in index:
        resized = [c for c in model["cases"] if "primitives" in c]
        refused = [c for c in model["cases"] if "error" in c]
        assert resized and refused, model["name"]
        axes = {i for c in resized for i, v in enumerate(c["size"]) if v is not None}
        assert len(axes) >= 2, f"{model['name']}: several axes"


@pytest.mark.slow
def test_node_runtime_agrees_with_python(vectors):
    if not shutil.which("node"):
        if os.environ.get("CI"):
            pytest.fail("node is not installed: CI must run the Node tests")
        pytest.skip("node is not installed")
    folder, _ = vectors
    report = folder / "report.json"
    env = dict(os.environ, SAR_RUNTIME_VECTORS=str(folder), SAR_RUNTIME_REPORT=str(report))
    run = subprocess.run(["node", "--test", *map(str, NODE_TESTS)], capture_output=True, encoding="utf-8",
                         timeout=300, cwd=ROOT / "web", env=env)
    output = run.stdout + run.stderr
    assert run.returncode == 0, output[-4000:]
    passed = int(re.search(r"^# pass (\d+)", output, re.M).group(1))
    failed = int(re.search(r"^# fail (\d+)", output, re.M).group(1))
    skipped = int(re.search(r"^# skipped (\d+)", output, re.M).group(1))
    assert failed == 0 and passed >= 20, output[-2000:]
    if (ROOT / "web" / "node_modules" / "gltf-validator").is_dir():
        assert skipped == 0, "with SAR_RUNTIME_VECTORS set and make setup done, nothing skips"
    figures = json.loads(report.read_text(encoding="utf-8"))
    assert figures["max_position_error_rel"] <= 1e-5
    assert figures["max_uv_error_rel"] <= 1e-6
    assert figures["cases"] >= 80 and figures["refusals"] >= 40
    # named dimensions (couch, table, bench): grown, shrunk, with a size, refused below their minimum
    assert figures["dimension_cases"] >= 10 and figures["dimension_refusals"] >= 5
