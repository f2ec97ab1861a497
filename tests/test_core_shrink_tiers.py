"""A height shrink of real seating in three stages: above the arms, between the seat and the
arms, below the seat (core/shrink_tiers.py). Corpus models in their catalogue frame (Y up)."""

import numpy as np
import pytest

from SARWorkbench.core import analyze, resize


def corpus_seating(corpus, model):
    """The corpus model's mesh in its catalogue frame, its analysis and the plain rule's (kind other)."""
    from scripts.looks_right import catalogue_rotations, load_catalogue_frame

    relative = f"blendswap-cc-0/{model}/{model}.obj"
    asset, mesh = load_catalogue_frame(corpus / relative, catalogue_rotations(corpus).get(relative))
    return (mesh, analyze(mesh, groups=asset.part_masks(), up="y"),
            analyze(mesh, groups=asset.part_masks(), up="y", kind="other"))


def level_moves(before, after, level, height):
    """The median displacement along y of the vertices within 1% of the height of a level,
    measured from each mesh's floor."""
    y0 = before.vertices[:, 1] - before.vertices[:, 1].min()
    y1 = after.vertices[:, 1] - after.vertices[:, 1].min()
    on = np.abs(before.vertices[:, 1] - level) < 0.01 * height
    return float(np.median(y1[on] - y0[on]))


# seating with arms whose back above them is too short for a tenth of the height and whose run
# between seat and arms cannot take all the rest alone
@pytest.mark.parametrize("model", ["couch", "couch2", "modernArmchair", "chair", "armchair2"])
def test_a_lower_armchair_keeps_its_seat_and_lowers_its_arms(corpus, model):
    mesh, an, plain = corpus_seating(corpus, model)
    y = an.axes[1]
    seat, arms = an.function.surface("seat").level, an.function.surface("arms").level
    height = y.extent
    target = 0.9 * height
    assert any("between the seat and the arms give way first" in note for note in y.notes)
    # the seat is kept up to the end of the first stage, which reaches past a tenth of the height
    assert y.deep_from is not None and -y.deep_from >= height - target
    out = resize(mesh, an, (None, target, None))
    assert out.extents[1] == pytest.approx(target, rel=1e-9)
    change = height - target
    assert abs(level_moves(mesh, out, seat, height)) <= 0.1 * change
    assert level_moves(mesh, out, arms, height) < -0.1 * change   # the arms came down
    naive_seat = (0.9 - 1.0) * (seat - mesh.vertices[:, 1].min())
    # the plain rule puts the change below the seat: it comes down by more than half of naive scaling
    assert level_moves(mesh, resize(mesh, plain, (None, target, None)), seat, height) < 0.5 * naive_seat


@pytest.mark.parametrize("model", ["couch", "couch2", "modernArmchair", "chair", "armchair2"])
def test_the_third_stage_lets_armchairs_get_as_low_as_the_plain_rule(corpus, model):
    """Below the seat for what stages 1 and 2 leave: no height the plain rule allows is refused."""
    mesh, an, plain = corpus_seating(corpus, model)
    assert an.axes[1].min_extent <= plain.axes[1].min_extent * (1 + 1e-9)
    low = an.axes[1].min_extent * (1 + 1e-3)
    out = resize(mesh, an, (None, low, None))
    assert out.extents[1] == pytest.approx(low, rel=1e-9)
    # past the first stage the seat goes down, the map staying increasing (nothing turned over)
    height = an.axes[1].extent
    assert level_moves(mesh, out, an.function.surface("seat").level, height) < 0


@pytest.mark.parametrize("model", ["plasticChair", "sofa", "sillaBlanca", "osakaChair", "bed2"])
def test_a_back_that_takes_part_of_a_shrink_keeps_the_seat_for_that_part(corpus, model):
    """The back (or headboard) gives way first and the rest goes below, both stages moving the
    same parts rigidly: at 0.9x the seat or sleeping surface keeps its height, and the piece
    still gets as low as the reference shrink (0.8x) where the plain rule does."""
    mesh, an, plain = corpus_seating(corpus, model)
    surface = next(s for s in an.function.surfaces if s.name in ("seat", "sleeping"))
    height = an.axes[1].extent
    target = 0.9 * height
    out = resize(mesh, an, (None, target, None))
    assert out.extents[1] == pytest.approx(target, rel=1e-9)
    assert abs(level_moves(mesh, out, surface.level, height)) <= 0.1 * (height - target)
    assert an.axes[1].min_extent <= max(plain.axes[1].min_extent, 0.8 * height) * (1 + 1e-9)


def test_a_bar_stool_lowered_keeps_its_back_pad_from_being_squashed(corpus):
    """Above the seat of this bar stool lies its back pad alone: the first stage stops where the
    pad keeps 60% of its height (tol.KEPT_PART_HEIGHT) and the rest goes below the seat."""
    from SARWorkbench.core import tol
    from SARWorkbench.core.parts import find_parts
    from scripts.looks_right import catalogue_rotations, load_catalogue_frame

    relative = "blendswap-cc-0/stool/stool.obj"
    asset, mesh = load_catalogue_frame(corpus / relative, catalogue_rotations(corpus).get(relative))
    an = analyze(mesh, groups=asset.part_masks(), up="y")
    height = an.axes[1].extent
    parts = find_parts(mesh.vertices, mesh.faces, asset.part_masks())
    above = np.flatnonzero(parts.lo[:, 1] >= an.function.keep)
    assert len(above) and (parts.hi[above, 1] - parts.lo[above, 1]).max() > 0.1 * height   # the pad
    for scale in (0.9, 0.8):
        out = resize(mesh, an, (None, scale * height, None))
        for k in above:
            on = parts.vertex_part == k
            kept = np.ptp(out.vertices[on, 1]) / np.ptp(mesh.vertices[on, 1])
            assert kept >= tol.KEPT_PART_HEIGHT - 1e-9
    # the seat comes down for the rest: less than naive scaling moves it
    seat = an.function.surface("seat").level
    out = resize(mesh, an, (None, 0.9 * height, None))
    assert -0.1 * (seat - an.axes[1].lo) < level_moves(mesh, out, seat, height) < 0
