"""What a furniture maker keeps at another size: loose accessories, textures that do not tile."""

import numpy as np
import pytest

from SARWorkbench.core import Mesh, analyze, resize
from SARWorkbench.core.accessories import find_accessories
from SARWorkbench.core.islands import texture_islands
from SARWorkbench.core.uv import box_uvs, kept_islands, uv_islands

from . import shapes


def box(lo, hi):
    import trimesh

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    made = trimesh.creation.box(extents=hi - lo)
    made.apply_translation((lo + hi) / 2)
    return Mesh(made.vertices, made.faces)


def extent(vertices, axis=0):
    return float(np.ptp(vertices[:, axis]))


@pytest.fixture(scope="module")
def pillows():
    mesh, pieces = shapes.sofa_with_pillows()
    return mesh, pieces, analyze(mesh)


def accessory_names(an, pieces):
    ctx = an.context()
    found = set(np.flatnonzero(ctx.accessories).tolist())
    return sorted(name for name, index in pieces.items() if ctx.parts.vertex_part[index[0]] in found)


def test_the_throw_pillows_are_the_accessories(pillows):
    _, pieces, an = pillows
    # the seat and back cushions stand in rows on one deck, the feet on the floor: structure
    assert accessory_names(an, pieces) == ["pillow0", "pillow1"]


@pytest.mark.parametrize("scale", [1.3, 0.8])
def test_throw_pillows_never_stretch_and_ride_on_the_seat(pillows, scale):
    mesh, pieces, an = pillows
    width = an.axes[0].extent
    out = resize(mesh, an, (width * scale, None, None))
    assert extent(out.vertices) == pytest.approx(width * scale, rel=1e-9)
    for name in ("pillow0", "pillow1"):
        before, after = mesh.vertices[pieces[name]], out.vertices[pieces[name]]
        assert extent(after) == pytest.approx(extent(before), rel=1e-9)
        # it moves as a whole, riding on the seat cushion under it: by what the seat's surface
        # under its middle moves
        shift = after[:, 0] - before[:, 0]
        assert np.ptp(shift) < 1e-9 * width
        seat = pieces["seat0" if name == "pillow0" else "seat2"]
        middle = 0.5 * (before[:, 0].min() + before[:, 0].max())
        under = seat[np.argmin(np.abs(mesh.vertices[seat, 0] - middle))]
        assert shift[0] == pytest.approx(out.vertices[under, 0] - mesh.vertices[under, 0],
                                         abs=0.005 * abs(scale - 1) * width)
    # the seat cushions take the change instead
    grown = extent(out.vertices[pieces["seat0"]]) - extent(mesh.vertices[pieces["seat0"]])
    assert np.sign(grown) == np.sign(scale - 1) and abs(grown) > 0.1 * abs(scale - 1) * width / 3


def test_without_strategies_the_paper_rule_stretches_them():
    mesh, pieces = shapes.sofa_with_pillows()
    an = analyze(mesh, strategies=())
    assert not an.context().accessories.any()


def test_find_accessories_on_boxes():
    # a deck on the floor, a vase on it, a lamp shade held over it by a stand (something on it)
    lo = np.array([[0, 0, 0], [40, 40, 100], [10, 10, 100], [12, 12, 150.0]])
    hi = np.array([[100, 100, 100], [60, 60, 160], [30, 30, 150], [28, 28, 190.0]])
    pairs = np.array([[0, 1], [0, 2], [2, 3]])
    found = find_accessories(lo, hi, pairs, 2, lo.min(axis=0), hi.max(axis=0), 1e-6)
    assert found.tolist() == [False, True, False, True]


# ---------------------------------------------------------------------------------------------
# texture islands


