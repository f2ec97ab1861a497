"""Shared fixtures: the real furniture corpus, test data, seeded randomness."""

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"


def corpus_dir():
    """The corpus beside the checkout (../shared/corpus), or $SAR_CORPUS."""
    env = os.environ.get("SAR_CORPUS")
    return Path(env) if env else ROOT.parent / "shared" / "corpus"


@pytest.fixture(scope="session")
def corpus():
    """Path of the sh3d-cc0 corpus folder. Skips with a reason on a fresh clone without it,
    and fails instead in CI (SAR_REQUIRE_CORPUS=1), where it must be present."""
    folder = corpus_dir() / "sh3d-cc0"
    if not (folder / "index.csv").exists():
        if os.environ.get("SAR_REQUIRE_CORPUS"):
            pytest.fail(f"corpus missing at {folder} (SAR_REQUIRE_CORPUS is set, as in CI)")
        pytest.skip(f"the furniture corpus is not beside this checkout ({folder}); "
                    "set SAR_CORPUS to a folder holding sh3d-cc0/ to run these")
    return folder


@pytest.fixture(scope="session")
def data():
    return DATA
