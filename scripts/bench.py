"""`make bench`: every speed figure the README quotes, as ratios against plain numpy work.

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


def engine_benchmarks():
    from SARWorkbench.core import analyze, resize

    mesh = million_triangle_bench()
    vertices, faces = np.array(mesh.vertices), np.array(mesh.faces)
    scale = np.array([1.25, 1.1, 1.2])
    t_scale = best_time(lambda: vertices * scale)
    t_normals = best_time(lambda: plain_face_normals(vertices, faces), repeat=5)
    t_analyze = best_time(lambda: analyze(mesh), repeat=5)
    an = analyze(mesh)
    size3 = tuple(an.extents * scale)
    width = (an.extents[0] * scale[0], None, None)
    an.stretch_coordinates()
    t_resize3 = best_time(lambda: resize(mesh, an, size3))
    t_resize1 = best_time(lambda: resize(mesh, an, width))
    label = f"{mesh.num_faces:,} triangles, {mesh.num_vertices:,} vertices"
    return [
        {"name": "resize, all three axes", "value": t_resize3 * 1e3, "unit": "ms",
         "baseline": "vertices * scale", "baseline_value": t_scale * 1e3,
         "ratio": t_resize3 / t_scale, "target_ratio": 1.0, "mesh": label},
        {"name": "resize, width only", "value": t_resize1 * 1e3, "unit": "ms",
         "baseline": "vertices * scale", "baseline_value": t_scale * 1e3,
         "ratio": t_resize1 / t_scale, "target_ratio": 1.0, "mesh": label},
        {"name": "analysis, all three axes", "value": t_analyze * 1e3, "unit": "ms",
         "baseline": "face normals with numpy", "baseline_value": t_normals * 1e3,
         "ratio": t_analyze / t_normals, "target_ratio": 2.5, "mesh": label},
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
             "| what | time | baseline | ratio | target | on |", "|---|---:|---|---:|---:|---|"]
    for r in results:
        base = f"{r['baseline']} {r['baseline_value']:.3g} {r['unit']}" if r.get("baseline") else ""
        ratio = f"{r['ratio']:.2f}x" if r.get("ratio") is not None else ""
        target = (f"<= {r['target_ratio']:g}x" if r.get("target_ratio") else
                  f"<= {r['target_value']:g} {r['unit']}" if r.get("target_value") else "")
        lines.append(f"| {r['name']} | {r['value']:.3g} {r['unit']} | {base} | {ratio} | {target} | "
                     f"{r.get('mesh', '')} |")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
