"""Texture coordinates after a resize: both modes, on box-mapped shapes and random UV layouts."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from SARWorkbench.core import Mesh, ResizeError, analyze, face_normals, resize
from SARWorkbench.core import axis_maps
from SARWorkbench.core.uv import (box_uvs, correct_uvs, jacobian_error, uv_islands, uv_jacobians,
                                  uv_shares)

from . import shapes
from .test_uv_helpers import (is_continuous, kept_share, plain_box, relayout, resized, soup,
                              textured)

SETTINGS = settings(max_examples=20, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])

#: Float noise bound for "kept exactly": cadquery's tessellation leaves ~1e-9 relative noise in
#: flat faces' Jacobians, far under the 1e-4 the figures use.
EXACT = 1e-6

SHAPES = ("box", "rounded_box", "bench", "stepped_bar", "knob_box")


# --- the gradient rule: every Jacobian kept ---------------------------------------------------

@pytest.mark.parametrize("name", SHAPES)
@pytest.mark.parametrize("axis", [0, 1, 2])
def test_gradient_keeps_every_jacobian_on_box_mapped_shapes(name, axis):
    mesh = textured(name)
    an = analyze(mesh)
    if not an.axes[axis].can_resize:
        pytest.skip(f"{name} cannot resize along {'xyz'[axis]}")
    for factor in (1.7, 0.5 * (1 + an.axes[axis].min_extent / an.axes[axis].extent)):
        out, _ = resized(mesh, axis, factor, an=an)
        error, valid = jacobian_error(mesh, out)
        assert error[valid].max() < EXACT
        assert is_continuous(mesh, out)


@SETTINGS
@given(seed=st.integers(0, 10**6), axis=st.sampled_from([0, 1, 2]),
       factor=st.floats(0.45, 3.0).filter(lambda f: abs(f - 1) > 0.05), anchor=st.sampled_from(["min", "center", "max"]))
def test_gradient_handles_rotated_mirrored_uneven_layouts(seed, axis, factor, anchor):
    """Any affine layout per island (turned, mirrored, u and v densities apart, each island its
    own texel density) keeps every Jacobian and every island continuous."""
    mesh = relayout(textured("rounded_box"), seed)
    an = analyze(mesh)
    out, _ = resized(mesh, axis, factor, anchor=anchor, an=an)
    error, valid = jacobian_error(mesh, out)
    assert error[valid].max() < EXACT
    assert is_continuous(mesh, out)
    # and the texture really moved where the surface stretched: not a no-op
    assert not np.array_equal(out.uvs, mesh.uvs)


def test_naive_scaling_smears_what_the_gradient_rule_keeps():
    mesh = textured("rounded_box")
    off, an = resized(mesh, 0, 1.8, mode="off")
    ours, _ = resized(mesh, 0, 1.8, an=an)
    assert kept_share(mesh, ours) == 1.0
    assert kept_share(mesh, off) < 0.5  # the front, back, top and bottom smear


def test_a_triangle_soup_is_connected_where_its_corners_coincide():
    mesh = relayout(textured("rounded_box"), 3)
    loose = soup(mesh)
    assert len(np.unique(uv_islands(loose)[1])) == len(np.unique(uv_islands(mesh)[1]))
    out, _ = resized(loose, 0, 1.6)
    error, valid = jacobian_error(loose, out)
    assert error[valid].max() < EXACT
    assert is_continuous(loose, out)
    # the soup's corners get exactly the UVs the shared vertices get
    ref, _ = resized(mesh, 0, 1.6)
    assert np.allclose(out.uvs, ref.uvs[mesh.faces.ravel()], rtol=0, atol=1e-12)


def test_faces_facing_the_axis_are_never_distorted():
    """Faces with |n . axis| >= lambda keep their Jacobian for any lambda, even where they share
    vertices with stretched faces (one island over a chamfer)."""
    bar = shapes.stepped_bar()
    # one planar projection for the whole bar: every face, chamfers included, in one island
    uvs = bar.vertices[:, [0, 1]] / 20.0 + bar.vertices[:, [2, 2]] / 35.0
    mesh = Mesh(bar.vertices, bar.faces, uvs)
    assert len(np.unique(uv_islands(mesh)[1])) == 1
    normals, _ = face_normals(mesh.vertices, mesh.faces)
    for lam in (0.3, 0.5, 0.8, 0.95):
        an = analyze(mesh)
        out = resize(mesh, an, (450, None, None), uv_lambda=lam)
        error, valid = jacobian_error(mesh, out)
        facing = valid & (np.abs(normals[:, 0]) >= lam)
        assert facing.any()
        assert error[facing].max() < EXACT


def test_rates_come_from_the_island_and_lambda_filters_them():
    mesh = textured("box")
    an = analyze(mesh)
    shares = uv_shares(mesh, an)
    w = an.axes[0].share_coordinate(an.sample_points()[:, 0])
    # box mapping, 25 mm a repeat: -y face has u = x / 25, so a growth moves u by 1/25 per mm
    # of it that lies below the vertex: Q = (1/25, 0) * w(x)
    front = np.flatnonzero(np.isclose(mesh.vertices[:, 1], mesh.vertices[:, 1].min()))
    welded, islands = uv_islands(mesh)
    front_island = np.bincount(islands[front]).argmax()
    on_front = islands == front_island
    assert np.allclose(shares[on_front, 0, 0], np.outer(w[on_front], [1 / 25, 0]))
    w_z = an.axes[2].share_coordinate(an.sample_points()[:, 2])
    assert np.allclose(shares[on_front, 2, 0], np.outer(w_z[on_front], [0, 1 / 25]))
    assert np.allclose(shares[on_front, 1], 0)  # a face facing y gives no rate along y
    # the end faces (normal x) translate only: their corners' UVs move alike
    normals, _ = face_normals(mesh.vertices, mesh.faces)
    for end in (mesh.vertices[:, 0].min(), mesh.vertices[:, 0].max()):
        corners = np.unique(mesh.faces[(np.abs(normals[:, 0]) > 0.99)
                                       & np.isclose(mesh.vertices[mesh.faces[:, 0], 0], end)])
        for island in np.unique(islands[corners]):
            q = shares[corners[islands[corners] == island], 0, 0]
            assert np.allclose(q, q[0])


def test_rates_are_cached_per_mode_and_lambda():
    mesh = textured("rounded_box")
    an = analyze(mesh)
    first = uv_shares(mesh, an)
    assert uv_shares(mesh, an) is first
    assert uv_shares(mesh, an, "gradient", 0.8) is first
    paper = uv_shares(mesh, an, "paper")
    assert paper is not first and uv_shares(mesh, an, "paper") is paper
    assert uv_shares(mesh, an, "gradient", 0.5) is not first
    assert not first.flags.writeable
    # a mesh with other UVs on the same geometry is not served the cached shares
    other = relayout(mesh, 5)
    assert not np.array_equal(uv_shares(other, an), first)


def test_correct_uvs_is_exactly_the_linear_form():
    mesh = relayout(textured("rounded_box"), 11)
    an = analyze(mesh)
    size = an.extents * np.array([1.3, 0.7, 1.1])
    maps = axis_maps(an, size)
    for mode in ("gradient", "paper"):
        shares = uv_shares(mesh, an, mode)
        expected = np.array(mesh.uvs)
        for i, m in enumerate(maps):
            for c, direction in m.terms:
                expected += c * shares[:, i, ("grow", "shrink", "deep").index(direction)]
        assert np.array_equal(correct_uvs(mesh, an, maps, mode), expected)


def test_the_input_is_never_changed():
    mesh = relayout(textured("bench"), 2)
    vertices, uvs = mesh.vertices.copy(), mesh.uvs.copy()
    for mode in ("gradient", "paper", "off"):
        resized(mesh, 0, 1.4, mode=mode)
    assert np.array_equal(mesh.vertices, vertices) and np.array_equal(mesh.uvs, uvs)
    with pytest.raises(ValueError):
        mesh.uvs[0, 0] = 1.0  # read-only


def test_resize_in_a_natural_frame_keeps_the_jacobians():
    turned = shapes.rotated(shapes.rounded_box(), 7.0)
    mesh = relayout(box_uvs(turned, 25.0), 4)
    an = analyze(mesh, frame="natural")
    assert an.frame is not None
    out = resize(mesh, an, (an.extents[0] * 1.5, None, None))
    error, valid = jacobian_error(mesh, out)
    assert error[valid].max() < EXACT


def test_rigid_parts_keep_their_texture():
    mesh = textured("knob_box")
    out, an = resized(mesh, 0, 1.5)
    error, valid = jacobian_error(mesh, out)
    assert error[valid].max() < EXACT


def test_degenerate_and_colour_swatch_triangles_do_not_break_anything():
    box = plain_box(divisions=1)
    # an atlas swatch: every corner of the top at one UV; a sliver triangle appended
    mesh = box_uvs(box, 25.0)
    uvs = mesh.uvs.copy()
    normals, _ = face_normals(mesh.vertices, mesh.faces)
    uvs[mesh.faces[normals[:, 2] > 0.99]] = (0.5, 0.5)
    vertices = np.vstack([mesh.vertices, [[0, 0, 0], [1, 0, 0], [2, 0, 0]]])
    faces = np.vstack([mesh.faces, [[len(vertices) - 3, len(vertices) - 2, len(vertices) - 1]]])
    uvs = np.vstack([uvs, [[0, 0], [1, 1], [0, 1]]])
    mesh = Mesh(vertices, faces, uvs)
    out, _ = resized(mesh, 0, 1.5)
    error, valid = jacobian_error(mesh, out)
    assert not valid[-1]
    assert error[valid].max() < EXACT
    assert np.isfinite(out.uvs).all()


# --- the paper's rule -------------------------------------------------------------------------

def test_paper_rule_is_exact_on_its_precondition():
    """Equal u and v density everywhere, no rotation: the paper's rule keeps the plain box."""
    mesh = textured("box")
    for axis in range(3):
        out, _ = resized(mesh, axis, 1.6, mode="paper")
        error, valid = jacobian_error(mesh, out)
        assert error[valid].max() < EXACT
        assert is_continuous(mesh, out)


