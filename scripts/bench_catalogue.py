"""The catalogue's speed, as users run it, against rebuilding every variant with cadquery.

A sofa catalogue of :data:`NUM_VARIANTS` sizes (width, depth and height all change) is made from
the family's base build with the defaults of ``sar catalogue``: a manifold3d check and a
thumbnail per variant, and the truth check on a sample of the variants (the family rebuilt at
their size, :data:`pipeline.catalogue.TRUTH_SAMPLE_SIZE` of them). Each catalogue is a ``sar
catalogue`` process of its own, as users run it: its start-up and imports, the base's build and
analysis and the sampled truth check are inside the timing, as a user waits for them, for one job
and two alike. The baseline is a process of its own too (its imports, cadquery's included, timed).

For each output format (STL + GLB, the default, then OBJ, 3MF, PLY and STEP alone):

- one job against the baseline the catalogue replaces, rebuilding each variant in one process
  with cadquery and writing the same format (build, tessellate for a mesh, write); bar: at least
  2x its variants per second;
- two worker processes (``--jobs 2``) against one job; bar: at least 1.7x;
- a Dask LocalCluster of two worker processes against ``--jobs 2`` (for the default formats and
  STEP); bar: at most 1.2x its time.

Every figure is the median of :data:`REPEATS` runs with their minimum and maximum, the runs of one
row interleaved with those of its baseline, in one run; beside them the processor seconds of each
process and the worker processes it ended (a Dask cluster's workers are not counted). ``run()`` returns the
rows ``make bench`` prints (scripts/bench.py); ``python -m scripts.bench_catalogue`` prints them
as docs/benchmarks.md's table.
"""

import os
import statistics
import tempfile
import time
from pathlib import Path

FAMILY = "sofa"
NUM_VARIANTS = 24
REPEATS = 3
#: Output formats measured: one catalogue each (OBJ, 3MF and PLY in one: each is a mesh writer
#: like STL's, and three more catalogues would add some 15 minutes to ``make bench``).
FORMAT_SETS = ("stl,glb", "step", "obj,3mf,ply")
#: Formats also run on a Dask cluster (it starts a cluster each time, so not all of them).
DASK_FORMATS = ("stl,glb", "step")

BARS = {"1 job": 2.0, "2 jobs": 1.7, "dask": 1 / 1.2}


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


#: Processor seconds of each process timed (it and the worker processes it waited for; a Dask
#: cluster's workers are not counted): what the work costs whatever else the machine runs.
CPU_SECONDS = []


def timed_process(command, cwd=None):
    """Wall seconds of a command run to its end, its processor seconds in :data:`CPU_SECONDS`."""
    import subprocess

    start = time.perf_counter()
    process = subprocess.Popen(command, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               env={**os.environ, "PYTHONPATH": str(ROOT)})
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - start
    process.returncode = os.waitstatus_to_exitcode(status)
    error = process.stderr.read().decode(errors="replace")
    process.stderr.close()
    if process.returncode:
        raise RuntimeError(f"{' '.join(map(str, command[:4]))} ... exited {process.returncode}: "
                           f"{error.strip().splitlines()[-1:] or ''}")
    CPU_SECONDS.append(usage.ru_utime + usage.ru_stime)
    return seconds


ROOT = Path(__file__).resolve().parent.parent


def time_catalogue(sets, formats, jobs=1, scheduler=None):
    """Seconds of one ``sar catalogue`` process with the defaults (sampled truth check,
    thumbnails), and the number of variants it checked against the truth and the worst deviation."""
    import json
    import sys

    with tempfile.TemporaryDirectory(prefix="sar-bench-") as folder:
        table = Path(folder) / "sets.json"
        table.write_text(json.dumps({"fileFormatVersion": "1", "parameterSets": sets}))
        out = Path(folder) / "out"
        command = [sys.executable, "-m", "SARWorkbench", "catalogue", FAMILY, "-p", str(table), "-o", str(out),
                   "--formats", formats, "--jobs", str(jobs)] + (["--scheduler", scheduler] if scheduler else [])
        seconds = timed_process(command, cwd=folder)
        manifest = json.loads((out / "manifest.json").read_text())
    failed = manifest["num_failed"]
    if failed:
        raise RuntimeError(f"{failed} variant(s) failed in the benchmark catalogue")
    worst = [v[k] for v in manifest["variants"] for k in ("deviation_mm", "step_deviation_mm")
             if v.get(k) is not None]
    return seconds, len(manifest["truth"]["checked"]), max(worst) if worst else None


