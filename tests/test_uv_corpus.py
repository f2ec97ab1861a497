"""Texture correction on real textured furniture: the small copies always, the corpus when present."""

import csv

import numpy as np
import pytest

from SARWorkbench import io
from SARWorkbench.core import analyze, face_normals

from .conftest import DATA
from .test_uv_helpers import is_continuous, kept_share, patterned, resized

SMALL = ("bedsideTable2", "wardrobeWithSlidingDoors", "couch2", "chair2", "table", "upperShelves")


def model_figures(mesh, modes=("gradient", "paper")):
    """Per resizable axis at 1.5x: {mode: kept share} (swatches left out), continuity, facing."""
    an = analyze(mesh)
    normals, _ = face_normals(mesh.vertices, mesh.faces)
    mask = patterned(mesh)
    rows = []
    for axis in range(3):
        if not an.axes[axis].can_resize or an.axes[axis].max_extent <= 1.5 * an.axes[axis].extent:
            continue
        row = {"axis": axis}
        for mode in modes:
            out, _ = resized(mesh, axis, 1.5, mode=mode, an=an)
            row[mode] = kept_share(mesh, out, mask)
            row[mode + "_continuous"] = is_continuous(mesh, out)
            row[mode + "_facing"] = kept_share(mesh, out, mask & (np.abs(normals[:, axis]) >= 0.8))
        rows.append(row)
    return rows


@pytest.mark.parametrize("name", SMALL)
def test_small_corpus_models(name):
    asset = io.load(DATA / "corpus" / name / f"{name}.obj")
    rows = model_figures(asset.mesh)
    assert rows, f"{name} resizes along no axis"
    for row in rows:
        assert row["gradient_continuous"] and row["paper_continuous"]
        assert row["gradient_facing"] == 1.0  # faces facing the axis are never distorted
        assert row["gradient"] >= row["paper"] - 1e-9, row
    # chair2 and the table widen over gently curved runs whose UV gradients vary a
    # little across one island: the dominant one is kept exactly, the others to within ~1%
    assert np.mean([r["gradient"] for r in rows]) >= {"couch2": 0.7, "chair2": 0.98, "table": 0.95}.get(name, 0.99)


def test_small_corpus_average_reaches_the_figure():
    means = []
    for name in SMALL:
        rows = model_figures(io.load(DATA / "corpus" / name / f"{name}.obj").mesh, modes=("gradient",))
        means.append(np.mean([r["gradient"] for r in rows]))
    assert np.mean(means) >= 0.85


@pytest.mark.corpus
@pytest.mark.slow
def test_the_corpus_figure(corpus):
    """Every textured corpus model that resizes: mean kept share >= 85%, islands continuous,
    faces facing the axis kept (the issue's figures, measured as scripts/texture_figures.py)."""
    means = []
    for entry in csv.DictReader((corpus / "index.csv").open()):
        asset = io.load(corpus / entry["model"])
        if asset.mesh.uvs is None or not patterned(asset.mesh).any():
            continue
        rows = model_figures(asset.mesh, modes=("gradient",))
        if not rows:
            continue
        for row in rows:
            assert row["gradient_continuous"], entry["model"]
            assert row["gradient_facing"] == 1.0, entry["model"]
        means.append(np.mean([r["gradient"] for r in rows]))
    assert len(means) >= 30
    assert np.mean(means) >= 0.85