def test_paper_rule_reads_scale_factor_axis_and_correlation():
    # a strip along x: u runs against x (negative correlation) at 1/40 per mm, v along z at 1/40
    x = np.linspace(0, 200, 6)
    vertices = np.array([(xi, 0.0, z) for xi in x for z in (0.0, 30.0)])
    faces = np.array([(2 * k, 2 * k + 2, 2 * k + 1) for k in range(5)] +
                     [(2 * k + 1, 2 * k + 2, 2 * k + 3) for k in range(5)])
    uvs = np.column_stack([-vertices[:, 0] / 40.0, vertices[:, 2] / 40.0])
    mesh = Mesh(vertices, faces, uvs)
    an = analyze(mesh)
    shares = uv_shares(mesh, an, "paper")
    for axis, rate in ((0, [-1 / 40, 0]), (2, [0, 1 / 40])):
        w = an.axes[axis].share_coordinate(an.sample_points()[:, axis])
        moving = w > 0
        assert moving.any()
        assert np.allclose(shares[moving, axis, 0] / w[moving, None], rate)


def test_paper_rule_assumes_equal_densities_and_the_gradient_rule_does_not():
    mesh = box_uvs(plain_box(), 25.0, scale=(1.0, 2.5))  # v denser than u
    for axis, paper_fails in ((0, True), (2, True)):
        paper, an = resized(mesh, axis, 1.6, mode="paper")
        ours, _ = resized(mesh, axis, 1.6, an=an)
        assert kept_share(mesh, ours) == 1.0
        assert kept_share(mesh, paper) < 0.9


