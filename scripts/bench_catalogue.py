"""The catalogue's speed: variants per second with 1 and 2 worker processes.

A sofa catalogue of 24 sizes (STL and GLB, manifold3d check, thumbnail each) is made from the
family's base build, once in this process and once with two worker processes (``--jobs 2``;
process start-up is included, as a user waits for it too). The baseline is what the catalogue
replaces: rebuilding each variant with cadquery, tessellating it and writing it. A last row
makes the first 8 variants with the deviation from the rebuilt truth measured for each (the
default of ``sar catalogue``, which rebuilds the family for the check).

``run()`` returns the rows ``make bench`` prints (scripts/bench.py); ``python -m
scripts.bench_catalogue`` prints them alone.
"""

import os
import tempfile
import time
from pathlib import Path

FAMILY = "sofa"
NUM_VARIANTS = 24
#: Variants of the row with the truth check (it rebuilds each one, so it is the slow row).
NUM_TRUTH_VARIANTS = 8


def parameter_sets(count=NUM_VARIANTS):
    """Sizes spread over the family's ranges: width, depth and height all change."""
    from pipeline.families import FAMILIES

    family = FAMILIES[FAMILY]
    p = {name: family.parameter(name) for name in ("width", "depth", "height")}
    sets = {}
    for k in range(count):
        t = (k + 0.5) / count
        sets[f"v{k:02d}"] = {"width": round(p["width"].min + t * (p["width"].max - p["width"].min)),
                             "depth": round(p["depth"].min + ((3 * t) % 1) * (p["depth"].max - p["depth"].min)),
                             "height": round(p["height"].min + ((7 * t) % 1) * (p["height"].max - p["height"].min))}
    return sets


def time_catalogue(sets, jobs, truth):
    from pipeline.catalogue import run_catalogue

    with tempfile.TemporaryDirectory(prefix="sar-bench-") as folder:
        start = time.perf_counter()
        manifest = run_catalogue(FAMILY, sets, Path(folder) / "out", formats="stl,glb", jobs=jobs, truth=truth)
        seconds = time.perf_counter() - start
    failed = manifest["num_failed"]
    if failed:
        raise RuntimeError(f"{failed} variant(s) failed in the benchmark catalogue")
    return seconds


def time_rebuilds(sets):
    """The baseline: build, tessellate and write each variant with cadquery."""
    from pipeline.build import build, export, tessellate

    with tempfile.TemporaryDirectory(prefix="sar-bench-") as folder:
        start = time.perf_counter()
        for name, values in sets.items():
            solid = build(FAMILY, values)
            mesh = tessellate(solid)
            export(solid, Path(folder) / f"{name}.stl", mesh=mesh)
            export(solid, Path(folder) / f"{name}.glb", mesh=mesh)
        return time.perf_counter() - start


def measure(count=NUM_VARIANTS):
    sets = parameter_sets(count)
    time_rebuilds(dict(list(sets.items())[:1]))  # warm-up: cadquery's imports
    time_catalogue(dict(list(sets.items())[:1]), 1, False)  # and VTK's
    return {"variants": len(sets), "rebuild_s": time_rebuilds(sets),
            "one_job_s": time_catalogue(sets, 1, False), "two_jobs_s": time_catalogue(sets, 2, False),
            "truth_variants": NUM_TRUTH_VARIANTS,
            "one_job_truth_s": time_catalogue(dict(list(sets.items())[:NUM_TRUTH_VARIANTS]), 1, True),
            "cores": os.cpu_count()}


def run():
    """Rows for `make bench`: variants per second, against rebuilding each variant."""
    r = measure()
    n = r["variants"]
    rebuild, one, two = (n / r[k] for k in ("rebuild_s", "one_job_s", "two_jobs_s"))
    truth = r["truth_variants"] / r["one_job_truth_s"]
    label = f"{n} variants of the {FAMILY} family, STL + GLB + check + thumbnail"
    return [
        {"name": "catalogue: variants per second, 1 job", "value": one, "unit": "variants/s",
         "baseline": "cadquery rebuild per variant", "baseline_value": rebuild, "ratio": one / rebuild,
         "mesh": label},
        {"name": "catalogue: variants per second, 2 jobs", "value": two, "unit": "variants/s",
         "baseline": "1 job", "baseline_value": one, "ratio": two / one, "mesh": label},
        {"name": "catalogue with the truth check, 1 job", "value": truth, "unit": "variants/s",
         "baseline": "cadquery rebuild per variant", "baseline_value": rebuild, "ratio": truth / rebuild,
         "mesh": f"{r['truth_variants']} of the variants, with the deviation from the rebuilt sofa"},
    ]


if __name__ == "__main__":
    for item in run():
        print(f"{item['name']}: {item['value']:.3g} {item['unit']} ({item['ratio']:.2f}x "
              f"{item['baseline']}, {item['baseline_value']:.3g}); {item['mesh']}")
