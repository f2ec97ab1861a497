"""The real furniture corpus: nothing crashes, and the coverage figure holds."""

import numpy as np
import pytest

from scripts import corpus_coverage

from .conftest import DATA


@pytest.mark.corpus
@pytest.mark.slow
def test_whole_corpus_coverage(corpus):
    rows = corpus_coverage.survey(corpus, jobs=2)
    errors = [r for r in rows if "error" in r]
    assert not errors, errors[:3]  # every model loads, analyses and resizes or refuses cleanly
    summary = corpus_coverage.summarise(rows)
    every = summary["categories"]["All"]
    assert summary["models"] == 116 and every["pairs"] == 348
    # issue 2's figure: at least 70% of (model, axis) pairs grow to 1.5x cleanly
    assert every["ours"] >= 0.70, corpus_coverage.markdown(summary)
    assert every["ours"] > every["paper"] + 0.1


def test_copied_models_in_every_run():
    """The small models in tests/data keep real assets in every run, corpus or not."""
    models = sorted(DATA.glob("corpus/*/*.obj"))
    assert len(models) == 6
    clean = []
    for path in models:
        for row in corpus_coverage.evaluate(path):
            assert "error" not in row, row
            if row["rule"] == "ours":
                clean.append(row["clean"])
    assert np.mean(clean) >= 0.8
