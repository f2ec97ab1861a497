"""Small files never cost unbounded time or memory: every hostile case here builds its file,
runs the real `sar` under 2 GiB of address space (tests/hostile.py: sar_bounded) and asserts
how it ends; `make bench` measures each against the 60 s bar."""

import numpy as np
import pytest

from .hostile import (many_cubes_stl, many_items_3mf, many_primitives_glb, many_usemtl_obj, sar_bounded, snapshot, temp_files)


# ------------------------------------------------------------------ many parts


@pytest.mark.parametrize("kind, count", [("stl", 5_000), ("stl", 100_000), ("3mf", 20_000), ("glb", 20_000),
                                         ("obj", 20_000)])
def test_many_separate_parts_stay_within_bounds(tmp_path, kind, count):
    """Memory grew with the square of the parts (5 000 cubes: 3.2 GB; 20 000 build items,
    primitives or usemtl parts: 5.96 GiB asked), and naming 20 000 parts took minutes."""
    maker = {"stl": many_cubes_stl, "3mf": many_items_3mf, "glb": many_primitives_glb, "obj": many_usemtl_obj}
    folder = tmp_path / "in"
    folder.mkdir()
    source = maker[kind](folder / f"many.{kind}", count)
    before = snapshot(folder)
    out = tmp_path / "wide.stl"
    run, peak_mib = sar_bounded(tmp_path, "resize", source, "-o", out, "--width", 3000, "--json")
    assert run.returncode == 0, run.stderr
    import json

    report = json.loads(run.stdout)
    assert abs(report["size_after"]["width"] - 3000) < 1e-3 * 3000, report["size_after"]
    assert out.is_file() and snapshot(folder) == before and not temp_files(tmp_path)


def test_more_parts_than_the_stated_limit_are_bad_input(monkeypatch):
    from SARWorkbench.core import ResizeError, parts, tol
    from .hostile import cube_grid

    triangles = cube_grid(30).reshape(-1, 3, 3)
    points, faces = triangles.reshape(-1, 3), np.arange(len(triangles) * 3).reshape(-1, 3)
    assert parts.find_parts(points, faces).count == 30
    monkeypatch.setattr(tol, "MAX_PARTS", 29)
    with pytest.raises(ResizeError, match="holds 30 separate parts, more than the 29"):
        parts.find_parts(points, faces)


def test_touching_pairs_are_the_brute_force_pairs():
    """Swept along the axis where boxes overlap least, a block of candidates at a time: the
    same pairs as testing every pair."""
    from SARWorkbench.core import parts

    rng = np.random.default_rng(28)
    for trial in range(20):
        k = int(rng.integers(2, 300))
        lo = rng.uniform(0, 100, (k, 3)) * rng.uniform(0.05, 1, 3)  # flattened along some axes
        hi = lo + rng.uniform(0, 20, (k, 3))
        tolerance = float(rng.choice([0.0, 0.5]))
        a, b = np.triu_indices(k, 1)
        near = np.all((lo[a] <= hi[b] + tolerance) & (lo[b] <= hi[a] + tolerance), axis=1)
        expected = np.column_stack([a[near], b[near]])
        found = parts.touching_pairs(lo, hi, tolerance)
        assert np.array_equal(found, expected), trial


def test_heaps_of_parts_on_top_of_each_other_are_refused(monkeypatch):
    from SARWorkbench.core import ResizeError, parts, tol

    lo = np.zeros((200, 3))
    hi = np.ones((200, 3))
    monkeypatch.setattr(tol, "MAX_TOUCHING_PAIRS", 1000)
    monkeypatch.setattr(tol, "PAIR_BLOCK", 500)
    with pytest.raises(ResizeError, match="touch each other too often"):
        parts.touching_pairs(lo, hi, 0.0)
    monkeypatch.setattr(tol, "MAX_PART_CANDIDATES", 1000)
    with pytest.raises(ResizeError, match="overlap each other too much"):
        parts.touching_pairs(lo, hi, 0.0)


# ------------------------------------------------------------------ files an OBJ names


def test_a_texture_of_too_many_pixels_is_skipped_before_it_is_decoded(tmp_path):
    """A 0.5 MB PNG of 16000 x 11000 pixels (it decoded to 5.3 GB): skipped with a warning."""
    from .hostile import textured_box, warnings_of, zeros_png

    folder = tmp_path / "in"
    source = textured_box(folder, texture=None, texture_line="map_Kd big.png")
    (folder / "big.png").write_bytes(zeros_png(16000, 11000))
    assert (folder / "big.png").stat().st_size < 1 << 20
    before = snapshot(folder)
    for out in ("wide.obj", "wide.glb"):
        run, peak_mib = sar_bounded(tmp_path, "resize", source, "-o", tmp_path / out, "--width", 150)
        assert run.returncode == 0, run.stderr
        assert any("big.png" in w and "16000 x 11000 pixels, more than the 67 million" in w
                   for w in warnings_of(run)), run.stderr
        assert (tmp_path / out).is_file() and peak_mib < 700
    assert snapshot(folder) == before


def test_an_mtl_named_a_hundred_times_is_read_once(tmp_path):
    """100 mtllib lines naming one 60 MiB MTL (it took 76 s: each line read it again)."""
    from .hostile import textured_box

    folder = tmp_path / "in"
    source = textured_box(folder)
    source.write_text(source.read_text().replace("mtllib m.mtl", "\n".join(["mtllib m.mtl"] * 100)))
    with open(folder / "m.mtl", "r+b") as stream:  # sparse: the materials, then 60 MiB of nothing
        stream.seek(0, 2)
        stream.write(b"\n# padding\n")
        stream.truncate(60 << 20)
    run, _ = sar_bounded(tmp_path, "resize", source, "-o", tmp_path / "wide.obj", "--width", 150)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "wide_wood.png").is_file()  # the materials were read, the texture kept


def test_an_mtl_of_200000_texture_lines_warns_a_few_lines(tmp_path):
    """200 000 map_Kd lines naming 1 000 missing files (73 s and 200 000 warnings)."""
    from .hostile import textured_box, warnings_of

    folder = tmp_path / "in"
    source = textured_box(folder, texture=None)
    (folder / "m.mtl").write_text("newmtl wood\nKd 1 1 1\n" + "".join(f"map_Kd gone{k % 1000}.png\n"
                                                                      for k in range(200_000)))
    run, _ = sar_bounded(tmp_path, "resize", source, "-o", tmp_path / "wide.obj", "--width", 150)
    assert run.returncode == 0, run.stderr
    textures = [w for w in warnings_of(run) if "texture" in w]
    assert len(textures) == 11 and len(set(textures)) == 11, textures
    assert "990 more textures named in m.mtl are missing or skipped" in textures[-1]
