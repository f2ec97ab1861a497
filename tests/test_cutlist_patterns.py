"""The cut list counts a row's elements: the slatted bench's equal slats are one row with their
quantity, and after a resize by pitch the quantity is the row's new count, as the family rebuilt
at that size with that many slats has them."""

import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("cadquery")

from pipeline.build import build, tessellate  # noqa: E402
from pipeline.families import FAMILIES  # noqa: E402
from pipeline.truth import hausdorff  # noqa: E402
from SARWorkbench.core import analyze, resize  # noqa: E402
from SARWorkbench.ops.cutting import parts_and_cutlist  # noqa: E402
from SARWorkbench.ops.cutlist import SAME_SIZE_MM, read_cutlist  # noqa: E402

from .test_core_function import family_stl  # noqa: E402

#: A resize matches the rebuilt family within this share of the size change.
WITHIN = 0.005


@pytest.fixture(scope="module")
def bench(tmp_path_factory):
    return family_stl("slatted_bench", tmp_path_factory.mktemp("bench"))


def slat_rows(folder):
    rows = read_cutlist((folder / "cutlist.csv").read_text(encoding="utf-8"))
    slat = FAMILIES["slatted_bench"].resolve({})
    width = slat["width"]
    # a slat: the bench's full width long, the family's slat section
    return [r for r in rows if abs(r["dimensions_mm"][0] - width) <= SAME_SIZE_MM
            and abs(r["dimensions_mm"][2] - slat["slat_thickness"]) <= SAME_SIZE_MM], rows


def pitch_truth(depth):
    """The family at this depth with as many slats as its pitch fits, and that count: the slats
    keep their width and the source's gap comes nearest (first at the front, last at the back)."""
    from pipeline.families.slatted_bench import SLAT_WIDTH

    base = FAMILIES["slatted_bench"].resolve({})
    gap = (base["depth"] - SLAT_WIDTH) / (base["slats"] - 1) - SLAT_WIDTH
    counts = np.arange(2, 40)
    gaps = (depth - counts * SLAT_WIDTH) / (counts - 1)
    count = int(counts[np.argmin(np.abs(gaps - gap))])
    # the family's own build, past its parameter's range (4..6 slats) where the pitch asks for more
    return tessellate(FAMILIES["slatted_bench"].build(dict(base, depth=depth, slats=count))), count


def test_equal_slats_are_one_row_with_their_quantity(bench, tmp_path):
    parts_and_cutlist(bench, tmp_path / "parts")
    slats, _ = slat_rows(tmp_path / "parts")
    assert len(slats) == 1 and slats[0]["quantity"] == FAMILIES["slatted_bench"].resolve({})["slats"]


@pytest.mark.parametrize("depth", [600.0, 350.0])
def test_by_pitch_the_cut_list_counts_the_new_slats(bench, tmp_path, depth):
    truth, count = pitch_truth(depth)
    base = FAMILIES["slatted_bench"].resolve({})
    assert count != base["slats"]
    parts_and_cutlist(bench, tmp_path / "pitch", depth=depth, patterns="pitch")
    slats, rows = slat_rows(tmp_path / "pitch")
    assert len(slats) == 1 and slats[0]["quantity"] == count, rows
    from pipeline.families.slatted_bench import SLAT_WIDTH

    assert slats[0]["dimensions_mm"][1] == pytest.approx(SLAT_WIDTH, abs=SAME_SIZE_MM)
    # the regular rule keeps the count
    parts_and_cutlist(bench, tmp_path / "regular", depth=depth)
    regular, _ = slat_rows(tmp_path / "regular")
    assert regular[0]["quantity"] == base["slats"]
    # the laid-out bench is the family rebuilt at that depth with that many slats
    mesh = tessellate(build(FAMILIES["slatted_bench"], {}))
    out = resize(mesh, analyze(mesh), (None, depth, None), patterns="pitch")
    assert hausdorff(out, truth, 50_000) <= WITHIN * abs(depth - base["depth"])


def test_sar_parts_by_pitch_on_a_step_is_refused_in_one_line(tmp_path):
    step = tmp_path / "bench.step"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "generate", "slatted_bench", "-o", str(step)],
                         capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "parts", str(step), "--depth", "600",
                          "--patterns", "pitch", "-o", str(out)], capture_output=True, encoding="utf-8",
                         timeout=300)
    assert run.returncode == 2, run.stderr
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "--patterns pitch" in lines[0] and "Traceback" not in run.stderr, run.stderr
    assert not out.exists()
