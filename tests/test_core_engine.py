"""The engine's contract and invariants, on real cadquery solids and trimesh shapes."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from SARWorkbench.core import Mesh, ResizeError, analyze, distortion_report, face_normals, resize
from SARWorkbench.core.ranges import merge_ranges
from SARWorkbench.ops.watertight import check_mesh

from . import shapes

SETTINGS = settings(max_examples=25, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


def protected_mask(mesh, an, i):
    normals, areas = face_normals(mesh.vertices, mesh.faces)
    return (np.abs(normals[:, i]) > an.axes[i].epsilon) & (areas > 0)


# --- the paper's analysis -------------------------------------------------------------------

def test_rounded_box_slabs_are_the_flat_runs():
    mesh = shapes.rounded_box(100, 50, 30, 5)
    an = analyze(mesh)
    for i, (extent, name) in enumerate([(100, "x"), (50, "y"), (30, "z")]):
        axis = an.axis(name)
        assert axis.strategy == "slabs"
        # one slab between the two fillets: the flat run, extent minus two radii
        assert [(round(s.lo, 6), round(s.hi, 6)) for s in axis.slabs] == [(-extent / 2 + 5, extent / 2 - 5)]
        assert axis.slabs[0].ratio == 1.0
        assert axis.min_extent == pytest.approx(10.0, abs=1e-9)


def test_one_pass_geometry_equals_the_whole_array_figures(monkeypatch):
    # blocks of 7 triangles: the pass crosses many block ends, a partial last block included
    from SARWorkbench.core import mesh as mesh_module

    monkeypatch.setattr(mesh_module, "BLOCK", 7)
    rng = np.random.default_rng(3)
    vertices = rng.normal(size=(40, 3)) * 100.0
    faces = rng.integers(0, 40, size=(101, 3))
    faces[5] = (2, 2, 9)  # degenerate: a zero normal
    origin = np.array([1.5, -2.0, 0.25])
    geometry = mesh_module.face_geometry(vertices, faces, origin)
    corners = vertices[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normals, axis=1)
    unit = normals / np.where(length > 0, length, 1.0)[:, None]
    np.testing.assert_allclose(geometry.normals, unit, atol=1e-12)
    np.testing.assert_allclose(geometry.areas, 0.5 * length, rtol=1e-12)
    assert not geometry.normals[5].any()
    np.testing.assert_array_equal(geometry.lo, corners.min(axis=1).T)
    np.testing.assert_array_equal(geometry.hi, corners.max(axis=1).T)
    np.testing.assert_allclose(geometry.flux, np.einsum("ij,ij->i", unit, corners.mean(axis=1) - origin),
                               rtol=1e-9, atol=1e-9)
    # the normals alone, blockwise and from whole columns, bit for bit the same as the pass
    blockwise = face_normals(vertices, faces)
    whole = face_normals(vertices, faces, mesh_module.corner_columns(vertices, faces))
    for normals_, areas_ in (blockwise, whole):
        np.testing.assert_array_equal(normals_, geometry.normals)
        np.testing.assert_array_equal(areas_, geometry.areas)


def test_merge_ranges_matches_a_brute_force_union():
    rng = np.random.default_rng(7)
    lo = rng.uniform(0, 100, 300)
    hi = lo + rng.exponential(0.4, 300)
    merged = merge_ranges(lo, hi)
    grid = np.linspace(0, 101, 20001)
    covered = ((grid[:, None] >= lo) & (grid[:, None] <= hi)).any(axis=1)
    ours = ((grid[:, None] >= merged[:, 0]) & (grid[:, None] <= merged[:, 1])).any(axis=1)
    assert np.array_equal(covered, ours)
    assert np.all(merged[1:, 0] > merged[:-1, 1])


@pytest.mark.parametrize("count", [1, 3, 8, 9, 40])
def test_crossing_triangles_by_comparison_and_by_search_agree(count):
    # up to FEW_KNOTS knots the triangles are compared with each knot, above they are searched
    from SARWorkbench.core import tol
    from SARWorkbench.core.folds import crossing_triangles

    rng = np.random.default_rng(count)
    lo = rng.integers(0, 50, 2000).astype(float)  # integer grid: ranges end on knots often
    hi = lo + rng.integers(0, 6, 2000)
    knots = np.sort(rng.choice(np.arange(50.0), count, replace=False))
    inside = (lo[:, None] < knots[None, :]) & (knots[None, :] < hi[:, None])
    expected = np.flatnonzero(inside.any(axis=1))
    np.testing.assert_array_equal(crossing_triangles(lo, hi, knots), expected)
    assert (count <= tol.FEW_KNOTS) == (count in (1, 3, 8))


def test_short_runs_keep_their_size_and_zero_reproduces_the_paper():
    bar = shapes.stepped_bar()
    ours = analyze(bar).axis("x")
    paper = analyze(bar, short_run=0, strategies=(), fold_check=False).axis("x")
    assert [(s.lo, s.hi) for s in paper.slabs] == [(0, 100), (110, 125), (135, 300)]
    assert [s.active for s in paper.slabs] == [True, True, True]
    assert [s.active for s in ours.slabs] == [True, False, True]
    assert ours.slabs[1].ratio == 0.0
    assert sum(s.ratio for s in ours.slabs) == pytest.approx(1.0)
    assert paper.slabs[0].ratio == pytest.approx(100 / 280)
    out = resize(bar, analyze(bar), (400, None, None))
    moved = out.vertices[:, 0]
    inside_short = (bar.vertices[:, 0] >= 110) & (bar.vertices[:, 0] <= 125)
    # the short run translates as a block: its length along x is unchanged
    assert np.ptp(moved[inside_short]) == pytest.approx(15.0, abs=1e-9)


def test_switching_a_slab_off_and_adding_one_by_hand():
    bar = shapes.stepped_bar()
    off = analyze(bar, disabled={"x": [0]}).axis("x")
    assert [s.active for s in off.slabs] == [False, False, True]
    assert off.min_extent == pytest.approx(300 - 165)
    hand = analyze(bar, manual={"x": [(105, 108)]}).axis("x")
    added = [s for s in hand.slabs if s.manual]
    assert len(added) == 1 and added[0].active and (added[0].lo, added[0].hi) == (105, 108)
    with pytest.raises(ResizeError, match="no slab 7 to switch off on this axis: it has 3"):
        analyze(bar, disabled={"x": [7]})


# --- the resize: properties that must hold --------------------------------------------------

sizes = st.tuples(st.floats(0.3, 3.0), st.floats(0.3, 3.0), st.floats(0.3, 3.0))
anchors = st.sampled_from(["min", "center", "max"])


def _targets(an, factors):
    """Targets between the minimum and factor * extent, kept above the minimum."""
    out = []
    for axis, f in zip(an.axes, factors):
        out.append(max(axis.extent * f, axis.min_extent + 0.01 * axis.extent + 1e-6))
    return out


@SETTINGS
@given(factors=sizes, anchor=anchors)
def test_extents_exact_protected_translate_watertight_kept(factors, anchor):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    an = analyze(mesh)
    target = _targets(an, factors)
    out = resize(mesh, an, target, anchor=anchor)
    assert np.array_equal(out.faces, mesh.faces)
    np.testing.assert_allclose(out.extents, target, rtol=1e-12, atol=1e-9)
    # protected triangles only translate, on every axis they are protected on
    for i in range(3):
        prot = protected_mask(mesh, an, i)
        before = mesh.vertices[mesh.faces[prot]]
        after = out.vertices[out.faces[prot]]
        edges_before = before - before[:, :1]
        edges_after = after - after[:, :1]
        np.testing.assert_allclose(edges_after[:, :, i], edges_before[:, :, i], atol=1e-9)
    assert check_mesh(out)["is_watertight"]
    lo_before, hi_before = mesh.bounds
    lo_after, hi_after = out.bounds
    expect = {"min": lo_before, "max": hi_before - np.array(target),
              "center": (lo_before + hi_before) / 2 - np.array(target) / 2}[anchor]
    np.testing.assert_allclose(lo_after, expect, atol=1e-9)


@SETTINGS
@given(factor=st.floats(0.2, 4.0), axis=st.integers(0, 2))
def test_map_is_strictly_increasing(factor, axis):
    mesh = shapes.bench()
    an = analyze(mesh)
    a = an.axes[axis]
    target = max(a.extent * factor, a.min_extent + 1e-3 * a.extent)
    size = [None] * 3
    size[axis] = target
    x = np.linspace(a.lo, a.hi, 5001)
    probe = Mesh(np.column_stack([x, x, x]) * 0 + np.eye(3)[axis] * x[:, None] +
                 (1 - np.eye(3)[axis]) * mesh.vertices[0], np.zeros((0, 3), int))
    from SARWorkbench.core import axis_maps
    axis_map = axis_maps(an, size)[axis]
    mapped = axis_map(an.sample_points(probe)[:, axis])
    assert np.all(np.diff(mapped) > 0)


def test_resizing_to_the_current_size_is_the_identity():
    mesh = shapes.bench()
    an = analyze(mesh)
    out = resize(mesh, an, tuple(an.extents))
    assert np.array_equal(out.vertices, mesh.vertices)
    out = resize(mesh, an, (None, None, None))
    assert np.array_equal(out.vertices, mesh.vertices)


@SETTINGS
@given(factors=sizes)
def test_a_to_b_and_back_returns_a(factors):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    an = analyze(mesh)
    b = resize(mesh, an, _targets(an, factors))
    back = resize(b, analyze(b), tuple(an.extents))
    np.testing.assert_allclose(back.vertices, mesh.vertices, atol=1e-9 * an.extents.max())


def test_bench_legs_keep_their_section_and_seat_edges_their_radius():
    mesh = shapes.bench(1200, 400, 450)
    an = analyze(mesh)
    out = resize(mesh, an, (1800, 500, 600), anchor="center")
    np.testing.assert_allclose(out.extents, (1800, 500, 600), atol=1e-9)
    report = distortion_report(mesh, out)
    assert report["normal_change_deg"] < 1e-6
    for name in "xyz":
        assert report["rigid_edge_error"][name] < 1e-9


def test_no_triangle_folds_inside_the_limits():
    """A noisy mesh has triangles spanning slab ends: none may turn over at allowed sizes."""
    rng = np.random.default_rng(3)
    base = shapes.bench()
    noisy = Mesh(base.vertices + rng.normal(0, 0.02, base.vertices.shape), base.faces)
    an = analyze(noisy)
    normals, areas = face_normals(noisy.vertices, noisy.faces)
    for i, axis in enumerate(an.axes):
        if not axis.can_resize:
            continue
        top = min(axis.max_extent, axis.extent * 4)
        for target in np.linspace(axis.min_extent, top, 9)[1:-1]:
            size = [None] * 3
            size[i] = target
            out = resize(noisy, an, size)
            after, _ = face_normals(out.vertices, out.faces)
            dots = np.einsum("ij,ij->i", normals, after)
            corners = noisy.vertices[noisy.faces]
            longest = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2).max(axis=1)
            thick = 2 * areas >= 1e-3 * axis.extent * longest
            assert np.all(dots[thick] > 0), (axis.name, target)


# --- beyond the paper -----------------------------------------------------------------------

def test_small_separate_parts_move_rigidly():
    mesh = shapes.box_with_knob()
    plain = analyze(mesh, strategies=())
    ours = analyze(mesh)
    x = ours.axis("x")
    assert plain.axis("x").strategy == "slabs"  # the box alone has a slab; the knob blocks part of it
    out = resize(mesh, ours, (900, None, None))
    knob = np.arange(8, mesh.num_vertices)  # trimesh box: 8 vertices, then the sphere
    shift = out.vertices[knob] - mesh.vertices[knob]
    np.testing.assert_allclose(shift - shift[0], 0, atol=1e-9)
    np.testing.assert_allclose(out.extents[0], 900, atol=1e-9)
    assert x.min_extent < 600


def test_knobs_covering_an_axis_fall_back_to_rigid_parts():
    """Knobs side by side on a bar cover its whole length: no slab until they move rigidly."""
    import trimesh

    rng = np.random.default_rng(5)
    bar = trimesh.creation.box(extents=(1000, 20, 20))
    knobs = []
    for k in range(12):
        knob = _lumpy_ball(rng, 55, subdivisions=1)
        knob.apply_translation((-480 + k * 87.3, 0, 60))
        knobs.append(knob)
    both = trimesh.util.concatenate([bar] + knobs)
    mesh = Mesh(both.vertices, both.faces)
    assert analyze(mesh, strategies=()).axis("x").strategy == "none"
    x = analyze(mesh).axis("x")
    # the two end knobs reach past the bar's ends: they hold the extent and keep their place
    assert x.strategy == "rigid-parts" and x.num_rigid_parts == 10
    out = resize(mesh, analyze(mesh), (1500, None, None))
    np.testing.assert_allclose(out.extents[0], 1500, atol=1e-9)
    report = distortion_report(mesh, out)
    assert report["rigid_edge_error"]["x"] < 1e-9


def test_slightly_rotated_part_epsilon_and_natural_frame():
    box = shapes.rounded_box(200, 80, 40, 4)
    turned = shapes.rotated(box, 2.5)
    own = analyze(turned)
    x = own.axis("x")
    assert analyze(turned, strategies=()).axis("x").strategy == "none"
    # faces 2.5 degrees off lean 0.044 on x: only the gently curved tier stretches them
    assert x.strategy == "soft" and all(s.kind == "soft" for s in x.active_slabs)
    out = resize(turned, own, (300, None, None))
    report = distortion_report(turned, out)
    assert report["normal_change_deg"] < 1.0
    np.testing.assert_allclose(out.extents[0], 300, atol=1e-9)

    natural = analyze(turned, frame="natural")
    from SARWorkbench.core.frame import rotation_deg
    assert rotation_deg(natural.frame) == pytest.approx(2.5, abs=0.01)
    assert natural.axis("x").strategy == "slabs"
    np.testing.assert_allclose(natural.extents, (200, 80, 40), atol=1e-9)
    out = resize(turned, natural, (300, None, None))
    in_frame = out.vertices @ natural.frame.T
    np.testing.assert_allclose(np.ptp(in_frame, axis=0), (300, 80, 40), atol=1e-9)
    assert distortion_report(turned, out)["normal_change_deg"] < 1e-6


def _lumpy_ball(rng, radius, subdivisions=3):
    """An icosphere with radial noise: no face is parallel to any axis, as in organic models."""
    import trimesh

    ball = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    ball.vertices *= rng.uniform(0.9, 1.1, (len(ball.vertices), 1))
    return ball


def test_a_sphere_grows_into_a_capsule():
    """Facets around the equator lean less than 0.1 on the axis: with epsilon raised within the
    budget they stretch, so the sphere grows like a capsule, its caps keeping their shape."""
    import trimesh

    ball = trimesh.creation.icosphere(subdivisions=3, radius=50)
    mesh = Mesh(ball.vertices, ball.faces)
    an = analyze(mesh)
    assert an.axis("x").strategy == "soft"
    out = resize(mesh, an, (150, None, None))
    report = distortion_report(mesh, out)
    assert report["rigid_edge_error"]["x"] < 1e-9 and report["normal_change_deg"] < 1.0


def test_organic_shape_reports_none_and_refuses():
    ball = _lumpy_ball(np.random.default_rng(1), 50)
    mesh = Mesh(ball.vertices, ball.faces)
    an = analyze(mesh)
    assert all(a.strategy == "none" for a in an.axes)
    assert all(a.notes for a in an.axes)
    with pytest.raises(ResizeError, match="cannot make the x 150: nothing along it can stretch") as error:
        resize(mesh, an, (150, None, None))
    assert error.value.unreachable


# --- refusals and bad input -----------------------------------------------------------------

def test_target_at_or_below_the_minimum_is_refused_with_the_minimum():
    mesh = shapes.rounded_box(100, 50, 30, 5)
    an = analyze(mesh)
    with pytest.raises(ResizeError, match="above 10") as error:
        resize(mesh, an, (10.0, None, None))
    assert error.value.axis == 0 and error.value.minimum == pytest.approx(10)
    resize(mesh, an, (10.001, None, None))


@pytest.mark.parametrize("size, message", [
    ((-5, None, None), "positive"), ((0, None, None), "positive"), (("wide", None, None), "number"),
    ((float("nan"), None, None), "positive"), ((float("inf"), None, None), "positive"),
    ((1, 2), "3 entries"), (5, "three numbers"),
])
def test_bad_sizes(size, message):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    with pytest.raises(ResizeError, match=message) as error:
        resize(mesh, analyze(mesh), size)
    assert not error.value.unreachable


@pytest.mark.parametrize("vertices, faces, message", [
    ([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], "non-finite"),
    ([[0, 0, np.inf], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], "non-finite"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]], "out of range"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, -1, 2]], "out of range"),
    ([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], r"\(n, 3\)"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1.5, 2]], "whole"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [["a", "b", "c"]], "integer"),
])
def test_bad_meshes_are_refused_clearly(vertices, faces, message):
    with pytest.raises(ResizeError, match=message):
        Mesh(np.array(vertices, dtype=float), np.array(faces))


def test_degenerate_triangles_neither_protect_nor_crash():
    box = shapes.rounded_box(100, 50, 30, 5)
    extra = np.array([[0, 0, 0], [10, 0, 0], [20, 0, 0]], float)  # collinear: zero area
    mesh = Mesh(np.vstack([box.vertices, extra]),
                np.vstack([box.faces, [[box.num_vertices, box.num_vertices + 1, box.num_vertices + 2]]]))
    an = analyze(mesh)
    assert [(s.lo, s.hi) for s in an.axis("x").slabs] == [(s.lo, s.hi) for s in analyze(box).axis("x").slabs]
    resize(mesh, an, (150, None, None))


def test_inputs_are_never_changed():
    mesh = shapes.rounded_box(100, 50, 30, 5)
    before = mesh.vertices.copy()
    an = analyze(mesh)
    resize(mesh, an, (150, 80, 20))
    assert np.array_equal(mesh.vertices, before)
    with pytest.raises(ValueError):
        mesh.vertices[0, 0] = 1.0  # read-only: caches against it stay valid


def test_flat_axis_is_reported():
    mesh = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    an = analyze(mesh)
    assert an.axis("z").strategy == "none" and "flat" in an.axis("z").notes[0]
    out = resize(mesh, an, (2, None, None))
    np.testing.assert_allclose(out.extents[:2], (2, 1))


def test_switching_off_a_slab_found_by_a_fallback():
    """Slab numbers are those of the finished analysis, whatever strategy found the slabs."""
    box = shapes.rounded_box(200, 80, 40, 4)
    turned = shapes.rotated(box, 2.5)
    x = analyze(turned).axis("x")
    assert x.strategy == "soft" and x.num_slabs >= 1
    off = analyze(turned, disabled={"x": list(range(x.num_slabs))}).axis("x")
    assert off.strategy == "soft" and not off.can_resize
    assert any("switched off" in note for note in off.notes)
    with pytest.raises(ResizeError, match="cannot make the x 300: nothing along it can stretch"):
        resize(turned, analyze(turned, disabled={"x": list(range(x.num_slabs))}), (300, None, None))


def test_switching_off_the_longest_slab_does_not_wake_short_runs():
    bar = shapes.stepped_bar()
    x = analyze(bar, disabled={"x": [2]}).axis("x")
    # the short run (15) stays short against the longest slab (165), switched off or not
    assert [s.active for s in x.slabs] == [True, False, False]
    assert x.slabs[0].ratio == 1.0


@pytest.mark.parametrize("run, message", [
    ((5, -5), "lo < hi"), ((400, 500), "outside"), ((float("nan"), 5), "finite"), (("a", 5), "two numbers"),
])
def test_bad_slabs_by_hand_are_refused(run, message):
    with pytest.raises(ResizeError, match=message):
        analyze(shapes.stepped_bar(), manual={"x": [run]})


def test_a_slab_by_hand_reaching_past_the_part_is_clipped_and_extents_stay_exact():
    bar = shapes.stepped_bar()
    an = analyze(bar, manual={"x": [(250, 500)]})
    out = resize(bar, an, (450, None, None))
    np.testing.assert_allclose(out.extents[0], 450, atol=1e-9)
    assert an.axis("x").min_extent >= 0


def test_an_analysis_resizes_only_its_own_mesh():
    mesh = shapes.rounded_box(100, 50, 30, 5)
    an = analyze(mesh)
    moved = Mesh(mesh.vertices + 1000.0, mesh.faces)
    with pytest.raises(ResizeError, match="another mesh"):
        resize(moved, an, (150, None, None))
    equal = Mesh(np.array(mesh.vertices), np.array(mesh.faces))
    np.testing.assert_allclose(resize(equal, an, (150, None, None)).extents[0], 150)


def test_parts_too_far_from_the_origin_are_refused():
    near = shapes.rounded_box(100, 50, 30, 5)
    for offset in (1e12, 1e300):
        far = Mesh(near.vertices + offset, near.faces)
        with pytest.raises(ResizeError, match="too far from the origin"):
            analyze(far)
    analyze(Mesh(near.vertices + 1e6, near.faces))  # a kilometre off in mm is fine


def test_thin_stretch_is_noted():
    import trimesh

    # two lumpy balls, a hair apart, on a flat bar: only the hair between them can stretch
    rng = np.random.default_rng(2)
    left, right = _lumpy_ball(rng, 50), _lumpy_ball(rng, 50)
    left.apply_translation((-left.bounds[1][0] - 0.5, 0, 0))
    right.apply_translation((-right.bounds[0][0] + 0.5, 0, 0))
    bar = trimesh.creation.box(extents=(120, 10, 10))
    both = trimesh.util.concatenate([left, right, bar])
    x = analyze(Mesh(both.vertices, both.faces), strategies=()).axis("x")
    assert 0 < x.active_length / x.extent < 0.02
    assert any("of x stretches" in note and "check the result" in note for note in x.notes)


def test_a_refusal_carries_its_reason_and_is_worded_in_the_users_terms():
    from SARWorkbench.core.errors import refusal_text

    box = shapes.rounded_box()
    an = analyze(box)
    with pytest.raises(ResizeError) as error:
        resize(box, an, (an.axis("x").min_extent * 0.5, None, None))
    refusal = error.value
    assert (refusal.axis, refusal.reason) == (0, "protected")
    assert refusal.minimum == pytest.approx(an.axis("x").min_extent)
    words = refusal_text(refusal, ("width", "depth", "height"), "cm", 0.1)
    assert words == (f"cannot make the width {refusal.target * 0.1:.6g} cm: it must stay above "
                     f"{refusal.minimum * 0.1:.6g} cm (protected features take that much)")
    assert str(refusal.worded(("width", "depth", "height"), "cm", 0.1)) == words
