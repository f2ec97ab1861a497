"""Parts, boards, groups, symmetry and the two-stage shrink: the engine's choice of where to
stretch on furniture of many pieces (a soft sofa nobody here tuned the engine on, a carcass,
slats)."""

import numpy as np
import pytest

from SARWorkbench.core import Mesh, ResizeError, analyze, resize
from SARWorkbench.core.parts import (board_ranges, find_parts, part_areas, rigid_groups, signed_volumes,
                                     touching_pairs)
from SARWorkbench.core.mesh import face_geometry

from . import shapes


def box(lo, hi):
    import trimesh

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    b = trimesh.creation.box(extents=hi - lo)
    b.apply_translation((lo + hi) / 2)
    return b


def mesh_of(*pieces):
    import trimesh

    whole = trimesh.util.concatenate(list(pieces))
    return Mesh(whole.vertices, whole.faces)


def extent(vertices, axis=0):
    return float(np.ptp(vertices[:, axis]))


# ---------------------------------------------------------------------------------------------
# the soft sofa


@pytest.fixture(scope="module")
def sofa():
    mesh, pieces = shapes.soft_sofa()
    return mesh, pieces, analyze(mesh)


def cushion_growth(before, after, pieces, names):
    return [extent(after[pieces[n]]) - extent(before[pieces[n]]) for n in names]


@pytest.mark.parametrize("scale", [1.3, 0.8])
def test_a_soft_sofa_widens_and_narrows_in_its_cushions_alike(sofa, scale):
    mesh, pieces, an = sofa
    x = an.axis("x")
    assert x.symmetric and x.can_grow and x.can_shrink
    target = x.extent * scale
    out = resize(mesh, an, (target, None, None))
    assert extent(out.vertices) == pytest.approx(target, abs=1e-9)
    np.testing.assert_allclose(np.ptp(out.vertices[:, 1:], axis=0), np.ptp(mesh.vertices[:, 1:], axis=0))
    change = target - x.extent
    # the arms and the feet keep their width: they translate
    for name in ("arm0", "arm1", "foot0", "foot1", "foot2", "foot3"):
        assert extent(out.vertices[pieces[name]]) == pytest.approx(extent(mesh.vertices[pieces[name]]), abs=1e-9)
    # the three seat cushions take the change alike, and so do the back cushions above them
    for row in ("seat", "back"):
        grown = cushion_growth(mesh.vertices, out.vertices, pieces, [f"{row}{k}" for k in range(3)])
        assert all(abs(g - change / 3) < 0.15 * abs(change) for g in grown), (row, grown)
    # symmetric: the arms move out by the same amount on each side (the map holds the low end)
    left = out.vertices[pieces["arm0"], 0].min() - mesh.vertices[pieces["arm0"], 0].min()
    right = out.vertices[pieces["arm1"], 0].max() - mesh.vertices[pieces["arm1"], 0].max()
    assert left == pytest.approx(0.0, abs=1e-9) and right == pytest.approx(change, abs=1e-9)
    middle_before = 0.5 * (mesh.vertices[:, 0].min() + mesh.vertices[:, 0].max())
    middle_cushion = out.vertices[pieces["seat1"], 0]
    assert 0.5 * (middle_cushion.min() + middle_cushion.max()) == pytest.approx(middle_before + change / 2, abs=1e-6)


@pytest.mark.parametrize("scale", [1.3, 0.8])
def test_parts_that_touched_still_touch(sofa, scale):
    mesh, pieces, an = sofa
    out = resize(mesh, an, (an.axis("x").extent * scale, None, None))

    def gap(a, b, vertices):
        # along x between the boxes of two pieces (negative: they overlap)
        pa, pb = vertices[pieces[a], 0], vertices[pieces[b], 0]
        return max(pb.min() - pa.max(), pa.min() - pb.max())

    for a, b in (("arm0", "base"), ("base", "arm1"), ("arm0", "seat0"), ("seat2", "arm1"),
                 ("seat0", "seat1"), ("seat1", "seat2"), ("back0", "back1")):
        if gap(a, b, mesh.vertices) <= 1e-6:
            assert gap(a, b, out.vertices) <= 1e-6, (a, b)


