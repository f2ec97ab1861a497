"""Functional surfaces, kinds, the height rule of seating and beds, and named dimensions.

The parametric families are built with real cadquery; the corpus tests use the real furniture
models (catalogue frame, Y up).
"""

import functools
from pathlib import Path

import numpy as np
import pytest

from SARWorkbench.core import ResizeError, analyze, resize
from SARWorkbench.core.folds import folded
from SARWorkbench.core.function import KINDS


@functools.lru_cache(maxsize=None)
def family_mesh(name, **values):
    from pipeline.build import build, tessellate
    from pipeline.families import FAMILIES

    return tessellate(build(FAMILIES[name], dict(values)))


def family_stl(name, folder):
    """The family's default build written as folder/NAME.stl; returns its path."""
    import trimesh

    mesh = family_mesh(name)
    path = Path(folder) / f"{name}.stl"
    trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(path)
    return path


@functools.lru_cache(maxsize=None)
def family_analysis(name):
    return analyze(family_mesh(name))


def z_up_to_y_up(mesh):
    """The same model turned so that y is up (x stays, y becomes -z... as OBJ files hold it)."""
    v = mesh.vertices
    return mesh.replace(vertices=np.column_stack([v[:, 0], v[:, 2], -v[:, 1]]))


@pytest.mark.parametrize("family, kind, surfaces", [
    ("chair", "seating", {"seat"}),
    ("settee", "seating", {"seat", "arms"}),
    ("bed", "bed", {"sleeping"}),
    ("table", "table", {"top"}),
    ("bookcase", "storage", {"top"}),
])
def test_families_have_the_kind_and_surfaces_of_what_they_are(family, kind, surfaces):
    an = family_analysis(family)
    assert an.kind == kind
    assert {s.name for s in an.function.surfaces} == surfaces


@pytest.mark.parametrize("family, name, parameter", [
    ("chair", "seat_height", "seat_height"),
    ("settee", "seat_height", "seat_height"),
    ("settee", "arm_width", "arm_width"),
    ("bed", "sleeping_height", "sleeping_height"),
    ("table", "top_thickness", "top_thickness"),
])
def test_named_dimensions_measure_what_the_family_was_built_with(family, name, parameter):
    from pipeline.families import FAMILIES

    dimension = family_analysis(family).dimension(name)
    want = FAMILIES[family].parameter(parameter).default
    assert dimension.length == pytest.approx(want, abs=0.2)


def test_arm_width_spans_both_arms_mirrored():
    an = family_analysis("settee")
    arms = an.dimension("arm_width")
    (a0, a1), (b0, b1) = arms.ranges
    lo, hi = an.axes[arms.axis].lo, an.axes[arms.axis].hi
    assert arms.axis == 0 and a0 == pytest.approx(lo) and b1 == pytest.approx(hi)
    assert a1 - a0 == pytest.approx(b1 - b0)


def test_the_kind_is_read_from_the_geometry_whichever_axis_is_up():
    turned = z_up_to_y_up(family_mesh("chair"))
    an = analyze(turned, up="y")
    assert an.kind == "seating"
    assert an.dimension("seat_height").axis == 1
    assert an.dimension("seat_height").length == pytest.approx(460.0, abs=0.2)


@pytest.mark.parametrize("family, level", [("chair", 460.0), ("settee", 620.0), ("bed", 500.0)])
@pytest.mark.parametrize("scale", [1.15, 0.9])
def test_a_height_change_leaves_seat_arms_and_sleeping_surface_where_they_are(family, level, scale):
    mesh = family_mesh(family)
    an = family_analysis(family)
    target = an.axes[2].extent * scale
    out = resize(mesh, an, (None, None, target))
    z0, z1 = mesh.vertices[:, 2], out.vertices[:, 2]
    below = z0 <= level - 1.0
    assert np.abs(z1[below] - z0[below]).max() <= 1e-9 * target
    assert out.extents[2] == pytest.approx(target, rel=1e-9)


def test_the_plain_rule_moves_the_seat_and_the_kind_other_asks_for_it():
    mesh = family_mesh("chair")
    target = 1.15 * mesh.extents[2]
    seat = np.abs(mesh.vertices[:, 2] - 460.0) < 1e-6
    plain = resize(mesh, analyze(mesh, kind="other"), (None, None, target))
    ours = resize(mesh, family_analysis("chair"), (None, None, target))
    assert np.abs(plain.vertices[seat, 2] - 460.0).min() > 10.0   # the legs took part of it
    assert np.abs(ours.vertices[seat, 2] - 460.0).max() < 1e-9


