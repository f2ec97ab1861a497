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


def _sphere(subdivisions, radius=40.0, at=(0.0, 0.0, 0.0)):
    shape = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    return Mesh(shape.vertices + np.asarray(at), shape.faces)


def test_point_triangle_distance_matches_vtk_on_random_triangles():
    from pipeline.truth import point_triangle_distance

    rng = np.random.default_rng(11)
    triangles = rng.normal(size=(300, 3, 3)) * [[1.0, 1.0, 1.0], [3.0, 0.2, 1.0], [0.1, 0.1, 5.0]]
    points = rng.normal(size=(300, 3)) * 3.0
    expected = [surface_distance(p[None], t, [[0, 1, 2]])[0] for p, t in zip(points, triangles)]
    np.testing.assert_allclose(point_triangle_distance(points, triangles), expected, rtol=1e-12, atol=1e-12)
    # a triangle with no area (corners in a row, or one point) is never nearer than it is: the
    # brute force is the nearest of 2001 points along its longest side
    rows = np.array([[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 0.0, 0.0]], [[1.0, 1.0, 1.0]] * 3,
                     [[0.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 3.0, 0.0]]])
    for row in rows:
        ends = row[np.argsort(np.linalg.norm(row - row.mean(axis=0), axis=1))[-2:]]
        along = ends[0] + np.linspace(0, 1, 2001)[:, None] * (ends[1] - ends[0])
        for point in rng.normal(size=(50, 3)) * 3.0:
            brute = np.linalg.norm(along - point, axis=1).min()
            assert point_triangle_distance([point], row[None])[0] >= brute - 1e-6  # the sampling errs above


@pytest.mark.parametrize("guides", ["own probes", "one triangle"])
def test_max_surface_distance_is_the_largest_exact_distance_whatever_the_guides(guides):
    from pipeline.truth import _sample_surface, max_surface_distance

    surface = _sphere(3)
    points = np.random.default_rng(5).normal(size=(3000, 3)) * 30.0  # inside, outside, far
    if guides == "own probes":
        guide_points, guide_faces = _sample_surface(surface.vertices, surface.faces, 2000, seed=2)
    else:  # every guide on one triangle: the bounds are loose, the answer must not be
        guide_points = surface.vertices[surface.faces[[0]]].mean(axis=1)
        guide_faces = np.array([0])
    expected = surface_distance(points, surface.vertices, surface.faces).max()
    got = max_surface_distance(points, surface.vertices, surface.faces, guide_points, guide_faces)
    assert got == pytest.approx(expected, rel=1e-12)


def test_hausdorff_equals_the_exact_distance_of_every_probe():
    # two tessellations of nearly the same sphere: the brute force measures every probe
    a, b = _sphere(3), _sphere(2, radius=40.5, at=(0.0, 0.2, 0.0))
    samples = 20_000

    def every_probe(mesh_a, mesh_b):
        va = mesh_a.vertices - mesh_a.vertices.min(axis=0)
        vb = mesh_b.vertices - mesh_b.vertices.min(axis=0)
        a_to_b = surface_distance(sample_surface(va, mesh_a.faces, samples, 0), vb, mesh_b.faces)
        b_to_a = surface_distance(sample_surface(vb, mesh_b.faces, samples, 1), va, mesh_a.faces)
        return max(a_to_b.max(), b_to_a.max())

    expected = every_probe(a, b)
    assert expected > 0.1  # the spheres differ: the test measures something
    assert hausdorff(a, b, samples=samples) == pytest.approx(expected, rel=1e-12)