def test_the_sofa_resizes_in_width_depth_and_height_at_once(sofa):
    mesh, pieces, an = sofa
    size = an.extents * (1.2, 1.1, 0.95)
    out = resize(mesh, an, tuple(size))
    np.testing.assert_allclose(np.ptp(out.vertices, axis=0), size, atol=1e-9)


# ---------------------------------------------------------------------------------------------
# parts


def test_parts_weld_soups_keep_groups_apart_and_drop_dust():
    import trimesh

    a, b = box((0, 0, 0), (10, 10, 10)), box((12, 0, 0), (22, 10, 10))
    soup = a.copy()
    soup = trimesh.Trimesh(soup.vertices[soup.faces].reshape(-1, 3), np.arange(36).reshape(-1, 3), process=False)
    stray = trimesh.Trimesh([(0, 0, 20), (1, 0, 20), (0, 1, 20)], [(0, 1, 2)], process=False)
    mesh = mesh_of(soup, b, stray)
    parts = find_parts(mesh.vertices, mesh.faces)
    assert parts.count == 2  # the soup welds into one box, the loose triangle is dust
    assert np.all(parts.face_part[:12] == parts.face_part[0]) and parts.face_part[-1] == -1
    np.testing.assert_allclose(parts.lo[parts.face_part[0]], (0, 0, 0))
    np.testing.assert_allclose(parts.hi[parts.face_part[12]], (22, 10, 10))
    # two objects whose corners coincide: one part when welded, two with their groups
    c = box((0, 0, 0), (10, 10, 10))
    both = mesh_of(c, c)
    assert find_parts(both.vertices, both.faces).count == 1
    groups = np.repeat([0, 1], len(c.vertices))
    assert find_parts(both.vertices, both.faces, groups).count == 2


def test_signed_volume_is_the_volume_with_outward_normals():
    mesh = mesh_of(box((0, 0, 0), (10, 20, 30)), box((50, 0, 0), (52, 2, 2)))
    parts = find_parts(mesh.vertices, mesh.faces)
    geometry = face_geometry(mesh.vertices, mesh.faces, np.zeros(3))
    volumes = signed_volumes(parts, geometry.areas, geometry.flux)
    np.testing.assert_allclose(sorted(volumes), [8.0, 6000.0])
    flipped = face_geometry(mesh.vertices, mesh.faces[:, ::-1], (7.0, -3.0, 5.0))  # any origin
    volumes = signed_volumes(parts, flipped.areas, flipped.flux)
    np.testing.assert_allclose(sorted(volumes), [-6000.0, -8.0])


def board_mesh_ranges(mesh, axis=0):
    parts = find_parts(mesh.vertices, mesh.faces)
    geometry = face_geometry(mesh.vertices, mesh.faces, mesh.vertices.mean(axis=0))
    normals, areas = geometry.normals, geometry.areas
    corners = mesh.vertices[mesh.faces]
    across = [(corners[:, :, j].min(axis=1), corners[:, :, j].max(axis=1)) for j in range(3) if j != axis]
    volumes = signed_volumes(parts, areas, geometry.flux)
    ext = extent(mesh.vertices, axis)
    member, part_area = part_areas(parts, areas, areas > 0)
    return board_ranges(parts, volumes, part_area, normals, np.abs(normals[:, axis]), areas, member,
                        lambda index: corners[index, :, axis].mean(axis=1), across, axis, ext)


def test_a_carcass_in_one_piece_keeps_its_side_boards():
    import trimesh

    # a cabinet carcass fused into one mesh: two 18 mm sides, top and bottom between them
    sides = [box((0, 0, 0), (18, 400, 700)), box((582, 0, 0), (600, 400, 700))]
    shelves = [box((18, 0, 0), (582, 400, 18)), box((18, 0, 682), (582, 400, 700))]
    carcass = trimesh.boolean.union(sides + shelves, engine="manifold")
    mesh = Mesh(carcass.vertices, carcass.faces)
    assert find_parts(mesh.vertices, mesh.faces).count == 1
    np.testing.assert_allclose(board_mesh_ranges(mesh), [(0, 18), (582, 600)], atol=1e-9)
    an = analyze(mesh)
    out = resize(mesh, an, (900, None, None))
    # the sides keep their 18 mm: the top and bottom take the growth
    near_left = out.vertices[mesh.vertices[:, 0] <= 18 + 1e-9, 0]
    near_right = out.vertices[mesh.vertices[:, 0] >= 582 - 1e-9, 0]
    assert np.ptp(near_left) == pytest.approx(18) and np.ptp(near_right) == pytest.approx(18)