def test_paper_rule_has_one_scale_factor_for_islands_of_different_density():
    mesh = relayout(textured("rounded_box"), 9, mirror=False)
    paper, an = resized(mesh, 0, 1.6, mode="paper")
    ours, _ = resized(mesh, 0, 1.6, an=an)
    assert kept_share(mesh, ours) == 1.0
    assert kept_share(mesh, paper) < kept_share(mesh, ours)


def test_paper_rule_keeps_islands_continuous():
    mesh = relayout(textured("bench"), 1)
    out, _ = resized(mesh, 0, 1.5, mode="paper")
    assert is_continuous(mesh, out)


# --- the measure ------------------------------------------------------------------------------

def test_jacobian_matches_a_finite_difference():
    rng = np.random.default_rng(1)
    vertices = rng.normal(size=(3, 3))
    uvs = rng.normal(size=(3, 2))
    jac, valid = uv_jacobians(vertices, np.array([[0, 1, 2]]), uvs)
    assert valid[0]
    # J maps each edge to its UV edge and the normal to zero
    for a, b in ((0, 1), (0, 2), (1, 2)):
        assert np.allclose(jac[0] @ (vertices[b] - vertices[a]), uvs[b] - uvs[a])
    normal = np.cross(vertices[1] - vertices[0], vertices[2] - vertices[0])
    assert np.allclose(jac[0] @ normal, 0)


