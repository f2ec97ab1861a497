"""Rows of congruent elements (slats, spindles, cushions): found per axis, kept regular by a
resize (whole elements, gaps alike), stretched on request, laid out again at their pitch; and
the distribution's stretch kept crease-free and straight along straight members."""

import numpy as np
import pytest

from SARWorkbench.core import ResizeError, analyze, resize
from SARWorkbench.core import tol
from SARWorkbench.core.patterns import Pattern, part_patterns, pitch_runs, range_patterns, \
    regular_knots
from SARWorkbench.core.pitch import pitch_counts
from SARWorkbench.core.smooth import smooth_stretch, straight_parts

from . import shapes
from .test_core_parts import box, mesh_of


def slatted(slats=5, width=60.0, gap=10.0, offsets=()):
    """End frames, two rails and a row of slats along y (each its own part); ``offsets`` move
    slats off their place (then it is no row)."""
    pieces = [box((0, 0, 0), (40, 400, 400)), box((1160, 0, 0), (1200, 400, 400)),
              box((40, 0, 350), (1160, 20, 400)), box((40, 380, 350), (1160, 400, 400))]
    for k in range(slats):
        y0 = 30 + k * (width + gap) + (offsets[k] if k < len(offsets) else 0.0)
        pieces.append(box((40, y0, 400), (1160, y0 + width, 420)))
    return mesh_of(*pieces)


def slat_ranges(mesh, slats=5):
    """(slats, 2): each slat's y range (the slats' 8 vertices each come after the frame's 32)."""
    v = mesh.vertices[32:32 + 8 * slats, 1].reshape(slats, 8)
    return np.column_stack([v.min(axis=1), v.max(axis=1)])


# ---------------------------------------------------------------------------------------------
# finding rows


def test_pitch_runs_find_runs_of_one_pitch_only():
    assert pitch_runs([0, 10, 20, 30], 1000.0) == [(0, 4)]
    assert pitch_runs([0, 10, 20, 35, 50, 65], 1000.0) == [(0, 3), (3, 6)]
    assert pitch_runs([0, 10, 25], 1000.0) == []  # three positions, two pitches
    assert pitch_runs([0, 10], 1000.0) == []      # a pair is no row
    assert pitch_runs([0, 0, 0], 1000.0) == []    # parts in one place: no pitch


def test_congruent_parts_at_one_pitch_are_a_row_and_others_not():
    lo = np.array([[k * 70.0, 0, 0] for k in range(5)] + [[400.0, 0, 0]])
    hi = lo + [60.0, 500.0, 20.0]
    hi[-1] = lo[-1] + [80.0, 500.0, 20.0]  # a sixth part of another size joins no row
    rows = part_patterns(lo, hi, np.full(6, 12), 0, 1000.0)
    assert [r.tolist() for r in rows] == [[0, 1, 2, 3, 4]]
    # the same boxes shifted across the axis on one of them: not aligned, so a shorter row
    lo2 = lo.copy()
    lo2[2, 2] += 30.0
    hi2 = hi.copy()
    hi2[2, 2] += 30.0
    assert part_patterns(lo2, hi2, np.full(6, 12), 0, 1000.0) == []
    # another number of triangles: not the same part
    assert part_patterns(lo, hi, np.r_[12, 12, 14, 12, 12, 12], 0, 1000.0) == []


def test_protected_ranges_of_one_length_at_one_pitch_are_a_row():
    ranges = np.array([[0, 5], [100, 118], [150, 168], [200, 218], [250, 268], [400, 405]], float)
    rows = range_patterns(ranges, 1000.0)
    assert len(rows) == 1 and rows[0].tolist() == ranges[1:5].tolist()


def test_a_slatted_seat_shows_its_row_along_the_depth_only():
    an = analyze(slatted())
    y = an.axis("y")
    assert len(y.patterns) == 1
    row = y.patterns[0]
    assert row.count == 5 and row.source == "parts" and row.regular
    assert row.pitch == pytest.approx(70.0) and row.element_length == pytest.approx(60.0)
    assert not an.axis("x").patterns and not an.axis("z").patterns
    assert an.to_dict()["axes"]["y"]["patterns"][0]["count"] == 5


