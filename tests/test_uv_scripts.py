"""The texture figures script and the textured example, on small inputs."""

import numpy as np

from SARWorkbench.core import analyze
from scripts import texture_example, texture_figures

from .test_uv_helpers import kept_share, textured


def test_measure_reports_every_mode():
    mesh = textured("rounded_box")
    figures = texture_figures.measure(mesh, analyze(mesh), 0, 1.5)
    assert set(figures) == {"gradient", "paper", "off"}
    assert figures["gradient"]["kept"] == 1.0 and figures["gradient"]["continuous"]
    assert figures["gradient"]["facing_kept"] == 1.0
    assert figures["off"]["kept"] < figures["gradient"]["kept"]
    an = analyze(mesh)
    assert texture_figures.measure(mesh, an, 0, an.axes[0].min_extent / an.axes[0].extent) is None


def test_markdown_tables():
    row = {m: {"kept": 1.0, "strict": 1.0, "continuous": True, "facing_kept": 1.0, "uvs_moved": 0}
           for m in texture_figures.MODES}
    furniture = [{"model": "box", "resize": "width", "axis": "x", "factor": 1.5, "triangles": 12, **row}]
    models = [{"model": "m", "axes": ["x"], "gradient": 0.9, "paper": 0.5, "off": 0.4,
               "continuous": True, "facing_kept": 1.0, "kept_islands": 3}]
    text = texture_figures.markdown(furniture, models, [{"model": "m", "axis": "x", **row}])
    assert "| box | width x1.5 | 100.0% |" in text
    assert "mean over 1 models that resize | **90.0%**" in text
    assert "islands that do not tile (kept UVs), in all models | 3 (UVs moved: 0)" in text


def test_naive_scaling_is_the_smearing_baseline():
    mesh = textured("box")
    naive = texture_example.naive_scale(mesh, 0, 1.5)
    assert np.allclose(np.ptp(naive.vertices, axis=0), np.ptp(mesh.vertices, axis=0) * [1.5, 1, 1])
    assert kept_share(mesh, naive) < 0.5