def test_two_slats_a_gap_apart_are_no_board():
    # two 20 mm slats 30 mm apart in one welded part: the gap between them is no board
    import trimesh

    slats = [box((0, 0, 0), (20, 300, 20)), box((50, 0, 0), (70, 300, 20)), box((0, 0, 20), (70, 300, 40))]
    joined = trimesh.boolean.union(slats, engine="manifold")
    ranges = board_mesh_ranges(Mesh(joined.vertices, joined.faces))
    assert not any(lo >= 20 - 1e-9 and hi <= 50 + 1e-9 for lo, hi in ranges)


def test_a_cushion_on_a_seat_rides_an_arm_beside_it_holds():
    mesh = mesh_of(box((0, 0, 0), (1000, 500, 100)),      # seat (deforms)
                   box((300, 0, 100), (400, 400, 150)),    # a small cushion on it
                   box((-100, 10, 0), (0, 490, 300)))      # an arm against its side, small
    parts = find_parts(mesh.vertices, mesh.faces)
    order = np.argsort(parts.lo[:, 0])  # arm, seat, cushion
    arm, seat, cushion = order
    rigid = np.zeros(parts.count, bool)
    rigid[[arm, cushion]] = True
    pairs = touching_pairs(parts.lo, parts.hi, 1e-6)
    groups = rigid_groups(parts, rigid, 0, -100.0, 1000.0, pairs, 1e-6)
    assert groups.anchored[groups.part_group[arm]]  # it holds the low end
    assert not groups.anchored[groups.part_group[cushion]]  # the seat spans its centre


# ---------------------------------------------------------------------------------------------
# shrinking in two stages, exact extents with rigid parts


def test_a_deep_shrink_takes_the_second_stage_and_stays_exact():
    mesh, pieces = shapes.soft_sofa()
    an = analyze(mesh)
    x = an.axis("x")
    target = x.min_extent + 0.02 * (x.extent - x.min_extent)
    out = resize(mesh, an, (target, None, None))
    assert extent(out.vertices) == pytest.approx(target, abs=1e-9)
    for name in ("arm0", "arm1"):
        assert extent(out.vertices[pieces[name]]) == pytest.approx(extent(mesh.vertices[pieces[name]]), abs=1e-9)
    with pytest.raises(ResizeError, match="must stay above"):
        resize(mesh, an, (x.min_extent * 0.999, None, None))


def test_a_bench_of_slats_shrinks_with_its_slats_inside_the_extent():
    # two legs, two rails along the bench, slats across on the rails: the slats ride along, and
    # at the deepest shrink none pokes out past the ends
    pieces = [box((0, 0, 0), (60, 400, 360)), box((940, 0, 0), (1000, 400, 360)),
              box((0, 0, 360), (1000, 60, 380)), box((0, 340, 360), (1000, 400, 380))]
    pieces += [box((60 + 88 * k, 0, 380), (60 + 88 * k + 60, 400, 400)) for k in range(10)]
    mesh = mesh_of(*pieces)
    an = analyze(mesh)
    x = an.axis("x")
    for target in (x.min_extent * 1.0001, 0.5 * (x.min_extent + x.extent), x.extent * 1.3):
        out = resize(mesh, an, (target, None, None))
        assert extent(out.vertices) == pytest.approx(target, abs=1e-9)
        # every slat keeps its 60 mm
        for k in range(10):
            slat = slice(32 + 8 * k, 40 + 8 * k)
            assert extent(out.vertices[slat]) == pytest.approx(60.0, abs=1e-9)