# ---------------------------------------------------------------------------------------------
# the regular map


def test_regular_knots_give_each_gap_an_equal_share_and_keep_elements_whole():
    elements = np.array([[10.0, 20.0], [30.0, 40.0], [50.0, 60.0], [70.0, 80.0]])
    # a share that favours the last gap and stretches the elements: uneven
    x = np.array([0.0, 10.0, 20.0, 30.0, 60.0, 70.0, 80.0, 100.0])
    w = np.array([0.0, 0.05, 0.1, 0.15, 0.25, 0.6, 0.65, 1.0])
    pattern = Pattern(0, elements, rigid=True)
    new_x, new_w = regular_knots(x, w, pattern, 1e-6)
    at = np.interp(elements.ravel(), new_x, new_w).reshape(-1, 2)
    np.testing.assert_allclose(at[:, 1] - at[:, 0], 0.0, atol=1e-12)     # whole elements
    gaps = at[1:, 0] - at[:-1, 1]
    np.testing.assert_allclose(gaps, gaps[0], rtol=1e-12)                 # gaps alike
    assert gaps.sum() == pytest.approx(np.interp(80.0, x, w) - np.interp(10.0, x, w))
    # outside the span nothing changed, and w still rises from 0 to 1
    for v in (0.0, 5.0, 10.0, 80.0, 90.0, 100.0):
        assert np.interp(v, new_x, new_w) == pytest.approx(np.interp(v, x, w), abs=1e-12)
    assert np.all(np.diff(new_w) >= 0) and new_w[0] == 0.0 and new_w[-1] == 1.0


def test_elements_side_by_side_that_stretch_stretch_alike():
    elements = np.array([[0.0, 10.0], [10.0, 20.0], [20.0, 30.0]])
    x = np.array([0.0, 5.0, 10.0, 12.0, 18.0, 20.0, 30.0])
    w = np.array([0.0, 0.3, 0.3, 0.4, 0.5, 0.5, 1.0])
    new_x, new_w = regular_knots(x, w, Pattern(0, elements), 1e-6)
    at = np.interp(elements.ravel(), new_x, new_w).reshape(-1, 2)
    np.testing.assert_allclose(at[:, 1] - at[:, 0], 1.0 / 3.0, rtol=1e-12)


def test_each_gap_keeps_what_it_protects_and_the_gaps_change_alike():
    # the middle gap stretches only in its second half, the first only in its first half
    elements = np.array([[0.0, 10.0], [20.0, 30.0], [40.0, 50.0]])
    x = np.array([0.0, 10.0, 15.0, 20.0, 30.0, 35.0, 40.0, 50.0])
    w = np.array([0.0, 0.0, 0.8, 0.8, 0.8, 0.8, 1.0, 1.0])
    new_x, new_w = regular_knots(x, w, Pattern(0, elements, rigid=True), 1e-6)

    def w_at(v):
        return np.interp(v, new_x, new_w)

    assert w_at(20.0) - w_at(10.0) == pytest.approx(0.5) and w_at(40.0) - w_at(30.0) == pytest.approx(0.5)
    assert w_at(20.0) == pytest.approx(w_at(15.0))    # gap 1's protected half stays put
    assert w_at(35.0) == pytest.approx(w_at(30.0))    # and gap 2's


def test_a_gap_where_the_plan_keeps_its_size_stretches_along_its_runs():
    elements = np.array([[0.0, 10.0], [20.0, 30.0], [40.0, 50.0]])
    x = np.array([0.0, 10.0, 20.0, 30.0, 40.0, 50.0])
    w = np.array([0.0, 0.0, 1.0, 1.0, 1.0, 1.0])       # the second gap's run is short: it keeps its size
    assert regular_knots(x, w, Pattern(0, elements, rigid=True), 1e-6) is None
    runs = np.array([[10.0, 20.0], [32.0, 36.0]])
    new_x, new_w = regular_knots(x, w, Pattern(0, elements, rigid=True), 1e-6, runs)
    assert np.interp(40.0, new_x, new_w) - np.interp(30.0, new_x, new_w) == pytest.approx(0.5)
    assert np.interp(32.0, new_x, new_w) == pytest.approx(np.interp(30.0, new_x, new_w))
    assert np.interp(40.0, new_x, new_w) == pytest.approx(np.interp(36.0, new_x, new_w))


