"""Rows of congruent parts: the families that encode the rule, resized against their rebuild.

The slatted bench (its slats stay, the gaps between them change alike) and the cot end (its
spindles stay evenly spaced between the posts) are resized to their smallest and largest size
along the row by the default rule ("regular"), by the paper's ("stretch") and by naive scaling,
and compared with the family rebuilt there (symmetric Hausdorff distance, as the ground truth
does); by pitch, the cot end is resized to other widths and compared with the family rebuilt
with as many spindles as fit at the base build's spacing (``cot_end.pitch_count``). Every
resize must match within 0.5% of the size change.

Prints Markdown tables and writes out/evaluation/patterns.json.

    python -m scripts.bench_patterns
"""

import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "evaluation" / "patterns.json"

#: A resize matches its rebuild within this share of the size change.
WITHIN = 0.005
#: Probes per surface (the ground truth's figure is 200,000; rows of boxes need fewer).
SAMPLES = 100_000

#: (family, size parameter) of the rows measured.
ROWS = (("slatted_bench", "depth"), ("cot_end", "width"))
#: The cot end's widths resized by pitch.
PITCH_WIDTHS = (900, 1000, 1400, 1600)


def measure():
    from pipeline.build import build, tessellate
    from pipeline.families import FAMILIES
    from pipeline.families.cot_end import pitch_count
    from pipeline.params import SIZE_NAMES
    from pipeline.truth import hausdorff, naive_resize
    from SARWorkbench.core import analyze, resize

    rows = []
    for name, size in ROWS:
        family = FAMILIES[name]
        base = tessellate(build(family, {}))
        analysis = analyze(base)
        parameter = family.parameter(size)
        for value in (parameter.min, parameter.max):
            values = family.resolve({size: value})
            target = [values[n] for n in SIZE_NAMES]
            truth = tessellate(family.build(values))
            change = abs(value - parameter.default)
            row = {"family": name, "size": size, "value": value, "change": change}
            for mode in ("regular", "stretch"):
                row[mode] = hausdorff(resize(base, analysis, target, patterns=mode), truth, SAMPLES)
            row["naive"] = hausdorff(naive_resize(base, target), truth, SAMPLES)
            row["holds"] = row["regular"] <= WITHIN * change
            rows.append(row)
    family = FAMILIES["cot_end"]
    base_values = family.resolve({})
    base = tessellate(build(family, {}))
    analysis = analyze(base)
    pitch = []
    for width in PITCH_WIDTHS:
        count = pitch_count(width, base_values)
        truth = tessellate(family.build(family.resolve({"width": width, "spindles": count})))
        out = resize(base, analysis, (width, None, None), patterns="pitch")
        change = abs(width - base_values["width"])
        error = hausdorff(out, truth, SAMPLES)
        pitch.append({"width": width, "spindles": count, "change": change, "pitch": error,
                      "regular": hausdorff(resize(base, analysis, (width, None, None)), truth, SAMPLES),
                      "holds": error <= WITHIN * change})
    return {"samples_per_mesh": SAMPLES, "within": WITHIN, "rows": rows, "pitch": pitch}


def markdown(data):
    lines = ["| family | size | change (mm) | regular (ours) | stretch (the paper's) | naive scaling | within 0.5% |",
             "|---|---|---:|---:|---:|---:|---|"]
    for r in data["rows"]:
        lines.append(f"| {r['family']} | {r['size']} {r['value']:g} | {r['change']:g} | {r['regular']:.3f} mm | "
                     f"{r['stretch']:.3f} mm | {r['naive']:.3f} mm | {'yes' if r['holds'] else 'NO'} |")
    lines += ["", "| cot end width | spindles at the spacing | by pitch | regular (nine spindles) | within 0.5% |",
              "|---:|---:|---:|---:|---|"]
    for r in data["pitch"]:
        lines.append(f"| {r['width']:g} | {r['spindles']} | {r['pitch']:.3f} mm | {r['regular']:.3f} mm | "
                     f"{'yes' if r['holds'] else 'NO'} |")
    lines += ["", f"Symmetric Hausdorff distance to the family rebuilt at the size, {data['samples_per_mesh']:,} "
              "probes per surface. By pitch the truth is the cot end rebuilt with as many spindles as fit at "
              "the base build's spacing; the regular rule keeps nine at wider or narrower gaps."]
    return "\n".join(lines)


def main(argv=None):
    data = measure()
    data["date"] = time.strftime("%Y-%m-%d")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(data, indent=1) + "\n")
    print(markdown(data))
    return 0 if all(r["holds"] for r in data["rows"] + data["pitch"]) else 1


if __name__ == "__main__":
    sys.exit(main())
