"""The hardware, setback and accessory families: a resize matches the family rebuilt at the target."""

import pytest

from scripts import structure_bench


@pytest.fixture(scope="module")
def rows():
    return structure_bench.measure(samples=4000)


def test_every_family_matches_its_rebuild_within_half_a_percent_of_the_change(rows):
    assert len(rows) == 6
    for row in rows:
        assert row["share"] <= structure_bench.SHARE, row
        # naive scaling misses it by far: the families do test the rules
        assert row["naive"] > 10 * max(row["sar"], 0.01 * abs(row["change_mm"]) * structure_bench.SHARE), row


def test_the_makers_figures_are_kept(rows):
    for row in rows:
        ours, naive = row["sar_figure"], row["naive_figure"]
        if row["family"] == "drawer_front":
            assert ours["centres_mm"] == pytest.approx(structure_bench.HANDLE_CENTRES, abs=1e-6)
            assert abs(ours["off_centre_mm"]) < 1e-6
            assert abs(naive["centres_mm"] - structure_bench.HANDLE_CENTRES) > 20
        elif row["family"] == "cabinet_side":
            assert ours["setback_mm"] == pytest.approx(structure_bench.SETBACK, abs=1e-6)
            assert abs(ours["middle_off_centre_mm"]) < 1e-6
        else:
            assert ours["pillow_widths_mm"] == pytest.approx([structure_bench.PILLOW[0]] * 2, abs=1e-6)
            assert naive["pillow_widths_mm"][0] != pytest.approx(structure_bench.PILLOW[0], abs=1.0)


def test_the_table_says_how_many_hold(rows):
    text = structure_bench.markdown(rows)
    assert "SAR within 0.5% of the size change: 6 of 6." in text
