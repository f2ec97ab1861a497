"""The 1-D solve behind the distribution, and the symmetry test."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from SARWorkbench.core import Mesh, analyze
from SARWorkbench.core.distribution import (distribute, grid_edges, is_mirror_symmetric, mean_change,
                                            overlap_sums, solve, spread_length)


def bins(seed, count=40):
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(0.5, 2.0, count)
    rates = rng.uniform(0.0, 1.0, count) * (rng.random(count) < 0.7)
    free = rng.random(count) < 0.8
    free[0] = True
    return lengths, rates, free


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), nu=st.floats(0.0, 50.0), amount=st.floats(0.1, 30.0),
       capped=st.booleans())
def test_solve_is_the_constrained_minimiser(seed, nu, amount, capped):
    lengths, rates, free = bins(seed)
    caps = np.full(len(lengths), 0.75 if capped else np.inf)
    c = solve(lengths, rates, free, caps, amount, nu)
    if capped and np.dot(lengths[free], caps[free]) < amount:
        assert c is None
        return
    assert c is not None
    assert np.dot(lengths, c) == pytest.approx(amount, rel=1e-12)
    assert np.all(c[~free] == 0) and np.all(c >= 0) and np.all(c <= caps * (1 + 1e-9))
    # KKT of  min 1/2 sum L c^2 + nu sum L r c (docs/method.md's nu halved, as the code has it):
    # c = clip(Lambda - nu r, 0, cap), one Lambda for all
    inside = free & (c > 1e-12) & (c < caps * (1 - 1e-9))
    if inside.any():
        lam = c[inside] + nu * rates[inside]
        assert np.ptp(lam) <= 1e-9 * max(1.0, abs(lam).max())
        lam = lam.mean()
        zero = free & (c <= 1e-12)
        assert np.all(lam - nu * rates[zero] <= 1e-9 * max(1.0, abs(lam)))
    # no other feasible point does better (random feasible perturbations)
    cost = 0.5 * np.dot(lengths, c * c) + nu * np.dot(lengths * rates, c)
    rng = np.random.default_rng(seed + 1)
    for _ in range(20):
        d = rng.normal(size=len(c)) * free
        d -= np.dot(lengths, d) / lengths[free].sum() * free  # keeps sum L c
        other = c + 0.05 * d
        if np.any(other < 0) or np.any(other > caps):
            continue
        assert 0.5 * np.dot(lengths, other * other) + nu * np.dot(lengths * rates, other) >= cost - 1e-9


def test_distribute_meets_its_budget_by_leaning_on_the_flat_bins():
    lengths = np.ones(10)
    rates = np.array([0.0, 0.0, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.0, 0.0])
    free = np.ones(10, bool)
    caps = np.full(10, np.inf)
    even = distribute(lengths, rates, free, caps, 5.0, 10.0, budget=1.0)
    assert np.allclose(even, 0.5)  # the even spread already costs under the budget
    tight = distribute(lengths, rates, free, caps, 5.0, 10.0, budget=0.05)
    assert mean_change(lengths, rates, tight) <= 0.05 + 1e-12
    assert tight[[0, 1, 8, 9]].min() > tight[2:8].max()  # the flat bins take more
    assert np.dot(lengths, tight) == pytest.approx(5.0)
    assert distribute(lengths, rates, free, caps, 5.0, 10.0, budget=1e-6) is None or \
        mean_change(lengths, rates, distribute(lengths, rates, free, caps, 5.0, 10.0, budget=1e-6)) <= 1e-6
    kept = distribute(lengths, rates, free, caps, 5.0, 10.0, keep_spread=0.5)
    assert spread_length(lengths, kept) >= 0.5 * spread_length(lengths, even) - 1e-9


def test_overlap_sums_spread_each_weight_over_its_extent():
    edges = np.array([0.0, 1.0, 2.0, 4.0])
    sums = overlap_sums(edges, np.array([0.5, 0.0, 3.0]), np.array([1.5, 4.0, 3.0]), np.array([2.0, 4.0, 7.0]))
    # [0.5, 1.5] puts 1 and 1; [0, 4] puts 1, 1, 2; a point puts nothing
    np.testing.assert_allclose(sums, [2.0, 2.0, 2.0])


def test_symmetric_grid_edges_mirror_each_other():
    edges = grid_edges(0.0, 10.0, [1.0, 2.5], 16, symmetric=True)
    np.testing.assert_allclose(edges, 10.0 - edges[::-1], atol=1e-12)
    assert {1.0, 2.5, 7.5, 9.0} <= set(np.round(edges, 12))


def test_a_mirrored_model_is_symmetric_and_a_shifted_part_breaks_it():
    import trimesh

    body = trimesh.creation.box(extents=(1000, 400, 400))
    knob = trimesh.creation.icosphere(subdivisions=2, radius=40)
    left = knob.copy()
    left.apply_translation((-300, -220, 0))
    right = knob.copy()
    right.apply_translation((300, -220, 0))
    both = trimesh.util.concatenate([body, left, right])
    mesh = Mesh(both.vertices, both.faces)
    assert analyze(mesh).axis("x").symmetric
    # a small knob moved is within the test's tolerance (11% of the area); an arm on one end is not
    arm = trimesh.creation.box(extents=(150, 400, 600))
    arm.apply_translation((575, 0, 100))
    lopsided = trimesh.util.concatenate([body, left, right, arm])
    assert not analyze(Mesh(lopsided.vertices, lopsided.faces)).axis("x").symmetric

    # the test itself: a profile equal to its mirror image, and one that is not
    tri_lo = np.array([0.0, 8.0, 4.0])
    tri_hi = np.array([2.0, 10.0, 6.0])
    areas = np.array([1.0, 1.0, 3.0])
    classes = np.array([2, 2, 0])
    assert is_mirror_symmetric(tri_lo, tri_hi, areas, classes, 0.0, 10.0)
    assert not is_mirror_symmetric(tri_lo, tri_hi, np.array([1.0, 4.0, 3.0]), classes, 0.0, 10.0)
