"""The resize's own normal-change figures (:func:`resize_normal_change`) against the full
:func:`distortion_report` they stand in for, on meshes where triangles really turn."""

import functools

import numpy as np
import pytest

from SARWorkbench.core import Mesh, analyze, distortion_report, resize
from SARWorkbench.core.metrics import resize_normal_change

from . import shapes

#: Triangles that only translate count 0 in the fast figures and their rounding noise in the
#: full report: below this many degrees per triangle (noise of unit normals in float64).
NOISE_DEG = 1e-5


@functools.cache
def _sofa():
    return shapes.soft_sofa()[0]


def _noisy_bench():
    rng = np.random.default_rng(3)
    base = shapes.bench()
    return Mesh(base.vertices + rng.normal(0, 0.5, base.vertices.shape), base.faces)


def _sphere():
    import trimesh

    ball = trimesh.creation.icosphere(subdivisions=3, radius=50)
    return Mesh(ball.vertices, ball.faces)


def _with_unused_vertex(mesh):
    far = mesh.vertices.max(axis=0) + 1000.0  # outside the box: must not count in the extents
    return Mesh(np.vstack([mesh.vertices, far]), mesh.faces)


CASES = {
    "soft sofa, width": (_sofa, {}, (1.3, None, None)),
    "soft sofa, three axes": (_sofa, {}, (0.8, 1.2, 1.1)),
    "sphere grows into a capsule": (_sphere, {}, (1.5, None, None)),
    "noisy bench, bent triangles": (_noisy_bench, {}, (1.4, 1.2, None)),
    "turned box, natural frame": (lambda: shapes.rotated(shapes.rounded_box(200, 80, 40, 4), 2.5),
                                  {"frame": "natural"}, (1.5, None, None)),
    "turned box, soft in its own axes": (lambda: shapes.rotated(shapes.rounded_box(200, 80, 40, 4), 2.5),
                                         {}, (1.5, None, 1.2)),
    "knob moving rigidly, unused vertex": (lambda: _with_unused_vertex(shapes.box_with_knob()), {},
                                           (1.5, None, None)),
}


@pytest.mark.parametrize("name", CASES)
def test_resize_figures_match_the_full_report(name):
    make, options, factors = CASES[name]
    mesh = make()
    an = analyze(mesh, **options)
    size = [None if f is None else f * e for f, e in zip(factors, an.extents)]
    out = resize(mesh, an, size)
    full = distortion_report(mesh, out)
    fast = resize_normal_change(mesh, out, an)
    assert fast["extents_before"] == full["extents_before"]
    assert fast["extents_after"] == full["extents_after"]
    assert fast["normal_change_deg"] == pytest.approx(full["normal_change_deg"], rel=1e-9, abs=NOISE_DEG)
    assert fast["max_normal_change_deg"] == pytest.approx(full["max_normal_change_deg"], rel=1e-9, abs=NOISE_DEG)
    # without the analysis the weight is computed here: the same figures
    alone = resize_normal_change(mesh, out)
    assert alone["normal_change_deg"] == pytest.approx(fast["normal_change_deg"], rel=1e-12, abs=1e-15)


def test_the_cases_turn_triangles():
    """The comparison above means something only where triangles really turn."""
    turning = 0
    for make, options, factors in CASES.values():
        mesh = make()
        an = analyze(mesh, **options)
        out = resize(mesh, an, [None if f is None else f * e for f, e in zip(factors, an.extents)])
        turning += resize_normal_change(mesh, out, an)["max_normal_change_deg"] > 0.1
    assert turning >= 3


def test_an_unchanged_mesh_turns_nothing():
    mesh = _sofa()
    an = analyze(mesh)
    report = resize_normal_change(mesh, resize(mesh, an, tuple(an.extents)), an)
    assert report["normal_change_deg"] == 0.0 and report["max_normal_change_deg"] == 0.0
