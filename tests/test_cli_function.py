"""`sar analyze` and `sar resize` with kinds, named dimensions and user ranges (real files)."""

import json

import numpy as np
import pytest
import trimesh

from .test_cli import COUCH, one_line_error, sar
from .test_core_function import family_stl


@pytest.fixture(scope="module")
def chair_stl(tmp_path_factory):
    return family_stl("chair", tmp_path_factory.mktemp("chair"))


def test_analyze_lists_kind_surfaces_and_dimensions(chair_stl):
    run = sar("analyze", chair_stl)
    assert run.returncode == 0, run.stderr
    assert "kind: seating" in run.stdout
    assert "seat: at 460 mm (height)" in run.stdout
    assert "seat_height" in run.stdout and "leg_height" in run.stdout
    data = json.loads(sar("analyze", chair_stl, "--json").stdout)
    assert data["function"]["kind"] == "seating"
    seat = next(d for d in data["function"]["dimensions"] if d["name"] == "seat_height")
    assert seat["axis"] == "z" and seat["length"] == pytest.approx(460.0, abs=0.01)


def test_kind_can_be_chosen(chair_stl):
    data = json.loads(sar("analyze", chair_stl, "--json", "--kind", "other").stdout)
    assert data["function"]["kind"] == "other" and data["function"]["found"] == "seating"
    assert data["function"]["keep_below"] is None


def test_resize_by_a_dimension_writes_the_legs_longer(chair_stl, tmp_path):
    out = tmp_path / "taller-seat.stl"
    run = sar("resize", chair_stl, "-o", out, "--dim", "seat_height=500", "--json")
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert report["dimensions"]["seat_height"]["after"] == pytest.approx(500.0)
    mesh = trimesh.load(out)
    assert np.ptp(mesh.vertices[:, 2]) == pytest.approx(940.0, abs=1e-3)


def test_resize_by_a_range_in_another_unit(chair_stl, tmp_path):
    out = tmp_path / "range.stl"
    run = sar("resize", chair_stl, "-o", out, "--unit", "mm", "--range", "z:0:430=460")
    assert run.returncode == 0, run.stderr
    assert np.ptp(trimesh.load(out).vertices[:, 2]) == pytest.approx(930.0, abs=1e-3)


def test_a_dimension_out_of_reach_is_exit_3_with_its_limit(chair_stl, tmp_path):
    out = tmp_path / "never.stl"
    line = one_line_error(sar("resize", chair_stl, "-o", out, "--dim", "seat_height=20"), 3)
    assert "cannot make the seat height 20 mm: it must stay above" in line
    assert not out.exists()


@pytest.mark.parametrize("args, words", [
    (["--dim", "armrest=20"], "no dimension 'armrest'"),
    (["--dim", "seat_height"], "expected NAME=LENGTH"),
    (["--dim", "seat_height=-3"], "must be a positive, finite number"),
    (["--range", "w:0:1=2"], "AXIS x, y or z"),
    (["--range", "z:5:1=2"], "LO < HI"),
    (["--kind", "sofa"], "invalid choice"),
])
def test_bad_dimensions_are_one_line_and_exit_2(chair_stl, tmp_path, args, words):
    out = tmp_path / "bad.stl"
    line = one_line_error(sar("resize", chair_stl, "-o", out, *args), 2)
    assert words in line
    assert not out.exists()


def test_a_real_couch_grows_its_back_not_its_legs(tmp_path):
    from SARWorkbench import io
    from SARWorkbench.core import analyze, resize

    out = tmp_path / "couch.obj"
    before = json.loads(sar("analyze", COUCH, "--up", "y", "--json").stdout)
    assert before["function"]["kind"] == "seating"
    target = 1.15 * before["extents"][1]
    run = sar("resize", COUCH, "-o", out, "--up", "y", "--height", str(target))
    assert run.returncode == 0, run.stderr
    assert np.ptp(io.load(out).mesh.vertices[:, 1]) == pytest.approx(target, rel=1e-6)
    # the same resize in the library: nothing up to the arms moves
    asset = io.load(COUCH)
    an = analyze(asset.mesh, groups=asset.part_masks(), up="y")
    keep = an.function.keep
    assert keep == pytest.approx(before["function"]["keep_below"])
    moved = resize(asset.mesh, an, (None, target, None)).vertices[:, 1] - asset.mesh.vertices[:, 1]
    low = asset.mesh.vertices[:, 1] <= keep - 0.01 * before["extents"][1]
    assert np.abs(moved[low]).max() < 1e-9 * target


def test_dimensions_are_for_meshes_not_the_exact_solid(chair_stl, tmp_path):
    line = one_line_error(sar("resize", chair_stl, "-o", tmp_path / "chair.step", "--dim", "seat_height=480"), 2)
    assert "--dim and --range resize meshes" in line


def _colour_pixels(path, rgb, within=40):
    from PIL import Image

    pixels = np.asarray(Image.open(path).convert("RGB")).astype(int)
    return int((np.abs(pixels - np.array(rgb)).sum(axis=2) < within).sum())


@pytest.mark.slow
def test_analyze_draws_the_surfaces_and_dimensions_on_the_model(tmp_path):
    from SARWorkbench.ops.function_picture import DIMENSION_COLORS, SURFACE_COLORS

    picture = tmp_path / "couch-function.png"
    run = sar("analyze", COUCH, "--up", "y", "--unit", "cm", "--picture", picture)
    assert run.returncode == 0, run.stderr
    assert f"wrote {picture}" in run.stdout
    assert picture.read_bytes()[:4] == b"\x89PNG"
    data = json.loads(sar("analyze", COUCH, "--up", "y", "--json", "--picture", tmp_path / "again.png").stdout)
    assert data["picture"] == str(tmp_path / "again.png") and (tmp_path / "again.png").exists()
    # every dimension's rod in its own colour, the seat's slab in orange (tinting the model)
    names = [d["name"] for d in data["function"]["dimensions"]]
    assert "seat_height" in names
    for k, name in enumerate(names):
        rgb = [round(255 * c) for c in DIMENSION_COLORS[k]]
        assert _colour_pixels(picture, rgb) > 30, f"{name}'s rod is drawn"
    seat = [round(255 * c) for c in SURFACE_COLORS["seat"]]
    plain = tmp_path / "plain.png"
    from SARWorkbench.ops import analyze_file
    from SARWorkbench.ops.render import render_png
    found = analyze_file(COUCH, up="y", unit="cm")
    render_png(found.asset, plain, up="y", size=(900, 650))
    assert _colour_pixels(picture, seat, 90) > 10 * max(_colour_pixels(plain, seat, 90), 1)


def test_analyze_refuses_to_draw_over_its_input(tmp_path):
    import shutil

    folder = tmp_path / "couch"
    shutil.copytree(COUCH.parent, folder)
    model = folder / COUCH.name
    before = model.read_bytes()
    line = one_line_error(sar("analyze", model, "--up", "y", "--picture", model), 2)
    assert "input" in line or "overwrite" in line
    assert model.read_bytes() == before
    one_line_error(sar("analyze", model, "--up", "y", "--picture", tmp_path / "no" / "such" / "x.png"), 2)