def test_jacobian_error_sees_smearing_and_ignores_translation():
    mesh = textured("box")
    moved = Mesh(mesh.vertices + 13.0, mesh.faces, mesh.uvs + 0.25)
    error, valid = jacobian_error(mesh, moved)
    assert error[valid].max() < 1e-12
    stretched = Mesh(mesh.vertices * [1.5, 1, 1], mesh.faces, mesh.uvs)
    error, valid = jacobian_error(mesh, stretched)
    normals, _ = face_normals(mesh.vertices, mesh.faces)
    along_x = valid & (np.abs(normals[:, 0]) < 0.5)
    assert np.allclose(error[along_x], 1 / 3 / np.sqrt(2))  # du/dx: 1/25 -> 1/37.5 of sqrt(2)/25


# --- bad input --------------------------------------------------------------------------------

def test_bad_input_is_refused_with_a_clear_error():
    mesh = textured("box")
    an = analyze(mesh)
    bad = mesh.uvs.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ResizeError, match="uv 3 has a non-finite value"):
        Mesh(mesh.vertices, mesh.faces, bad)
    with pytest.raises(ResizeError, match="uvs must be an"):
        Mesh(mesh.vertices, mesh.faces, mesh.uvs[:-1])
    with pytest.raises(ResizeError, match="unknown uv mode"):
        resize(mesh, an, (200, None, None), uv="magic")
    with pytest.raises(ResizeError, match="uv_lambda"):
        resize(mesh, an, (200, None, None), uv_lambda=1.5)
    with pytest.raises(ResizeError, match="uv_lambda"):
        uv_shares(mesh, an, uv_lambda="high")
    with pytest.raises(ResizeError, match="no UVs"):
        uv_shares(Mesh(mesh.vertices, mesh.faces), an)
    with pytest.raises(ResizeError, match="vertices"):
        uv_shares(textured("rounded_box"), an)


def test_a_mesh_without_uvs_resizes_as_before():
    mesh = plain_box()
    out = resize(mesh, analyze(mesh), (200, None, None))
    assert out.uvs is None


def test_shares_are_worked_out_for_the_axes_a_resize_changes_and_kept_through_a_pickle():
    import pickle

    mesh = textured("box")
    an = analyze(mesh)
    full = uv_shares(mesh, an)  # every axis, on an analysis of its own
    assert np.any(full[:, 0]) and np.any(full[:, 2])
    fresh = analyze(mesh)
    size = list(fresh.extents)
    size[0] *= 1.4
    corrected = correct_uvs(mesh, fresh, axis_maps(fresh, [size[0], None, None]))
    width_only = uv_shares(mesh, fresh, axes=())
    assert np.array_equal(width_only[:, 0], full[:, 0]) and np.any(width_only[:, 0])
    assert not np.any(width_only[:, 1:])  # never asked for: never worked out
    assert np.array_equal(corrected, correct_uvs(mesh, an, axis_maps(an, [size[0], None, None])))
    restored = pickle.loads(pickle.dumps(fresh))
    later = uv_shares(restored.mesh, restored, axes=(1, 2))
    assert later is uv_shares(restored.mesh, restored) and not later.flags.writeable
    assert np.array_equal(later, full)