def test_the_papers_rule_has_no_height_rule():
    mesh = family_mesh("chair")
    paper = analyze(mesh, short_run=0.0, strategies=(), fold_check=False)
    seat = np.abs(mesh.vertices[:, 2] - 460.0) < 1e-6
    out = resize(mesh, paper, (None, None, 1.15 * mesh.extents[2]))
    assert np.abs(out.vertices[seat, 2] - 460.0).min() > 10.0


def test_a_seat_at_the_top_takes_a_height_change_below():
    mesh = family_mesh("stool")
    an = analyze(mesh)
    assert an.kind == "seating" and an.function.keep == pytest.approx(mesh.extents[2])
    out = resize(mesh, an, (None, None, 500.0))
    assert out.extents[2] == pytest.approx(500.0)
    top = mesh.vertices[:, 2] >= mesh.extents[2] - 1e-6
    assert np.allclose(out.vertices[top, 2], 500.0)   # the legs took it: the seat rose with the top


def test_the_users_kind_overrides_and_bad_ones_are_refused():
    assert analyze(family_mesh("table"), kind="storage").kind == "storage"
    assert analyze(family_mesh("table"), kind="storage").function.found == "table"
    with pytest.raises(ResizeError, match="unknown kind"):
        analyze(family_mesh("table"), kind="sofa")
    with pytest.raises(ResizeError, match="up must be"):
        analyze(family_mesh("table"), up="w")
    assert set(KINDS) == {"seating", "bed", "table", "storage", "other"}


def test_a_seat_height_changes_the_legs_alone_and_moves_the_rest_rigidly():
    mesh = family_mesh("chair")
    an = family_analysis("chair")
    out = resize(mesh, an, dims={"seat_height": 500.0})
    z0, z1 = mesh.vertices[:, 2], out.vertices[:, 2]
    above = z0 >= 460.0 - 30.0   # the seat board and everything over it
    assert np.allclose(z1[above] - z0[above], 40.0, atol=1e-9)
    assert np.array_equal(out.vertices[:, :2], mesh.vertices[:, :2])
    assert out.extents[2] == pytest.approx(mesh.extents[2] + 40.0)
    assert not len(folded(mesh.vertices, out.vertices, mesh.faces, np.arange(mesh.num_faces)))


def test_sizes_and_dimensions_combine():
    mesh = family_mesh("settee")
    an = family_analysis("settee")
    out = resize(mesh, an, (2200.0, None, None), dims={"arm_width": 180.0})
    assert out.extents[0] == pytest.approx(2200.0)
    x0, x1 = mesh.vertices[:, 0], out.vertices[:, 0]
    # the inner face of the left arm (at x = 150) moved out by 30, the right arm's stayed 180 wide
    inner = np.abs(x0 - 150.0) < 1e-6
    assert np.allclose(x1[inner], 180.0, atol=1e-6)
    outer_right = np.abs(x0 - 1850.0) < 1e-6
    assert np.allclose(x1[outer_right], 2200.0 - 180.0, atol=1e-6)


def test_a_user_range_gets_its_new_length():
    mesh = family_mesh("chair")
    an = family_analysis("chair")
    out = resize(mesh, an, ranges=[("z", 0.0, 430.0, 460.0)])
    assert out.extents[2] == pytest.approx(mesh.extents[2] + 30.0)
    top = mesh.vertices[:, 2] >= 430.0
    assert np.allclose(out.vertices[top, 2] - mesh.vertices[top, 2], 30.0)


def test_a_dimension_its_range_cannot_take_is_refused_with_its_name_and_limit():
    an = family_analysis("chair")
    with pytest.raises(ResizeError) as caught:
        resize(family_mesh("chair"), an, dims={"seat_height": 20.0})
    error = caught.value
    assert error.dimension == "seat_height" and error.minimum is not None and error.minimum > 20.0
    assert "seat_height" in str(error) and error.unreachable
    with pytest.raises(ResizeError, match="no dimension 'arm_height'") as caught:
        resize(family_mesh("chair"), an, dims={"arm_height": 600.0})
    assert caught.value.reason == "no_dimension"
    with pytest.raises(ResizeError, match="overlap"):
        resize(family_mesh("chair"), an, dims={"seat_height": 480.0, "leg_height": 450.0})
    with pytest.raises(ResizeError, match="outside"):
        resize(family_mesh("chair"), an, ranges=[("z", 2000.0, 3000.0, 10.0)])


