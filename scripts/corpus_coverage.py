"""Coverage on real furniture: which (model, axis) pairs grow to 1.5x cleanly.

Clean (strict) means: exact target extent, every triangle with |n . axis| > 0.1 keeps its edge
lengths along the axis, and the area-weighted mean normal change stays under 1 degree. Three
rules: the paper's (short_run=0, no fallbacks, no fold check), ours (the product's defaults),
and ours with the opt-in natural frame (sizes then measured in that frame).

The strict reading counts a sliver stretched 50-fold as clean and a cushion widened by a hair
of curvature as not: for ours it is joined by *looks right*: exact, under 1 degree, and none of
the flags of :mod:`scripts.resize_flags` (a gap opening, a small part stretched, asymmetric on a
symmetric model, all in the outer fifths, a sliver, an accessory stretched, a UV leaving its
island); a stricter column adds the flags on the stretch's own shape (uneven gaps in a row, a
straight member bent, a crease where the surface is curved). Against a baseline's rows
(``scripts/data/coverage_baseline.json``), a pair that was clean and looked right must still
be clean or look right.

    python -m scripts.corpus_coverage [--corpus DIR] [--jobs N] [--json OUT]
"""

import argparse
import csv
import json
import multiprocessing
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from SARWorkbench.core.tol import THIN_STRETCH  # below it the analysis warns

ROOT = Path(__file__).resolve().parent.parent
GROWTH = 1.5

RULES = {
    "paper": dict(short_run=0.0, strategies=(), fold_check=False),
    "ours": dict(),
    "ours_natural_frame": dict(frame="natural"),
}


def default_corpus():
    return ROOT.parent / "shared" / "corpus" / "sh3d-cc0"


def clean_growth(mesh, analysis, axis, growth=GROWTH):
    """(clean, reason, distortion_deg, resized mesh or None) for growing one axis by ``growth``."""
    from SARWorkbench.core import ResizeError, distortion_report, resize

    target = analysis.axes[axis].extent * growth
    size = [None] * 3
    size[axis] = target
    try:
        out = resize(mesh, analysis, size)
    except ResizeError as error:
        return False, "refused: " + str(error).split(":")[0], None, None
    if analysis.frame is not None:
        # sizes are in the natural frame: measure there
        from SARWorkbench.core import Mesh
        mesh = Mesh(analysis.frame_vertices(mesh.vertices), mesh.faces)
        out = Mesh(analysis.frame_vertices(out.vertices), out.faces)
    resized = out
    report = distortion_report(mesh, out)
    name = "xyz"[axis]
    exact = abs(report["extents_after"][axis] - target) <= 1e-6 * target
    rigid = report["rigid_edge_error"][name] <= 1e-6
    smooth = report["normal_change_deg"] < 1.0
    reason = "clean" if exact and rigid and smooth else (
        "extent" if not exact else "rigid" if not rigid else "distortion")
    return reason == "clean", reason, report["normal_change_deg"], resized


def naive_distortion(mesh, growth=GROWTH):
    """Mean normal change (degrees) of plain scaling by ``growth`` along each axis."""
    from SARWorkbench.core import distortion_report

    out = []
    for axis in range(3):
        scale = np.ones(3)
        scale[axis] = growth
        out.append(distortion_report(mesh, mesh.replace(vertices=mesh.vertices * scale))["normal_change_deg"])
    return out


def evaluate(model_path):
    """Rows for one model: per rule and axis, clean or not, the strategy and the distortion."""
    from SARWorkbench import io
    from SARWorkbench.core import analyze

    started = time.perf_counter()
    rows = []
    try:
        asset = io.load(model_path)
    except Exception as error:  # a load failure is a finding, not a crash of the survey
        return [{"model": str(model_path), "error": f"{type(error).__name__}: {error}"}]
    naive = naive_distortion(asset.mesh)
    from scripts.resize_flags import SHAPE_FLAGS, flags_for, is_mirror_symmetric, part_labels

    labels, count = part_labels(asset.mesh)
    for rule, options in RULES.items():
        # the corpus is Y up; coverage is the stretch along each axis by geometry alone, so the
        # height rule of seating and beds (their seat and arms kept, a taller back) is left out
        # here: scripts/function_table measures it
        an = analyze(asset.mesh, groups=asset.part_masks(), up="y", kind="other", **options)
        for axis in range(3):
            clean, reason, distortion, out = clean_growth(asset.mesh, an, axis)
            a = an.axes[axis]
            share = a.active_length / a.extent if a.extent > 0 else 0.0
            row = {"model": str(model_path), "rule": rule, "axis": "xyz"[axis],
                   "strategy": a.strategy, "clean": clean, "reason": reason,
                   "active_share": share,
                   "distortion_deg": distortion, "naive_distortion_deg": naive[axis]}
            if rule == "ours":
                flags = ["refused"] if out is None else flags_for(
                    asset.mesh, out, axis, a.extent * GROWTH, labels, count,
                    a.extent > 0 and is_mirror_symmetric(asset.mesh, axis))[0]
                row["flags"] = flags
                fine = distortion is not None and distortion < 1.0 and reason not in ("extent",)
                # the flags of parts, gaps, symmetry and slivers; the stricter reading adds those
                # on the stretch's own shape (rows, straight members, creases)
                row["looks_right"] = fine and not [f for f in flags if f not in SHAPE_FLAGS]
                row["looks_right_strict"] = fine and not flags
            rows.append(row)
    for row in rows:
        row["seconds"] = time.perf_counter() - started
    return rows


