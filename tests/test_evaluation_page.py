"""docs/benchmarks.md is written by `make bench`: the blocks it marks hold the figures of the
sections that measure them, and the prose around them stays as written."""

import re
from pathlib import Path

from scripts.evaluation import PAGE, PAGE_BLOCK, fill_page, page_image, sections

PAGE_TEXT = """# Figures

What the first table means.

<!-- make bench: ground_truth -->
| old | table |
<!-- end make bench -->

Prose between.

<!-- make bench: speed -->
| kept |
<!-- end make bench -->
"""


def test_a_block_gets_its_sections_figures_and_nothing_else_changes():
    out = fill_page(PAGE_TEXT, {"ground_truth": "| new | table |\n\n_Measured today._\n"})
    assert "| new | table |\n\n_Measured today._\n<!-- end make bench -->" in out
    assert "| old | table |" not in out and "| kept |" in out
    assert out.replace("| new | table |\n\n_Measured today._", "| old | table |") == PAGE_TEXT


def test_the_pages_blocks_name_sections_that_make_bench_runs():
    text = PAGE.read_text(encoding="utf-8")
    keys = [m["key"] for m in PAGE_BLOCK.finditer(text)]
    assert keys, "docs/benchmarks.md has no block make bench writes"
    starts = re.findall(r"<!-- make bench: [a-z_]+ -->", text)
    ends = re.findall(r"^<!-- end make bench -->$", text, re.M)
    assert len(starts) == len(ends) == len(keys), (starts, len(ends))
    known = {key for key, *_ in sections(Path("corpus"))}
    assert set(keys) <= known, set(keys) - known
    assert len(set(keys)) == len(keys), keys


def test_a_blocks_plot_is_copied_over_the_one_the_page_shows():
    text = PAGE.read_text(encoding="utf-8")
    image = page_image("ground_truth")
    assert image.is_file() and f"(images/{image.name})" in text
