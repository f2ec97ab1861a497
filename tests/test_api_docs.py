"""docs/api.md lists every public name of the library packages, and its examples run as written."""

import importlib
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
API = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")


@pytest.mark.parametrize("package", ["SARWorkbench.core", "SARWorkbench.io", "SARWorkbench.ops"])
def test_every_public_name_is_listed(package):
    names = importlib.import_module(package).__all__
    missing = [name for name in names if f"`{name}`" not in API]
    assert not missing, f"docs/api.md does not list {package}'s {missing}"


@pytest.mark.parametrize("example", range(len(re.findall(r"```python\n", API))))
def test_the_examples_run(example, tmp_path, monkeypatch):
    code = re.findall(r"```python\n(.*?)```", API, re.S)[example]
    monkeypatch.chdir(tmp_path)
    code = code.replace('"tests/data/', f'"{os.fspath(ROOT)}/tests/data/')
    exec(compile(code, f"docs/api.md example {example + 1}", "exec"), {})
    written = [p.name for p in tmp_path.iterdir()]
    assert "couch-wide.obj" in written or example > 0, written