def survey(corpus, jobs=2, progress=None):
    """Evaluate every model listed in the corpus' index.csv."""
    index = list(csv.DictReader(open(corpus / "index.csv", newline="")))
    paths = [corpus / row["model"] for row in index]
    category = {str(corpus / row["model"]): row["category"] for row in index}
    rows = []
    with multiprocessing.get_context("spawn").Pool(jobs) as pool:
        for k, result in enumerate(pool.imap_unordered(evaluate, paths)):
            rows.extend(result)
            if progress:
                progress(k + 1, len(paths))
    for row in rows:
        row["category"] = category[row["model"]]
    return rows


def summarise(rows):
    """Per category and overall: pairs and clean shares per rule, strategies used by ours."""
    table = defaultdict(lambda: defaultdict(list))
    strategies = Counter()
    errors = [r for r in rows if "error" in r]
    for row in rows:
        if "error" in row:
            continue
        table[row["category"]][row["rule"]].append(row["clean"])
        table["All"][row["rule"]].append(row["clean"])
        if row["rule"] == "ours":
            strategies[row["strategy"]] += 1
            # the stricter reading: clean, and at least THIN_STRETCH of the axis does the stretching
            broad = row["clean"] and row["active_share"] >= THIN_STRETCH
            table[row["category"]]["ours_broad"].append(broad)
            table["All"]["ours_broad"].append(broad)
            good = row["clean"] or row.get("looks_right", False)
            table[row["category"]]["ours_clean_or_right"].append(good)
            table["All"]["ours_clean_or_right"].append(good)
            strict = row["clean"] or row.get("looks_right_strict", False)
            table[row["category"]]["ours_clean_or_right_strict"].append(strict)
            table["All"]["ours_clean_or_right_strict"].append(strict)
    summary = {}
    for category in sorted(table, key=lambda c: (c == "All", c)):
        rules = table[category]
        summary[category] = {"pairs": len(rules["ours"]),
                             **{rule: float(np.mean(v)) for rule, v in rules.items()}}
    return {"categories": summary, "strategies": dict(strategies),
            "models": len({r["model"] for r in rows}), "errors": errors}


def markdown(summary):
    lines = ["| category | pairs | paper's rule | ours | ours, natural frame (opt-in) | "
             f"ours, at least {THIN_STRETCH:.0%} of the axis stretching | ours, clean or looks right | "
             "the same, with the row, member and crease flags |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for category, row in summary["categories"].items():
        name = f"**{category}**" if category == "All" else category
        lines.append(f"| {name} | {row['pairs']} | {row['paper']:.1%} | {row['ours']:.1%} | "
                     f"{row['ours_natural_frame']:.1%} | {row['ours_broad']:.1%} | "
                     f"{row['ours_clean_or_right']:.1%} | {row['ours_clean_or_right_strict']:.1%} |")
    used = ", ".join(f"{k} {v}" for k, v in sorted(summary["strategies"].items(), key=lambda kv: -kv[1]))
    lines.append("")
    lines.append(f"Strategies ours used per (model, axis) pair: {used}.")
    if "worse" in summary:
        worse = summary["worse"]
        lines.append("")
        lines.append(f"Pairs the baseline grew cleanly and that looked right, now neither clean nor "
                     f"looking right: {len(worse)}"
                     + ("" if not worse else " (" + "; ".join(f"{w['model']} {w['axis']}" for w in worse) + ")") + ".")
    return "\n".join(lines)


def compare(rows, baseline_rows):
    """Pairs (rule ours) clean and looking right in the baseline, now neither clean nor right."""
    def key(r):
        return Path(r["model"]).name, r["axis"]

    before = {key(r): r for r in baseline_rows if r.get("rule") == "ours"}
    worse = []
    for row in rows:
        if row.get("rule") != "ours" or "error" in row:
            continue
        old = before.get(key(row))
        if old and old["clean"] and old.get("looks_right") and not (row["clean"] or row["looks_right"]):
            worse.append({"model": key(row)[0], "axis": row["axis"], "flags": row["flags"], "reason": row["reason"]})
    return worse


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--corpus", type=Path, default=default_corpus(),
                        help="folder holding index.csv and the models (default ../shared/corpus/sh3d-cc0)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json", type=Path, default=ROOT / "out" / "evaluation" / "coverage.json")
    args = parser.parse_args(argv)
    if not (args.corpus / "index.csv").exists():
        print(f"no corpus at {args.corpus} (index.csv missing); use --corpus DIR", file=sys.stderr)
        return 2
    from rich.progress import Progress

    with Progress(transient=True) as bar:
        task = bar.add_task("models", total=None)
        rows = survey(args.corpus, args.jobs, lambda k, n: bar.update(task, completed=k, total=n))
    summary = summarise(rows)
    baseline = ROOT / "scripts" / "data" / "coverage_baseline.json"
    if baseline.exists():
        summary["worse"] = compare(rows, json.loads(baseline.read_text(encoding="utf-8"))["rows"])
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps({"summary": summary, "rows": rows}, indent=1))
    print(markdown(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
