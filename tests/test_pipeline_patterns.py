"""Ground truth for rows of congruent parts: the slatted bench and the cot end rebuilt at other
sizes (and, by pitch, with as many spindles as fit at the same spacing) against their resize."""

import numpy as np
import pytest

pytest.importorskip("cadquery")

from pipeline.build import build, tessellate  # noqa: E402
from pipeline.families import FAMILIES  # noqa: E402
from pipeline.families.cot_end import pitch_count  # noqa: E402
from pipeline.truth import ground_truth, hausdorff  # noqa: E402
from SARWorkbench.core import analyze, resize  # noqa: E402

#: A resize matches the rebuilt family within this share of the size change.
WITHIN = 0.005


@pytest.mark.parametrize("family, target", [("slatted_bench", {"depth": 600}), ("slatted_bench", {"depth": 350}),
                                            ("cot_end", {"width": 1600}), ("cot_end", {"width": 900})])
def test_rows_stay_regular_as_the_rebuilt_family(family, target):
    (row,) = ground_truth(family, [target], methods=("sar", "naive"), samples=50_000)
    (name, value), = target.items()
    change = abs(value - FAMILIES[family].parameter(name).default)
    assert row["sar"] <= WITHIN * change, row
    assert row["naive"] > 5 * WITHIN * change  # the truth is not a scaled base: the rule matters


@pytest.mark.parametrize("width", [900, 1000, 1600])
def test_by_pitch_a_cot_end_gets_as_many_spindles_as_fit_at_the_spacing(width):
    family = FAMILIES["cot_end"]
    base_values = family.resolve({})
    base = tessellate(build(family, {}))
    count = pitch_count(width, base_values)
    assert count != base_values["spindles"]
    truth = tessellate(family.build(family.resolve({"width": width, "spindles": count})))
    out = resize(base, analyze(base), (width, None, None), patterns="pitch")
    assert out.num_faces == truth.num_faces
    assert hausdorff(out, truth, 50_000) <= WITHIN * abs(width - base_values["width"])
    # the regular rule keeps nine spindles at wider or narrower gaps
    regular = resize(base, analyze(base), (width, None, None))
    assert regular.num_faces == base.num_faces


def test_the_rows_are_found_on_the_families():
    bench = analyze(tessellate(build("slatted_bench", {})))
    (slats,) = bench.axis("y").patterns
    assert slats.count == 6 and slats.regular and slats.margins == (False, False)
    cot = analyze(tessellate(build("cot_end", {})))
    (spindles,) = cot.axis("x").patterns
    assert spindles.count == 9 and spindles.margins == (True, True)
    assert spindles.pitch == pytest.approx(np.mean(np.diff([e[0] for e in spindles.elements])))
