"""The run time's speed: the page's time to ready, one slider step on a 100 000-vertex mesh.

Time to ready: the configurator page with its default example is opened five times, each in a
fresh headless Chromium, and its own marks give the time from navigation to each stage (modules
evaluated, examples index read, GLB fetched, parsed, set up and drawn: ready).

The slider step: a textured, filleted box subdivided past 100 000 vertices is exported with ``sar
export-runtime``, loaded in the configurator page (web/index.html) in Debian's Chromium, and
``sarApp.benchmark`` times, per step (the median, and the best, of 7 rounds of 100 steps;
the machine may be shared, so the best round is the one least disturbed):

- the resize itself (positions for a new width, into the mesh's array), against copying the
  position arrays (``Float32Array.set``), the least any step must do;
- the whole step the page does: positions, UVs and bounding volumes of every part;
- the one-shot ``resizePositions`` (slab lookup every time) and naive scaling, for comparison.

``run()`` returns the rows ``make bench`` prints (scripts/bench.py); ``python -m
scripts.bench_runtime`` prints them alone.
"""

import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
TARGET_MS = 2.0
#: Time to ready of the page with its built-in example (the issue's bar on this machine).
READY_TARGET_MS = 2000.0


def bench_model(folder, min_vertices=100_000):
    """Write the benchmark model as a run-time GLB; returns (path, number of vertices)."""
    import trimesh
    from PIL import Image

    sys.path.insert(0, str(ROOT))
    from tests.shapes import rounded_box
    from SARWorkbench import io
    from SARWorkbench.core import analyze
    from SARWorkbench.io.runtime import export_runtime

    box = rounded_box(800.0, 400.0, 600.0, 30.0, 0.025)
    vertices, faces = np.asarray(box.vertices), np.asarray(box.faces)
    while len(vertices) < min_vertices:
        vertices, faces = trimesh.remesh.subdivide(vertices, faces)
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    dominant = np.argmax(np.abs(mesh.vertex_normals), axis=1)[:, None]
    uv = np.where(dominant == 0, vertices[:, [1, 2]], np.where(dominant == 1, vertices[:, [0, 2]], vertices[:, [0, 1]]))
    checker = (np.indices((64, 64)).sum(axis=0) // 8 % 2 * 155 + 100).astype(np.uint8)
    material = trimesh.visual.material.SimpleMaterial(image=Image.fromarray(checker).convert("RGB"))
    mesh.visual = trimesh.visual.TextureVisuals(uv=uv / 250.0 + 0.5, material=material)
    source = Path(folder) / "bench-source.glb"
    source.write_bytes(trimesh.Scene({"bench": mesh}).export(file_type="glb"))
    asset = io.load(source)
    data, _ = export_runtime(asset, analyze(asset.mesh), up="z")
    path = Path(folder) / "bench.glb"
    path.write_bytes(data)
    return path, asset.mesh.num_vertices


def measure(steps=100, rounds=7):
    """The page's own figures (milliseconds per step), as a dict."""
    from scripts import web

    if not shutil.which("node") or not (ROOT / "web" / "node_modules" / "playwright-core").is_dir():
        raise RuntimeError("node and web/node_modules (make setup) are needed for the run-time benchmark")
    with tempfile.TemporaryDirectory(prefix="sar-bench-") as folder:
        path, _ = bench_model(folder)
        server, url = web.serve(examples=folder)
        try:
            config = {"url": url, "model": f"examples/{path.name}", "steps": steps, "rounds": rounds}
            run = subprocess.run(["node", str(ROOT / "web" / "tools" / "bench.mjs"), json.dumps(config)],
                                 capture_output=True, encoding="utf-8", timeout=600, cwd=ROOT)
        finally:
            server.shutdown()
    result = json.loads(run.stdout) if run.stdout else {"failure": run.stderr[-2000:]}
    if result.get("failure"):
        raise RuntimeError(f"the browser benchmark failed: {result['failure']}")
    return result


def measure_ready(runs=5):
    """Time to ready of the page with its default example, each run in a fresh Chromium:
    the medians of the page's marks (ms since navigation start), as a dict."""
    from scripts import web

    if not shutil.which("node") or not (ROOT / "web" / "node_modules" / "playwright-core").is_dir():
        raise RuntimeError("node and web/node_modules (make setup) are needed for the run-time benchmark")
    with tempfile.TemporaryDirectory(prefix="sar-ready-") as folder:
        web.build_examples(folder, models=web.EXAMPLES[:1])
        server, url = web.serve(examples=folder)
        try:
            run = subprocess.run(["node", str(ROOT / "web" / "tools" / "ready.mjs"), json.dumps({"url": url, "runs": runs})],
                                 capture_output=True, encoding="utf-8", timeout=600, cwd=ROOT)
        finally:
            server.shutdown()
    result = json.loads(run.stdout) if run.stdout else {"failure": run.stderr[-2000:]}
    if result.get("failure"):
        raise RuntimeError(f"the time-to-ready benchmark failed: {result['failure']}")
    return result


def run():
    """Rows for `make bench`: name, value, unit, baseline, ratio (against copying the positions)."""
    ready = measure_ready()
    r = measure()
    label = f"{r['vertices']:,} vertices, headless Chromium"
    copy = r["copy_ms"]

    def row(name, key, **extra):
        value = r[f"{key}_ms"]
        return dict({"name": name, "value": value, "unit": "ms", "best": r[f"{key}_best_ms"],
                     "baseline": "copy of the positions", "baseline_value": copy, "ratio": value / copy,
                     "mesh": label}, **extra)

    stages = ready["medians"]
    model = ready["runs"][0]["model"]
    return [
        {"name": "configurator: time to ready (navigation to the first frame, sliders live)", "value": stages["ready"],
         "unit": "ms", "target_value": READY_TARGET_MS, "runs": ready["runs"],
         "mesh": f"{model}, headless Chromium, median of {len(ready['runs'])} fresh starts; modules "
                 f"{stages['module']:.0f} ms, examples index {stages['index']:.0f} ms, GLB fetched "
                 f"{stages['fetched']:.0f} ms, parsed {stages['parsed']:.0f} ms, drawn {stages['setup']:.0f} ms"},
        row("run time: slider step (positions)", "step", target_value=TARGET_MS),
        row("run time: slider step in the page (positions, UVs, bounds)", "full_step", target_value=TARGET_MS),
        row("run time: one-shot resizePositions", "one_shot"),
        row("run time: naive scaling step in the page", "naive_full_step"),
    ]


if __name__ == "__main__":
    for item in run():
        if "ratio" not in item:
            print(f"{item['name']}: {item['value']:.0f} ms; {item['mesh']}")
            continue
        print(f"{item['name']}: {item['value']:.3f} ms (best {item['best']:.3f}), {item['ratio']:.2f}x the "
              f"copy ({item['baseline_value']:.3f} ms); {item['mesh']}")