def test_analysis_dict_lists_kind_surfaces_and_dimensions():
    data = family_analysis("settee").to_dict()["function"]
    assert data["kind"] == "seating"
    names = {d["name"] for d in data["dimensions"]}
    assert {"seat_height", "arm_height", "back_height", "arm_width", "seat_depth", "leg_height"} <= names


# the corpus: real seating and beds, grown in height (catalogue frame: Y up)
KEPT_SEATS = ("couch", "bed1", "bed3", "armchair", "L_shaped_sofa", "chair2", "designChair", "oakChair")


@pytest.mark.parametrize("model", KEPT_SEATS)
def test_real_seating_and_beds_keep_their_seat_when_they_grow_taller(corpus, model):
    from scripts.looks_right import catalogue_rotations, load_catalogue_frame

    relative = f"blendswap-cc-0/{model}/{model}.obj"
    asset, mesh = load_catalogue_frame(corpus / relative, catalogue_rotations(corpus).get(relative))
    an = analyze(mesh, groups=asset.part_masks(), up="y")
    assert an.kind in ("seating", "bed")
    seat = next(s for s in an.function.surfaces if s.name in ("seat", "sleeping"))
    target = 1.15 * an.axes[1].extent
    out = resize(mesh, an, (None, target, None))
    assert out.extents[1] == pytest.approx(target, rel=1e-9)
    # vertices on the seat's level moved by under 10% of the height change
    on = np.abs(mesh.vertices[:, 1] - seat.level) < 0.01 * an.axes[1].extent
    moved = np.abs(out.vertices[on, 1] - mesh.vertices[on, 1])
    assert np.median(moved) <= 0.1 * (target - an.axes[1].extent)


def corpus_seating(corpus, model):
    """The corpus model's mesh in its catalogue frame, its analysis and the plain rule's (kind other)."""
    from scripts.looks_right import catalogue_rotations, load_catalogue_frame

    relative = f"blendswap-cc-0/{model}/{model}.obj"
    asset, mesh = load_catalogue_frame(corpus / relative, catalogue_rotations(corpus).get(relative))
    return (mesh, analyze(mesh, groups=asset.part_masks(), up="y"),
            analyze(mesh, groups=asset.part_masks(), up="y", kind="other"))


def test_a_sofa_with_nothing_to_shorten_above_its_arms_keeps_its_seat_and_lowers_its_arms(corpus):
    mesh, an, plain = corpus_seating(corpus, "sofa2")
    seat, arms = an.function.surface("seat").level, an.function.surface("arms").level
    assert seat < arms == an.function.keep
    height = an.axes[1].extent
    target = 0.9 * height
    with pytest.raises(ResizeError):   # the plain rule finds nothing that can give way
        resize(mesh, plain, (None, target, None))
    assert any("between the seat and the arms" in note for note in an.axes[1].notes)
    out = resize(mesh, an, (None, target, None))
    assert out.extents[1] == pytest.approx(target, rel=1e-9)
    y0, y1 = mesh.vertices[:, 1] - mesh.vertices[:, 1].min(), out.vertices[:, 1] - out.vertices[:, 1].min()
    on_seat = np.abs(y0 - seat) < 0.01 * height
    assert np.median(np.abs(y1[on_seat] - y0[on_seat])) <= 0.1 * (height - target)
    on_arms = np.abs(y0 - arms) < 0.01 * height
    assert np.median(y0[on_arms] - y1[on_arms]) > 0.5 * (height - target)   # the arms came down


@pytest.mark.parametrize("model", ["couch", "couch2", "modernArmchair", "chair", "sofa2"])
def test_keeping_the_seat_refuses_no_height_the_plain_rule_allows(corpus, model):
    """The seat-first tier of a shrink is taken only where it reaches as far as the plan it
    replaces: seating with arms gets at least as low as the plain rule lets it."""
    _, an, plain = corpus_seating(corpus, model)
    assert an.axes[1].min_extent <= plain.axes[1].min_extent * (1 + 1e-9)