@pytest.mark.parametrize("depth", [600.0, 370.0])
def test_a_slatted_seat_keeps_its_slats_and_equal_gaps(depth):
    mesh = slatted()
    out = resize(mesh, analyze(mesh), (None, depth, None))
    ranges = slat_ranges(out)
    np.testing.assert_allclose(ranges[:, 1] - ranges[:, 0], 60.0, atol=1e-9)
    gaps = ranges[1:, 0] - ranges[:-1, 1]
    np.testing.assert_allclose(gaps, gaps[0], atol=1e-9)
    assert np.ptp(out.vertices[:, 1]) == pytest.approx(depth)


def test_soft_cushions_side_by_side_change_alike_and_stretch_mode_does_not_insist():
    mesh, pieces = shapes.soft_sofa()
    an = analyze(mesh)
    assert any(p.count == 3 and p.regular for p in an.axis("x").patterns)
    target = an.axis("x").extent * 0.8

    def growth(out):
        return [np.ptp(out.vertices[pieces[f"seat{k}"], 0]) - np.ptp(mesh.vertices[pieces[f"seat{k}"], 0])
                for k in range(3)]

    regular = growth(resize(mesh, an, (target, None, None)))
    np.testing.assert_allclose(regular, regular[0], rtol=1e-9)
    stretched = growth(resize(mesh, an, (target, None, None), patterns="stretch"))
    assert np.ptp(stretched) > 1e-3  # the plain distribution treats the middle one differently
    assert sum(stretched) == pytest.approx(sum(regular), rel=1e-6)


def test_patterns_modes_are_checked():
    mesh = slatted()
    with pytest.raises(ResizeError, match="unknown patterns mode 'tidy'"):
        analyze(mesh, patterns="tidy")
    with pytest.raises(ResizeError, match="unknown patterns mode 'tidy'"):
        resize(mesh, analyze(mesh), (None, 500, None), patterns="tidy")
    stretched = analyze(mesh, patterns="stretch")
    assert stretched.parameters["patterns"] == "stretch"
    assert not any(p.regular for p in stretched.patterns) and stretched.patterns


# ---------------------------------------------------------------------------------------------
# by pitch


def test_pitch_counts_come_nearest_the_spacing():
    # between posts (margins): 9 elements of 24 in 1100 give gaps of 88.4
    count, gap = pitch_counts(1100.0, 24.0, 88.4, True)
    assert count == 9 and gap == pytest.approx(88.4)
    count, gap = pitch_counts(1500.0, 24.0, 88.4, True)
    assert count == 13 and gap == pytest.approx((1500 - 13 * 24) / 14)
    count, gap = pitch_counts(1000.0, 60.0, 10.0, False)   # first and last at the ends
    assert count == 14 and gap == pytest.approx((1000 - 14 * 60) / 13)


def test_by_pitch_a_deeper_seat_gets_more_slats_at_the_same_spacing():
    mesh = slatted()
    an = analyze(mesh)
    out = resize(mesh, an, (None, 540.0, None), patterns="pitch")
    assert np.ptp(out.vertices[:, 1]) == pytest.approx(540.0)
    parts = np.unique(np.searchsorted(np.arange(0, out.num_vertices, 8), np.arange(out.num_vertices), "right"))
    assert len(parts) == 4 + 7  # the frame, and 7 slats where 5 were
    slats = out.vertices[32:].reshape(-1, 8, 3)
    lo, hi = slats[:, :, 1].min(axis=1), slats[:, :, 1].max(axis=1)
    order = np.argsort(lo)
    lo, hi = lo[order], hi[order]
    np.testing.assert_allclose(hi - lo, 60.0, atol=1e-9)
    gaps = lo[1:] - hi[:-1]
    np.testing.assert_allclose(gaps, gaps[0], atol=1e-9)
    assert gaps[0] == pytest.approx(10.0, abs=3.0)  # the spacing, as near as whole slats allow
    # the same size by the regular rule keeps five slats and faces
    regular = resize(mesh, an, (None, 540.0, None))
    assert regular.num_faces == mesh.num_faces