def rebuild(sets, formats, folder):
    """The baseline's work: build each variant with cadquery and write the formats (a mesh format
    tessellates first, once for all of them)."""
    from pipeline.build import build, export, tessellate
    from SARWorkbench.io import write_mesh

    formats = formats.split(",")
    for name, values in sets.items():
        solid = build(FAMILY, values)
        mesh = tessellate(solid) if any(f != "step" for f in formats) else None
        for fmt in formats:
            if fmt == "step":
                export(solid, Path(folder) / f"{name}.{fmt}")
            else:  # the writer the catalogue uses (the pipeline's export has no PLY)
                write_mesh(mesh, Path(folder) / f"{name}.{fmt}")


def time_rebuilds(sets, formats):
    """Seconds of the baseline as a process of its own (:func:`rebuild`, its imports included)."""
    import json
    import sys

    with tempfile.TemporaryDirectory(prefix="sar-bench-") as folder:
        code = ("import json, sys; from scripts.bench_catalogue import rebuild; "
                "rebuild(json.loads(sys.argv[1]), sys.argv[2], sys.argv[3])")
        return timed_process([sys.executable, "-c", code, json.dumps(sets), formats, folder], cwd=folder)


class Cluster:
    """A Dask LocalCluster of two worker processes, one thread each, started outside the timing
    (a cluster is there before a catalogue is sent to it)."""

    def __enter__(self):
        import distributed

        self.cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                                dashboard_address=None, protocol="tcp", host="127.0.0.1")
        return self.cluster.scheduler_address

    def __exit__(self, *exc):
        self.cluster.close()
        return False


def spread(values):
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def measure(count=NUM_VARIANTS, repeats=REPEATS, format_sets=FORMAT_SETS, dask_formats=DASK_FORMATS,
            report=None):
    """Per format: seconds of each repeat for the rebuild, one job, two jobs and (some) Dask
    (``report(formats, figures)`` is told each format's figures as soon as they are measured)."""
    sets = parameter_sets(count)
    first = dict(list(sets.items())[:1])
    time_rebuilds(first, "stl,step")  # warm-up: the files cadquery's imports read
    time_catalogue(first, "stl,step")  # and VTK's, manifold3d's, FreeCAD's
    out = {"variants": count, "repeats": repeats, "cores": os.cpu_count(), "formats": {}}
    for formats in format_sets:
        runs = {"rebuild": [], "1 job": [], "2 jobs": [], "dask": []}
        cpu = {"rebuild": [], "1 job": [], "2 jobs": []}
        checked, worst = None, []
        for _ in range(repeats):  # interleaved: a slow spell of the machine hits every row alike
            runs["rebuild"].append(time_rebuilds(sets, formats))
            cpu["rebuild"].append(CPU_SECONDS[-1])
            seconds, checked, deviation = time_catalogue(sets, formats, 1)
            runs["1 job"].append(seconds)
            cpu["1 job"].append(CPU_SECONDS[-1])
            worst.append(deviation)
            runs["2 jobs"].append(time_catalogue(sets, formats, 2)[0])
            cpu["2 jobs"].append(CPU_SECONDS[-1])
            if formats in dask_formats:
                with Cluster() as address:
                    runs["dask"].append(time_catalogue(sets, formats, scheduler=address)[0])
        out["formats"][formats] = {"seconds": {k: v for k, v in runs.items() if v}, "cpu_seconds": cpu,
                                   "truth_checked": checked,
                                   "worst_deviation_mm": max(w for w in worst if w is not None)}
        if report is not None:
            report(formats, out["formats"][formats])
    return out


def rows(result):
    """Rows for `make bench`: variants per second (median, min-max), the ratio of the medians and
    the spread of the ratios of each repeat to its own baseline run."""
    n = result["variants"]
    out = []
    baselines = {"1 job": "rebuild", "2 jobs": "1 job", "dask": "2 jobs"}
    names = {"rebuild": "cadquery rebuild in one process", "1 job": "1 job", "2 jobs": "2 jobs (--jobs 2)"}
    for formats, figures in result["formats"].items():
        seconds = figures["seconds"]
        label = (f"{n} {FAMILY} variants, {formats.upper().replace(',', ' + ')}, check, thumbnail, "
                 f"truth check on {figures['truth_checked']} (worst {figures['worst_deviation_mm']:.4f} mm)")
        for row, baseline in baselines.items():
            if row not in seconds:
                continue
            rates = [n / s for s in seconds[row]]
            base_rates = [n / s for s in seconds[baseline]]
            ratios = [r / b for r, b in zip(rates, base_rates)]  # each repeat against its own baseline
            value, base = spread(rates), spread(base_rates)
            ratio = value["median"] / base["median"]
            out.append({
                "name": f"catalogue {formats}: {'Dask, 2 worker processes' if row == 'dask' else row}",
                "value": value["median"], "spread": [value["min"], value["max"]], "unit": "variants/s",
                "baseline": names[baseline], "baseline_value": base["median"],
                "baseline_spread": [base["min"], base["max"]],
                "ratio": ratio, "ratio_spread": [min(ratios), max(ratios)],
                "bar": f">= {BARS[row]:.2f}x", "meets_bar": ratio >= BARS[row],
                "repeats": result["repeats"], "mesh": f"{label}; bar {BARS[row]:.2f}x"})
    return out


