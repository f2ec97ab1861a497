"""The resize's own normal-change figures (:func:`resize_normal_change`) against the full
:func:`distortion_report` they stand in for, on meshes where triangles really turn."""

import copy
import functools

import numpy as np
import pytest

from SARWorkbench.core import Mesh, ResizeError, analyze, distortion_report, face_normals, resize
from SARWorkbench.core.metrics import resize_normal_change

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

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


def _knobs_on_a_bar():
    """Balls side by side along a bar cover its length: they move rigidly (their triangles
    only translate though they sit on the bar's stretching run)."""
    import trimesh

    bar = trimesh.creation.box(extents=(1000, 20, 20))
    knobs = [trimesh.creation.icosphere(subdivisions=1, radius=55).apply_translation((-480 + k * 87.3, 0, 60))
             for k in range(12)]
    both = trimesh.util.concatenate([bar] + knobs)
    return Mesh(both.vertices, both.faces)


CASES = {
    "soft sofa, width": (_sofa, {}, (1.3, None, None)),
    "soft sofa, three axes": (_sofa, {}, (0.8, 1.2, 1.1)),
    "sphere grows into a capsule": (_sphere, {}, (1.5, None, None)),
    "noisy bench, bent triangles": (_noisy_bench, {}, (1.4, 1.2, None)),
    "turned box, natural frame": (lambda: shapes.rotated(shapes.rounded_box(200, 80, 40, 4), 2.5),
                                  {"frame": "natural"}, (1.5, None, None)),
    "turned box, soft in its own axes": (lambda: shapes.rotated(shapes.rounded_box(200, 80, 40, 4), 2.5),
                                         {}, (1.5, None, 1.2)),
    "knobs moving rigidly": (_knobs_on_a_bar, {}, (1.5, None, 1.2)),
    "knob, unused vertex": (lambda: _with_unused_vertex(shapes.box_with_knob()), {},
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
    fast = resize_normal_change(mesh, out, an, size)
    assert fast["extents_before"] == full["extents_before"]
    assert fast["extents_after"] == full["extents_after"]
    assert fast["normal_change_deg"] == pytest.approx(full["normal_change_deg"], rel=1e-9, abs=NOISE_DEG)
    assert fast["max_normal_change_deg"] == pytest.approx(full["max_normal_change_deg"], rel=1e-9, abs=NOISE_DEG)
    # without the analysis' total area the weight is computed here: the same figures
    unweighted = copy.copy(an)
    unweighted.solid_area = None
    alone = resize_normal_change(mesh, out, unweighted, size)
    assert alone["normal_change_deg"] == pytest.approx(fast["normal_change_deg"], rel=1e-12, abs=1e-15)
    # with the normals and areas kept on the analysis (in its frame): the same figures
    kept = copy.copy(an)
    kept.normals, kept.areas = face_normals(an.frame_vertices(mesh.vertices), mesh.faces)
    with_normals = resize_normal_change(mesh, out, kept, size)
    assert with_normals["normal_change_deg"] == pytest.approx(fast["normal_change_deg"], rel=1e-12, abs=1e-15)
    assert with_normals["max_normal_change_deg"] == pytest.approx(fast["max_normal_change_deg"], rel=1e-12, abs=1e-15)
    # without the sizes (or the analysis) every triangle is measured from its corners, as the
    # full report measures it
    for corners in (resize_normal_change(mesh, out), resize_normal_change(mesh, out, an)):
        assert corners["normal_change_deg"] == pytest.approx(full["normal_change_deg"], rel=1e-12, abs=1e-15)
        assert corners["max_normal_change_deg"] == pytest.approx(full["max_normal_change_deg"], rel=1e-12, abs=1e-15)


def test_the_cases_turn_triangles():
    """The comparison above means something only where triangles really turn."""
    turning = 0
    for make, options, factors in CASES.values():
        mesh = make()
        an = analyze(mesh, **options)
        size = [None if f is None else f * e for f, e in zip(factors, an.extents)]
        turning += resize_normal_change(mesh, resize(mesh, an, size), an, size)["max_normal_change_deg"] > 0.1
    assert turning >= 3


def test_an_unchanged_mesh_turns_nothing():
    mesh = _sofa()
    an = analyze(mesh)
    report = resize_normal_change(mesh, resize(mesh, an, tuple(an.extents)), an, tuple(an.extents))
    assert report["normal_change_deg"] == 0.0 and report["max_normal_change_deg"] == 0.0


@functools.cache
def _analysed(name):
    make, options, _ = CASES[name]
    mesh = make()
    return mesh, analyze(mesh, **options)


@st.composite
def _resizes(draw):
    """A case's mesh and analysis, and sizes anywhere between each axis' limits (growing,
    shrinking, a deep shrink's second stage), with any anchors."""
    name = draw(st.sampled_from(sorted(CASES)))
    mesh, an = _analysed(name)
    size = []
    for axis in an.axes:
        low = axis.min_extent if axis.can_shrink else axis.extent
        high = min(axis.max_extent, 2.5 * axis.extent) if axis.can_grow else axis.extent
        keep = draw(st.booleans()) or high - low <= 1e-9 * axis.extent
        share = draw(st.floats(0.001, 0.999))
        size.append(None if keep else low + share * (high - low))
    anchor = draw(st.lists(st.sampled_from(("min", "center", "max")), min_size=3, max_size=3))
    return mesh, an, size, anchor


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_resizes())
def test_figures_match_the_full_report_for_any_sizes(case):
    """Whatever the sizes and anchors, the figures from the pieces of the map are the full
    report's: to 1e-6 degrees on the mean, to the full report's rounding noise on the largest."""
    mesh, an, size, anchor = case
    try:
        out = resize(mesh, an, size, anchor=anchor)
    except ResizeError:  # several axes at once may fold a triangle: refused, nothing to measure
        return
    full = distortion_report(mesh, out)
    fast = resize_normal_change(mesh, out, an, size)
    assert fast["extents_after"] == full["extents_after"]
    assert fast["normal_change_deg"] == pytest.approx(full["normal_change_deg"], rel=1e-9, abs=1e-6)
    assert fast["max_normal_change_deg"] == pytest.approx(full["max_normal_change_deg"], rel=1e-9, abs=NOISE_DEG)
