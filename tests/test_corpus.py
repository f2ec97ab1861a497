"""The real furniture corpus: nothing crashes, and the coverage figures hold."""

import json

import numpy as np
import pytest

from scripts import corpus_coverage
from scripts.looks_right import corpus_models

from .conftest import DATA, ROOT


@pytest.mark.corpus
@pytest.mark.slow
def test_whole_corpus_coverage(corpus):
    rows = corpus_coverage.survey(corpus, jobs=2)
    errors = [r for r in rows if "error" in r]
    assert not errors, errors[:3]  # every model loads, analyses and resizes or refuses cleanly
    summary = corpus_coverage.summarise(rows)
    every = summary["categories"]["All"]
    assert summary["models"] == 116 and every["pairs"] == 348
    table = corpus_coverage.markdown(summary)
    # the strict reading gives up slivers and end-only stretches for spreads over curved runs:
    # it stays above the paper's rule
    assert every["ours"] >= 0.50 and every["ours"] > every["paper"], table
    # clean, or looking right under 1 degree: three quarters of all pairs, far above the paper
    assert every["ours_clean_or_right"] >= 0.75, table
    assert every["ours_clean_or_right"] > every["paper"] + 0.2, table
    # and still well above the paper when the stretch's own shape is judged too (a row's gaps,
    # a straight member, a crease where the surface is curved)
    assert every["ours_clean_or_right_strict"] > every["paper"] + 0.15, table
    # no pair of the furniture people resize that grew cleanly and looked right got worse
    baseline = json.loads((ROOT / "scripts" / "data" / "coverage_baseline.json").read_text(encoding="utf-8"))
    worse = corpus_coverage.compare(rows, baseline["rows"])
    kinds = {path.name for path, _, _ in corpus_models(corpus)}
    resizable = [w for w in worse if w["model"] in kinds]
    assert not resizable, resizable


def test_copied_models_in_every_run():
    """The small models in tests/data keep real assets in every run, corpus or not."""
    models = sorted(DATA.glob("corpus/*/*.obj"))
    assert len(models) == 6
    clean, good = [], []
    for path in models:
        for row in corpus_coverage.evaluate(path):
            assert "error" not in row, row
            if row["rule"] == "ours":
                clean.append(row["clean"])
                good.append(row["clean"] or row["looks_right"])
    assert np.mean(clean) >= 0.8 and np.mean(good) == 1.0
