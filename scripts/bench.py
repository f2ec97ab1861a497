"""`make bench`: every speed figure docs/benchmarks.md quotes, as ratios against plain numpy work.

Runs the engine's own benchmarks here, then each feature's ``run()`` (FreeCAD Width edit,
catalogue variants per second, the web run time's slider step) when that part is installed.
Writes out/evaluation/bench.json and prints a table.
"""

import importlib
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
FEATURE_BENCHMARKS = ("scripts.bench_freecad", "scripts.bench_catalogue", "scripts.bench_runtime")


def best_time(function, repeat=15):
    """Best wall time of several runs, in seconds (after one warm-up)."""
    function()
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def million_triangle_bench():
    """A parametric bench (rounded seat, four legs) subdivided to about a million triangles."""
    import trimesh

    sys.path.insert(0, str(ROOT))
    from tests.shapes import bench
    from SARWorkbench.core import Mesh

    base = bench(1200.0, 400.0, 450.0)
    vertices, faces = np.asarray(base.vertices), np.asarray(base.faces)
    while len(faces) < 900_000:
        vertices, faces = trimesh.remesh.subdivide(vertices, faces)
    return Mesh(vertices, faces)


def plain_face_normals(vertices, faces):
    """The baseline: face normals as anyone would write them with numpy."""
    normals = np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]],
                       vertices[faces[:, 2]] - vertices[faces[:, 0]])
    return normals / np.linalg.norm(normals, axis=1, keepdims=True)


def interleaved(functions, rounds=5):
    """Wall times of several functions measured in turns (one warm-up each, then ``rounds``
    rounds of each in turn, so a load on the machine falls on all alike), in seconds.

    Returns
    -------
    dict name -> sorted list of ``rounds`` times
    """
    for function in functions.values():
        function()
    times = {name: [] for name in functions}
    for _ in range(rounds):
        for name, function in functions.items():
            start = time.perf_counter()
            function()
            times[name].append(time.perf_counter() - start)
    return {name: sorted(t) for name, t in times.items()}


def _row(name, times, baseline_name, baseline_times, target, label):
    """A result row: medians in ms with min-max, the ratio of the medians."""
    med, base = float(np.median(times)), float(np.median(baseline_times))
    return {"name": name, "value": med * 1e3, "unit": "ms",
            "spread": [times[0] * 1e3, times[-1] * 1e3],
            "baseline": baseline_name, "baseline_value": base * 1e3,
            "baseline_spread": [baseline_times[0] * 1e3, baseline_times[-1] * 1e3],
            "ratio": med / base, "target_ratio": target, "mesh": label}


def engine_benchmarks(rounds=5):
    from SARWorkbench.core import analyze, face_normals, resize

    mesh = million_triangle_bench()
    vertices, faces = np.array(mesh.vertices), np.array(mesh.faces)
    scale = np.array([1.25, 1.1, 1.2])
    widen = np.array([1.25, 1.0, 1.0])
    an = analyze(mesh)
    size3 = tuple(an.extents * scale)
    width = (an.extents[0] * scale[0], None, None)

    def first_resize():  # a fresh analysis' first resize builds its cached stretch columns
        fresh = analyze(mesh)
        start = time.perf_counter()
        resize(mesh, fresh, size3)
        cold.append(time.perf_counter() - start)

    cold = []
    times = interleaved({
        "normals, np.cross": lambda: plain_face_normals(vertices, faces),
        "normals, ours": lambda: face_normals(vertices, faces),
        "analysis": lambda: analyze(mesh),
        "scale": lambda: vertices * scale,
        "widen": lambda: vertices * widen,
        "resize3": lambda: resize(mesh, an, size3),
        "resize1": lambda: resize(mesh, an, width),
    }, rounds)
    for _ in range(rounds):
        first_resize()
    label = f"{mesh.num_faces:,} triangles, {mesh.num_vertices:,} vertices"
    return [
        _row("resize, all three axes (warm)", times["resize3"], "vertices * scale", times["scale"], 1.0, label),
        _row("resize, all three axes (cold: first after an analysis)", sorted(cold), "vertices * scale",
             times["scale"], None, label),
        _row("resize, width only (warm)", times["resize1"], "vertices * (s, 1, 1)", times["widen"], 1.0, label),
        _row("analysis, all three axes", times["analysis"], "face normals, np.cross",
             times["normals, np.cross"], 2.5, label),
        _row("analysis, all three axes", times["analysis"], "face normals, ours (core.face_normals)",
             times["normals, ours"], 1.5, label),
    ]


def main(argv=None):
    results = engine_benchmarks()
    for name in FEATURE_BENCHMARKS:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as error:
            if error.name == name:
                print(f"(skipped {name}: not installed in this checkout)", file=sys.stderr)
                continue
            raise
        results.extend(module.run())
    machine = {"date": time.strftime("%Y-%m-%d"), "python": platform.python_version(),
               "numpy": np.__version__, "cpu": platform.processor() or platform.machine(),
               "cores": __import__("os").cpu_count(), "system": platform.platform()}
    out = ROOT / "out" / "evaluation"
    out.mkdir(parents=True, exist_ok=True)
    (out / "bench.json").write_text(json.dumps({"machine": machine, "results": results}, indent=1))
    print(markdown(results, machine))
    return 0


def markdown(results, machine):
    lines = [f"Measured {machine['date']} on {machine['cores']} cores ({machine['system']}), "
             f"Python {machine['python']}, numpy {machine['numpy']}.", "",
             "Times are medians of interleaved runs (min-max in brackets); ratios of the medians.", "",
             "| what | time | baseline | ratio | target | on |", "|---|---:|---|---:|---:|---|"]
    for r in results:
        base = f"{r['baseline']} {r['baseline_value']:.3g} {r['unit']}" if r.get("baseline") else ""
        if r.get("baseline_spread"):
            base += f" ({r['baseline_spread'][0]:.3g}-{r['baseline_spread'][1]:.3g})"
        ratio = f"{r['ratio']:.2f}x" if r.get("ratio") is not None else ""
        target = (f"<= {r['target_ratio']:g}x" if r.get("target_ratio") else
                  f"<= {r['target_value']:g} {r['unit']}" if r.get("target_value") else "")
        value = f"{r['value']:.3g} {r['unit']}"
        if r.get("spread"):
            value += f" ({r['spread'][0]:.3g}-{r['spread'][1]:.3g})"
        lines.append(f"| {r['name']} | {value} | {base} | {ratio} | {target} | "
                     f"{r.get('mesh', '')} |")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