# ---------------------------------------------------------------------------------------------
# straight and smooth


def test_the_stretch_ramps_instead_of_jumping():
    lengths = np.full(20, 1.0)
    middles = np.arange(20) + 0.5
    free = np.ones(20, bool)
    free[:5] = False
    c = np.where(free, 2.0, 0.0)
    out = smooth_stretch(c, lengths, middles, free, np.full(20, np.inf), 30.0, 20.0 * tol.GRID_CELLS / 256)
    assert float(np.dot(lengths, out)) == pytest.approx(30.0)
    assert np.all(out[~free] == 0.0)
    assert np.abs(np.diff(out)).max() <= tol.MAX_SLOPE_CHANGE * (1 + 1e-9)


def test_the_stretch_goes_back_where_the_distribution_put_it():
    """Bins the distribution left unstretched (their surface turns more) stay so: the amount
    the ramps take off goes back where the stretch was, not over every free bin."""
    lengths = np.full(40, 1.0)
    middles = np.arange(40) + 0.5
    free = np.ones(40, bool)
    c = np.zeros(40)
    c[10:30] = 1.0
    out = smooth_stretch(c, lengths, middles, free, np.full(40, np.inf), 20.0, 40.0 * tol.GRID_CELLS / 256)
    assert float(np.dot(lengths, out)) == pytest.approx(20.0)
    assert np.abs(np.diff(out)).max() <= tol.MAX_SLOPE_CHANGE * (1 + 1e-9)
    assert np.all(out[:10] == 0.0) and np.all(out[30:] == 0.0)


def test_a_run_enters_the_second_stage_of_a_shrink_shortened_by_the_first():
    """A 4 mm gap that gives 1 mm in the first stage has 3 mm left for the second: the axis
    cannot shrink past the point where those 3 mm are gone."""
    from SARWorkbench.core.slabs import AxisAnalysis, Slab

    gap = Slab(10.0, 14.0, True, 0.5, shrink_ratio=0.5, deep_ratio=0.5)
    other = Slab(20.0, 24.0, True, 0.5, shrink_ratio=0.5, deep_ratio=0.5)
    axis = AxisAnalysis("x", 0.0, 30.0, 0.0, (), (gap, other), "slabs", deep_from=-2.0)
    # first stage: 2 mm (1 mm from each gap); second: 3 mm left in each, at half the change
    assert axis.deepest_shrink == pytest.approx(-2.0 - 6.0)
    assert axis.min_extent == pytest.approx(22.0)


def test_a_straight_member_gets_one_stretch():
    lengths = np.full(10, 1.0)
    middles = np.arange(10) + 0.5
    free = np.ones(10, bool)
    c = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.5, 0.4, 0.3, 0.2, 0.1])
    out = smooth_stretch(c, lengths, middles, free, np.full(10, np.inf), float(c.sum()), 25.6,
                         members=np.array([[2.0, 6.0]]))
    np.testing.assert_allclose(out[2:6], out[2], rtol=1e-9)
    assert float(out.sum()) == pytest.approx(float(c.sum()))


def test_straight_parts_are_long_thin_and_straight():
    import trimesh

    bar = trimesh.creation.cylinder(radius=10, height=400, sections=24)
    bar.apply_transform(trimesh.transformations.rotation_matrix(0.6, [0, 1, 0]))
    bent = box((-200, -10, -10), (200, 10, 10)).subdivide().subdivide().subdivide()
    bent.vertices[:, 2] += 2e-4 * bent.vertices[:, 0] ** 2  # sags 8 mm over its 400
    cube = box((0, 0, 0), (50, 50, 50))
    points = np.vstack([bar.vertices, bent.vertices, cube.vertices])
    vertex_part = np.repeat([0, 1, 2], [len(bar.vertices), len(bent.vertices), len(cube.vertices)])
    np.testing.assert_array_equal(straight_parts(points, vertex_part, 3), [True, False, False])