def quads(rectangles, uv_boxes, groups=None):
    """One quad per rectangle (x0, y0, x1, y1) at z = 0, its UVs spanning uv_box (u0, v0, u1, v1)."""
    vertices, uvs, faces = [], [], []
    for k, ((x0, y0, x1, y1), (u0, v0, u1, v1)) in enumerate(zip(rectangles, uv_boxes)):
        vertices += [(x0, y0, 0), (x1, y0, 0), (x1, y1, 0), (x0, y1, 0)]
        uvs += [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]
        faces += [(4 * k, 4 * k + 1, 4 * k + 2), (4 * k, 4 * k + 2, 4 * k + 3)]
    return Mesh(np.array(vertices, float), np.array(faces), np.array(uvs, float))


def test_islands_side_by_side_in_the_unit_square_are_an_atlas():
    mesh = quads([(0, 0, 100, 50), (0, 60, 100, 110), (0, 120, 40, 160)],
                 [(0.0, 0.0, 0.5, 0.25), (0.5, 0.0, 1.0, 0.25), (0.0, 0.5, 0.2, 0.7)])
    _, islands = uv_islands(mesh)
    found = texture_islands(mesh.uvs, islands)
    assert found.atlas.all() and not found.print.any()


def test_islands_on_a_repeating_texture_tile():
    # two boards on one wood texture: their UVs lie over each other, and one runs past a repeat
    mesh = quads([(0, 0, 100, 50), (0, 60, 100, 110)], [(0.0, 0.0, 2.0, 1.0), (0.1, 0.1, 0.9, 0.6)])
    _, islands = uv_islands(mesh)
    assert not texture_islands(mesh.uvs, islands).fixed.any()
    # and box-mapped furniture has no island that keeps its UVs
    carcass, knob = box((0, 0, 0), (1200, 450, 800)), box((500, -30, 300), (700, 0, 330))
    boxed = box_uvs(Mesh(np.vstack([carcass.vertices, knob.vertices]),
                         np.vstack([carcass.faces, knob.faces + carcass.num_vertices])), 400.0)
    assert not kept_islands(boxed, analyze(boxed))[0].fixed.any()


def test_a_lone_island_filling_its_texture_is_a_print_and_groups_keep_textures_apart():
    mesh = quads([(0, 0, 100, 50), (0, 60, 100, 110)], [(0.0, 0.0, 1.0, 1.0), (0.0, 0.0, 0.5, 0.5)])
    _, islands = uv_islands(mesh)
    # one texture: the two overlap, so they tile
    assert not texture_islands(mesh.uvs, islands).fixed.any()
    # two materials: the first is a print laid once, the second a lone island that fills half
    found = texture_islands(mesh.uvs, islands, np.repeat([0, 1], 4))
    assert found.print.tolist() == [True, False] and not found.atlas.any()


@pytest.mark.parametrize("scale", [1.5, 0.8])
def test_a_resize_keeps_atlas_uvs_in_their_region_and_retiles_the_rest(scale):
    # three panels on regions of one atlas (group 0), two boards on a repeating texture (group 1)
    mesh = quads([(0, 0, 1000, 50), (0, 60, 1000, 110), (0, 120, 1000, 160), (0, 200, 1000, 250), (0, 260, 1000, 300)],
                 [(0.0, 0.0, 0.5, 0.25), (0.5, 0.0, 1.0, 0.25), (0.0, 0.5, 0.2, 0.7), (0, 0, 3, 0.2), (0, 0.1, 3, 0.3)])
    groups = np.repeat([0, 0, 0, 1, 1], 4)
    an = analyze(mesh, groups=groups)
    found, islands = kept_islands(mesh, an)
    kept = found.fixed[islands]
    assert kept.tolist() == [True] * 12 + [False] * 8
    out = resize(mesh, an, (1000 * scale, None, None))
    assert np.array_equal(out.uvs[kept], mesh.uvs[kept])  # the atlas' regions stretch, never spill
    # the wood repeats at its density: u per mm along x as before
    u_per_mm = np.ptp(out.uvs[~kept, 0]) / np.ptp(out.vertices[~kept, 0])
    assert u_per_mm == pytest.approx(3 / 1000, rel=1e-9)
