"""`make bench`: regenerate every figure docs/benchmarks.md quotes, into out/evaluation/ and the page.

Runs each measurement script (ground truth on the parametric families, coverage on the real
corpus, hardware and accessories, texture figures, speed, the command line at scale), collects
their Markdown tables into out/evaluation/index.md and index.html with PNG plots (matplotlib),
and prints the tables. Where the corpus is missing it says so and shows the rest.

docs/benchmarks.md is written too: each block between ``<!-- make bench: KEY -->`` and
``<!-- end make bench -->`` becomes the figures of section KEY as this run measured them, and its
plot is copied over the one the page shows (docs/images/evaluation-KEY.png, ``_`` as ``-``). The
prose around the blocks, what the figures mean, is written by hand; blocks of sections not run
keep what they hold.

    python -m scripts.evaluation [--corpus DIR] [--only NAME ...]
"""

import argparse
import contextlib
import importlib
import io as textio
import json
import platform
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "evaluation"
PAGE = ROOT / "docs" / "benchmarks.md"
PAGE_IMAGES = ROOT / "docs" / "images"

#: A block of docs/benchmarks.md that make bench writes: the figures of one section.
PAGE_BLOCK = re.compile(r"(?P<start><!-- make bench: (?P<key>[a-z_]+) -->\n)(?P<body>.*?)(?P<end><!-- end make bench -->)",
                        re.S)


def sections(corpus):
    """(key, title, module, argv, plot) for every part of the report, in order."""
    corpus_args = ["--corpus", str(corpus)]
    return [
        ("ground_truth", "Ground truth on the parametric families", "scripts.ground_truth", [],
         plot_ground_truth),
        ("coverage", "Coverage on real furniture", "scripts.corpus_coverage", corpus_args,
         plot_coverage),
        ("looks_right", "Looks right: the furniture people resize, widened and narrowed",
         "scripts.looks_right", corpus_args + ["--sheet", str(OUT / "looks_right_flagged.png")], None),
        ("patterns", "Patterns: rows of slats and spindles kept regular, or at their pitch",
         "scripts.bench_patterns", [], None),
        ("function", "Function: seating, beds and tables made taller and lower",
         "scripts.function_table", corpus_args + ["--sheet", str(OUT / "function_sheet.png")], None),
        ("structure", "Hardware, setbacks and loose accessories: families rebuilt at another size",
         "scripts.structure_bench", [], None),
        ("texture", "Textures: UV Jacobian kept", "scripts.texture_figures", corpus_args, None),
        ("speed", "Speed", "scripts.bench", [], None),
        ("cli", "The command line at scale: files, memory, start-up", "scripts.bench_cli", [], plot_cli),
        ("reliability", "Reliability: hostile input and memory limits", "scripts.bench_reliability", [],
         None),
    ]


def run_section(module_name, argv):
    """Run a script's main(argv); returns (exit code, what it printed, what it complained)."""
    out, err = textio.StringIO(), textio.StringIO()
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as error:
        if error.name == module_name:
            return None, "", f"{module_name} is not part of this checkout"
        raise
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = module.main(argv)
    return code or 0, out.getvalue(), err.getvalue()


def fill_page(text, bodies):
    """``text`` with each ``make bench`` block's body replaced by ``bodies[key]`` (Markdown);
    blocks whose key is not in ``bodies`` stay as they are."""
    def replace(match):
        body = bodies.get(match["key"])
        return match[0] if body is None else f"{match['start']}{body.strip()}\n{match['end']}"

    return PAGE_BLOCK.sub(replace, text)


def page_body(printed, date, seconds):
    """A section's block on docs/benchmarks.md: its tables and when they were measured."""
    return f"{printed.strip()}\n\n_Measured {date} by `make bench` ({seconds:.0f} s)._"


def page_image(key):
    """Where docs/benchmarks.md shows a section's plot (the prose beside its block links it)."""
    return PAGE_IMAGES / f"evaluation-{key.replace('_', '-')}.png"


