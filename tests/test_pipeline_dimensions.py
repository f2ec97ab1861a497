"""Named dimensions against the families rebuilt with them (real cadquery builds)."""

import pytest

from pipeline.families import FAMILIES
from pipeline.truth import DIMENSION_FAMILIES, dimension_truth

#: A resize by a named dimension must match the rebuilt family within this share of the change.
DIMENSION_TRUTH_SHARE = 0.005


@pytest.mark.slow
@pytest.mark.parametrize("family, name", DIMENSION_FAMILIES)
def test_a_named_dimension_changes_what_the_rebuilt_family_changes(family, name):
    p = FAMILIES[family].parameter(name)
    rows = dimension_truth(family, name, [p.min, p.max], samples=30_000)
    for row in rows:
        assert row["share"] <= DIMENSION_TRUTH_SHARE, row
        assert row["naive"] > 10 * row["sar"] and row["naive"] > 2.0, row   # scaling the height is not it
