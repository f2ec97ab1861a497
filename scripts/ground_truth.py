"""The ground-truth table: each family's base build resized, against the family rebuilt.

For every family, its default build is resized to nine targets (each size at its minimum and
at its maximum, then all three at their maximum, all three at their minimum, and the width at
its maximum with the others at their minimum) by three methods: SAR with the product's
defaults, the paper's rule (every slab stretches: ``short_run=0``, no fallbacks, no fold check)
and naive scaling. Each result is compared with the family rebuilt at the target, by the
symmetric Hausdorff distance after aligning the bounding boxes' minimum corners (DESIGN.md).

Prints a Markdown table (the largest deviation over the targets, per family and method) and
writes every figure to out/evaluation/ground_truth.json. A second table does the same for the
named dimensions the families rebuild (a chair's and a settee's seat height, a bed's sleeping
height): the base resized with ``dims={name: value}`` against the family rebuilt with that value
and the overall height changed by as much, at the parameter's minimum and maximum; the error
must stay within 0.5% of the change.

    python -m scripts.ground_truth [FAMILY ...]
"""

import json
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "evaluation" / "ground_truth.json"

METHOD_TITLES = {"sar": "SAR (ours)", "paper": "paper's rule (short_run=0)", "naive": "naive scaling"}


def targets(family):
    """Each size at its minimum and maximum, then several at once: all three at their maximum,
    all three at their minimum (the deepest shrink the family allows), and the width at its
    maximum with depth and height at their minimum (growing and shrinking together)."""
    from pipeline.params import SIZE_NAMES

    rows = []
    for name in SIZE_NAMES:
        p = family.parameter(name)
        rows += [{name: p.min}, {name: p.max}]
    rows.append({name: family.parameter(name).max for name in SIZE_NAMES})
    rows.append({name: family.parameter(name).min for name in SIZE_NAMES})
    width, *others = SIZE_NAMES
    rows.append({width: family.parameter(width).max, **{name: family.parameter(name).min for name in others}})
    return rows


def measure(names=None):
    """Ground-truth rows for the named families (all by default)."""
    from pipeline import tol
    from pipeline.families import FAMILIES
    from pipeline.params import SIZE_NAMES
    from pipeline.truth import METHODS, ground_truth

    results = []
    for name in names or FAMILIES:
        family = FAMILIES[name]
        start = time.perf_counter()
        rows = ground_truth(family, targets(family))
        results.append({
            "family": name,
            "base_size": [family.parameter(n).default for n in SIZE_NAMES],
            "targets": rows,
            "max_mm": {m: max(r[m] for r in rows) for m in METHODS},
            "seconds": round(time.perf_counter() - start, 1),
        })
    from pipeline.truth import DIMENSION_FAMILIES, dimension_truth

    dimensions = []
    for family_name, dimension in DIMENSION_FAMILIES:
        if names and family_name not in names:
            continue
        p = FAMILIES[family_name].parameter(dimension)
        dimensions.append({"family": family_name, "dimension": dimension,
                           "rows": dimension_truth(family_name, dimension, [p.min, p.max])})
    return {"samples_per_mesh": tol.HAUSDORFF_SAMPLES, "linear_deflection_mm": tol.LINEAR_DEFLECTION_MM,
            "angular_deflection_rad": tol.ANGULAR_DEFLECTION_RAD, "families": results,
            "dimensions": dimensions}


def markdown(data):
    from pipeline.truth import METHODS

    lines = ["| family | base size (mm) | " + " | ".join(METHOD_TITLES[m] for m in METHODS) + " |",
             "|---|---|" + "---:|" * len(METHODS)]
    for f in data["families"]:
        size = " x ".join(f"{v:g}" for v in f["base_size"])
        lines.append(f"| {f['family']} | {size} | " + " | ".join(f"{f['max_mm'][m]:.3f} mm" for m in METHODS) + " |")
    deep = sum("deep" in t.get("stages", ()) for f in data["families"] for t in f["targets"])
    lines += ["", f"Largest symmetric Hausdorff distance to the rebuilt family over {len(data['families'][0]['targets'])} "
              f"targets per family (each size at its minimum and maximum, then all three at their "
              f"maximum, all three at their minimum, and the width at its maximum with the others at "
              f"their minimum; {deep} targets shrink an axis into its second, deep stage), "
              f"{data['samples_per_mesh']:,} probes per surface; tessellation "
              f"{data['linear_deflection_mm']} mm / {data['angular_deflection_rad']} rad."]
    if data.get("dimensions"):
        lines += ["", "| family | named dimension | change (mm) | SAR (ours) | share of the change | naive scaling |",
                  "|---|---|---|---:|---:|---:|"]
        for d in data["dimensions"]:
            for r in d["rows"]:
                lines.append(f"| {d['family']} | {d['dimension']} | {r['change']:+g} | {r['sar']:.3f} mm | "
                             f"{r['share']:.3%} | {r['naive']:.3f} mm |")
        lines += ["", "A named dimension set alone (``resize(..., dims={name: value})``) against the family "
                  "rebuilt with that value and the overall height changed by as much: only the legs change."]
    return "\n".join(lines)


def main(argv=None):
    names = (argv if argv is not None else sys.argv[1:]) or None
    data = measure(names)
    data["machine"] = {"date": time.strftime("%Y-%m-%d"), "python": platform.python_version(),
                       "system": platform.platform()}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(data, indent=1) + "\n")
    print(markdown(data))
    return 0


if __name__ == "__main__":
    sys.exit(main())