def write_page(bodies, images):
    """Rewrite docs/benchmarks.md's blocks of the sections run (atomically) and copy their plots
    beside it (``images``: key -> PNG path); the keys written."""
    from SARWorkbench.io import atomic_write

    text = PAGE.read_text(encoding="utf-8")
    keys = [m["key"] for m in PAGE_BLOCK.finditer(text) if m["key"] in bodies]
    if keys:
        atomic_write(PAGE, fill_page(text, bodies).encode("utf-8"))
    for key in keys:
        if images.get(key) is not None:
            atomic_write(page_image(key), Path(images[key]).read_bytes())
    return keys


def plot_ground_truth(figures):
    """Bar chart: worst Hausdorff error per family for ours, the paper's rule and naive scaling."""
    path = OUT / "ground_truth.json"
    if not path.exists():
        return None
    families = json.loads(path.read_text(encoding="utf-8"))["families"]
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9, 4))
    width = 0.27
    for k, (key, label) in enumerate([("sar", "ours"), ("paper", "paper's rule"), ("naive", "naive scaling")]):
        worst = [max(t[key] for t in f["targets"]) for f in families]
        ax.bar([i + (k - 1) * width for i in range(len(families))], worst, width, label=label)
    ax.set_xticks(range(len(families)), [f["family"] for f in families], rotation=20)
    ax.set_ylabel("worst distance to the rebuilt truth (mm)")
    ax.set_yscale("symlog", linthresh=0.1)
    ax.set_ylim(bottom=0)
    ax.legend()
    ax.set_title("Resizing the base build vs rebuilding the family at the target size")
    fig.tight_layout()
    image = OUT / "ground_truth.png"
    fig.savefig(image, dpi=110)
    plt.close(fig)
    return image


def plot_coverage(figures):
    """Clean share per category (paper vs ours) and the distortion histogram ours vs naive."""
    path = OUT / "coverage.json"
    if not path.exists():
        return None
    data = json.loads(path.read_text(encoding="utf-8"))
    summary, rows = data["summary"], data["rows"]
    plt = _pyplot()
    import numpy as np

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.2))
    categories = list(summary["categories"])
    x = np.arange(len(categories))
    rules = [("paper", "paper's rule, clean"), ("ours", "ours, clean"),
             ("ours_clean_or_right", "ours, clean or looks right")]
    for k, (rule, label) in enumerate(rules):
        left.bar(x + (k - 1) * 0.27, [100 * summary["categories"][c].get(rule, 0.0) for c in categories], 0.27,
                 label=label)
    left.set_xticks(x, categories, rotation=15)
    left.set_ylabel("(model, axis) pairs grown 1.5x (%)")
    left.legend(fontsize=8)
    ours = [r["distortion_deg"] for r in rows if r.get("rule") == "ours" and r.get("distortion_deg") is not None]
    naive = [r["naive_distortion_deg"] for r in rows if r.get("rule") == "ours" and "naive_distortion_deg" in r]
    bins = np.logspace(-8, 2, 41)
    right.hist(np.clip(ours, 1e-8, None), bins, alpha=0.7, label="ours (resizes it made)")
    right.hist(np.clip(naive, 1e-8, None), bins, alpha=0.7, label="naive scaling")
    right.set_xscale("log")
    right.axvline(1.0, color="grey", lw=0.8, ls="--")
    right.set_xlabel("area-weighted mean normal change at 1.5x (degrees)")
    right.set_ylabel("(model, axis) pairs")
    right.legend(fontsize=8)
    fig.suptitle(f"{summary['models']} real furniture models (Sweet Home 3D CC0 corpus)")
    fig.tight_layout()
    image = OUT / "coverage.png"
    fig.savefig(image, dpi=110)
    plt.close(fig)
    return image