def run():
    return rows(measure())


#: Catalogue sizes of :func:`fixed_and_per_variant`: the bench's, and four times as many.
STEADY_COUNTS = (NUM_VARIANTS, 4 * NUM_VARIANTS)


def fixed_and_per_variant(formats, counts=STEADY_COUNTS, repeats=REPEATS):
    """What a catalogue costs once (imports, the base, the sampled truth check) and per variant:
    the rebuild, one job and two jobs timed at two sizes (interleaved), a line through their
    medians. ``{row: {"fixed": s, "per_variant": s, count: median s}}``; not in ``make bench`` (it
    takes some ten minutes a format), ``python -m scripts.bench_catalogue --steady FORMATS``."""
    seconds = {}
    for _ in range(repeats):
        for n in counts:
            sets = parameter_sets(n)
            for row, timing in (("rebuild", lambda: time_rebuilds(sets, formats)),
                                ("1 job", lambda: time_catalogue(sets, formats, 1)[0]),
                                ("2 jobs", lambda: time_catalogue(sets, formats, 2)[0])):
                seconds.setdefault(row, {}).setdefault(n, []).append(timing())
    small, large = counts
    out = {}
    for row, by_count in seconds.items():
        med = {n: statistics.median(v) for n, v in by_count.items()}
        per_variant = (med[large] - med[small]) / (large - small)
        out[row] = {"fixed": med[small] - small * per_variant, "per_variant": per_variant, **med}
    return out


def steady_markdown(formats, figures, counts=STEADY_COUNTS):
    """The table of :func:`fixed_and_per_variant`: each row against its baseline at each size and
    per variant (the ratio a catalogue of many variants approaches)."""
    baselines = {"1 job": "rebuild", "2 jobs": "1 job"}
    head = " | ".join(f"{n} variants s | ratio" for n in counts)
    lines = [f"| {formats} | fixed s | per variant s | ratio per variant | {head} |",
             "|---|---:|---:|---:|" + "---:|---:|" * len(counts)]
    for row, f in figures.items():
        base = figures.get(baselines.get(row))
        ratio = (lambda key: f"{base[key] / f[key]:.2f}x") if base else (lambda key: "")
        cells = " | ".join(f"{f[n]:.3g} | {ratio(n)}" for n in counts)
        lines.append(f"| {row} | {f['fixed']:.3g} | {f['per_variant']:.3g} | {ratio('per_variant')} | {cells} |")
    return "\n".join(lines)


def markdown(items):
    lines = ["| catalogue | variants per second | baseline | ratio | bar |", "|---|---:|---|---:|---:|"]
    for r in items:
        (lo, hi), (base_lo, base_hi), (ratio_lo, ratio_hi) = r["spread"], r["baseline_spread"], r["ratio_spread"]
        lines.append(f"| {r['name'].removeprefix('catalogue ')} | {r['value']:.3g} ({lo:.3g}-{hi:.3g}) | "
                     f"{r['baseline']} {r['baseline_value']:.3g} ({base_lo:.3g}-{base_hi:.3g}) | "
                     f"{r['ratio']:.2f}x ({ratio_lo:.2f}-{ratio_hi:.2f}) | {r['bar']} |")
    return "\n".join(lines)


if __name__ == "__main__":
    import json
    import sys

    if sys.argv[1:2] == ["--steady"]:
        for formats in sys.argv[2:] or ["stl,glb"]:
            print(steady_markdown(formats, fixed_and_per_variant(formats)), flush=True)
        print(f"medians of {REPEATS} runs, {os.cpu_count()} cores")
        sys.exit(0)
    items = rows(measure(report=lambda formats, figures: print(formats, json.dumps(figures), flush=True)))
    print(markdown(items))
    print(f"medians of {REPEATS} runs (min-max), {NUM_VARIANTS} variants, {os.cpu_count()} cores")
    if len(sys.argv) > 1:
        Path(sys.argv[1]).write_text(json.dumps(items, indent=1))
