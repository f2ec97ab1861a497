"""The Hausdorff measure behind the ground truth, against cases with known answers."""

import numpy as np
import pytest
import trimesh

from pipeline.truth import hausdorff, naive_resize, resize_with, sample_surface, surface_distance
from SARWorkbench.core import Mesh


def box(size=(100.0, 50.0, 30.0), at=(0.0, 0.0, 0.0), subdivide=0):
    shape = trimesh.creation.box(extents=size)
    for _ in range(subdivide):
        shape = shape.subdivide()
    return Mesh(shape.vertices + np.asarray(size) / 2 + at, shape.faces)


def test_distance_to_a_surface_is_exact():
    cube = box((2.0, 2.0, 2.0))
    points = np.array([[1.0, 1.0, 5.0], [1.0, 1.0, 1.0], [3.0, 3.0, 1.0], [0.5, 0.5, 2.0]])
    # above the top face, the centre (1 from every face), beyond an edge, on the top face
    np.testing.assert_allclose(surface_distance(points, cube.vertices, cube.faces),
                               [3.0, 1.0, np.sqrt(2.0), 0.0], atol=1e-12)


def test_identical_and_translated_meshes_are_zero_apart_after_alignment():
    a = box()
    assert hausdorff(a, a, samples=2000) == pytest.approx(0.0, abs=1e-12)
    moved = box(at=(10.0, -3.0, 7.0))
    assert hausdorff(a, moved, samples=2000) == pytest.approx(0.0, abs=1e-12)
    assert hausdorff(a, moved, samples=2000, align=False) == pytest.approx(np.sqrt(100 + 9 + 49), rel=1e-9)


def test_a_different_tessellation_of_the_same_surface_is_zero_apart():
    assert hausdorff(box(), box(subdivide=2), samples=5000) == pytest.approx(0.0, abs=1e-9)


def test_a_longer_box_is_as_far_as_its_extra_length():
    # aligned at the minimum corner, the far end face is 20 mm out; every other point closer
    assert hausdorff(box(), box((120.0, 50.0, 30.0)), samples=20_000) == pytest.approx(20.0, rel=1e-9)


def test_samples_are_seeded_and_on_the_surface():
    mesh = box()
    a, b = sample_surface(mesh.vertices, mesh.faces, 500, seed=3), sample_surface(mesh.vertices, mesh.faces, 500, seed=3)
    np.testing.assert_array_equal(a, b)
    assert len(a) == 500 + 8
    assert surface_distance(a, mesh.vertices, mesh.faces).max() < 1e-9


def test_naive_and_paper_resizes_reach_the_target():
    mesh = box()
    for method in ("naive", "paper", "sar"):
        out = resize_with(method, mesh, (150.0, None, 45.0))
        np.testing.assert_allclose(np.ptp(out.vertices, axis=0), [150.0, 50.0, 45.0])
    with pytest.raises(ValueError, match="unknown method 'magic'"):
        resize_with("magic", mesh, (150.0, None, None))
    np.testing.assert_allclose(naive_resize(mesh, (None, None, None)).vertices, mesh.vertices)