def plot_cli(figures):
    """Time and peak memory of `sar resize` against triangle count (drawn by scripts.bench_cli)."""
    image = OUT / "cli_scale.png"
    return image if image.exists() else None


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", type=Path, default=ROOT.parent / "shared" / "corpus" / "sh3d-cc0",
                        help="folder of furniture models with index.csv (default ../shared/corpus/sh3d-cc0)")
    parser.add_argument("--only", nargs="*",
                        help="section keys to run (ground_truth coverage looks_right patterns texture speed cli "
                             "reliability)")
    args = parser.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    corpus_there = (args.corpus / "index.csv").exists()
    machine = (f"{time.strftime('%Y-%m-%d')}, {platform.node() or 'this machine'}: "
               f"{__import__('os').cpu_count()} cores, {platform.platform()}, Python {platform.python_version()}")
    parts = [f"# SARWorkbench evaluation\n\nMeasured {machine}."]
    if not corpus_there:
        parts.append(f"\n**The corpus is missing** ({args.corpus}): the coverage and corpus texture "
                     "figures are left out. Point `--corpus DIR` at a folder of furniture models.")
    kept = OUT / "sections"
    kept.mkdir(exist_ok=True)
    failed, bodies, images = [], {}, {}
    for key, title, module, section_argv, plot in sections(args.corpus):
        saved = kept / f"{key}.md"
        if args.only and key not in args.only:
            # sections not asked for this time come from their last run, dated there
            parts.append(saved.read_text(encoding="utf-8") if saved.exists() else f"\n## {title}\n\nNot run yet.")
            continue
        if key in ("coverage", "looks_right") and not corpus_there:
            parts.append(f"\n## {title}\n\nLeft out: no corpus at {args.corpus}.")
            continue
        started = time.time()
        print(f"[{key}] running {module} ...", file=sys.stderr, flush=True)
        try:
            code, printed, complained = run_section(module, section_argv)
        except Exception as error:  # one broken section must not lose the others' figures
            failed.append(key)
            parts.append(f"\n## {title}\n\nFailed: {type(error).__name__}: {error}")
            print(f"[{key}] FAILED: {type(error).__name__}: {error}", file=sys.stderr, flush=True)
            continue
        seconds = time.time() - started
        if code is None:
            parts.append(f"\n## {title}\n\nLeft out: {complained}.")
            continue
        body = printed.strip() or "(no output)"
        if code:
            failed.append(key)
            body += f"\n\n(exit code {code}: {complained.strip().splitlines()[-1] if complained.strip() else ''})"
        image = plot(None) if plot else None
        picture = f"\n\n![{title}]({image.name})" if image else ""
        section = f"\n## {title}\n\n{body}{picture}\n\n_{time.strftime('%Y-%m-%d')}, {seconds:.0f} s_"
        saved.write_text(section)
        parts.append(section)
        if not code:
            bodies[key], images[key] = page_body(printed, time.strftime("%Y-%m-%d"), seconds), image
        print(f"[{key}] done in {seconds:.0f} s", file=sys.stderr, flush=True)
    text = "\n".join(parts) + "\n"
    (OUT / "index.md").write_text(text)
    write_html(text, OUT / "index.html")
    print(text)
    print(f"written {OUT.relative_to(ROOT)}/index.md and index.html", file=sys.stderr)
    written = write_page(bodies, images)
    if written:
        print(f"written {PAGE.relative_to(ROOT)}: {', '.join(written)}", file=sys.stderr)
    return 1 if failed else 0


def write_html(markdown_text, path):
    from markdown_it import MarkdownIt

    body = MarkdownIt("commonmark").enable("table").render(markdown_text)
    style = ("body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}"
             "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px}"
             "img{max-width:100%}code{background:#f3f3f3}")
    path.write_text(f"<!doctype html><meta charset='utf-8'><title>SARWorkbench evaluation</title>"
                    f"<style>{style}</style>{body}")


if __name__ == "__main__":
    sys.exit(main())
