"""Named dimensions in the GLB recipe and in web/sar-runtime.js, against the Python engine."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import trimesh

from SARWorkbench import io
from SARWorkbench.core import ResizeError, analyze, resize
from SARWorkbench.io.glb import read_glb
from SARWorkbench.io.runtime import export_runtime

from .test_core_function import family_mesh

ROOT = Path(__file__).resolve().parent.parent

#: (family, sizes, dims) resized by both engines.
CASES = (
    ("chair", [None, None, None], {"seat_height": 500.0}),
    ("chair", [None, None, 1000.0], {"seat_height": 420.0}),
    ("settee", [2300.0, None, None], {"arm_width": 180.0}),
    ("bed", [None, None, None], {"sleeping_height": 560.0}),
)

NODE_SCRIPT = """
import { readFileSync, writeFileSync } from 'node:fs';
const runtime = await import(process.argv[2]);
const jobs = JSON.parse(readFileSync(process.argv[3], 'utf8'));
const out = jobs.map(({ recipe, positions, size, dims }) => {
  try {
    return { positions: Array.from(runtime.resizeDimensions(Float32Array.from(positions), recipe, size, dims)) };
  } catch (error) {
    return { error: `${error.name}: ${error.message}` };
  }
});
writeFileSync(process.argv[4], JSON.stringify(out));
"""


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """Each family written as STL, read back, exported as GLB: (asset, analysis, recipe)."""
    folder = tmp_path_factory.mktemp("dims-glb")
    out = {}
    for name in {c[0] for c in CASES}:
        mesh = family_mesh(name)
        path = folder / f"{name}.stl"
        trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(path)
        asset = io.load(path)
        an = analyze(asset.mesh)
        data, _ = export_runtime(asset, an, up="z")
        tree, _ = read_glb(data)
        out[name] = (asset, an, tree["scenes"][0]["extras"]["sar"])
    return out


def test_the_recipe_carries_the_named_dimensions_and_their_limits(exported):
    _, an, recipe = exported["settee"]
    names = {d["name"] for d in recipe["dimensions"]}
    assert {"seat_height", "arm_width", "back_height"} <= names
    arm = next(d for d in recipe["dimensions"] if d["name"] == "arm_width")
    assert arm["axis"] == "x" and len(arm["ranges"]) == 2
    assert arm["length"] == pytest.approx(an.dimension("arm_width").length)
    assert 0 < arm["min_length"] < arm["length"]
    for a, b, _ in arm["slabs"]:   # its runs lie inside its ranges
        assert any(lo - 1e-9 <= a and b <= hi + 1e-9 for lo, hi in arm["ranges"])


@pytest.mark.slow
def test_node_runtime_resizes_dimensions_as_python_does(exported, tmp_path):
    if not shutil.which("node"):
        if os.environ.get("CI"):
            pytest.fail("node is not installed: CI must run the Node tests")
        pytest.skip("node is not installed")
    jobs, expected = [], []
    for name, size, dims in CASES:
        asset, an, recipe = exported[name]
        positions = asset.mesh.vertices.astype(np.float32)
        jobs.append({"recipe": recipe, "positions": positions.ravel().tolist(), "size": size, "dims": dims})
        expected.append(resize(asset.mesh, an, size, dims=dims).vertices)
    jobs.append({**jobs[0], "dims": {"seat_height": 20.0}})
    jobs.append({**jobs[0], "dims": {"armrest": 20.0}})
    seat, legs = (exported["chair"][1].dimension(n).length for n in ("seat_height", "leg_height"))
    jobs.append({**jobs[0], "dims": {"seat_height": seat + 10.0, "leg_height": legs + 10.0}})
    with pytest.raises(ResizeError, match="overlap"):   # the engine refuses them so too
        resize(exported["chair"][0].mesh, exported["chair"][1], [None] * 3, dims=jobs[-1]["dims"])
    (tmp_path / "jobs.json").write_text(json.dumps(jobs))
    (tmp_path / "run.mjs").write_text(NODE_SCRIPT)
    run = subprocess.run(["node", str(tmp_path / "run.mjs"), (ROOT / "web" / "sar-runtime.js").as_uri(),
                          str(tmp_path / "jobs.json"), str(tmp_path / "out.json")],
                         capture_output=True, encoding="utf-8", timeout=120)
    assert run.returncode == 0, run.stderr
    results = json.loads((tmp_path / "out.json").read_text())
    for (name, size, dims), want, got in zip(CASES, expected, results):
        assert "positions" in got, (name, got)
        got = np.array(got["positions"]).reshape(-1, 3)
        extent = float(np.ptp(want, axis=0).max())
        assert np.abs(got - want).max() <= 2e-7 * extent * 4, (name, dims)   # float32 positions
    assert "must stay above" in results[-3]["error"]
    assert "no dimension" in results[-2]["error"]
    assert "leg_height and seat_height overlap along z" in results[-1]["error"]


RESIZER_SCRIPT = """
import { readFileSync, writeFileSync } from 'node:fs';
const runtime = await import(process.argv[2]);
const jobs = JSON.parse(readFileSync(process.argv[3], 'utf8'));
const out = jobs.map(({ recipe, positions, normals, size, dims }) => {
  const resizer = runtime.createResizer(Float32Array.from(positions), recipe, { normals: Float32Array.from(normals) });
  const step = resizer.resize(size, { dims });
  return { positions: Array.from(step.positions), normals: Array.from(step.normals),
           lo: step.bounds.lo, hi: step.bounds.hi };
});
writeFileSync(process.argv[4], JSON.stringify(out));
"""


def _slopes(an, size, dims, points, step):
    """(n, 3) float: the slope of the engine's per-axis map at each point, by central differences
    of the map itself (core.dimensions' terms, core.resizing's axis maps), and (n, 3) bool: where
    the two one-sided differences agree (no knot within ``step``)."""
    from SARWorkbench.core.dimensions import axis_terms, dimension_changes, displacement
    from SARWorkbench.core.resizing import axis_maps

    changes = dimension_changes(an, dims)
    plain = [None if i in changes else size[i] for i in range(3)]
    maps = list(axis_maps(an, plain, ["min"] * 3))

    def moved(i, x):
        if i in changes:
            delta = None if size[i] is None else size[i] - an.axes[i].extent
            terms = axis_terms(an, i, delta, changes[i])
            return x + (displacement(an, i, terms, "min", lambda source: x) if terms else 0.0)
        return x if maps[i].is_identity else x + maps[i].displacement(x)

    slopes = np.ones(points.shape)
    clean = np.ones(points.shape, dtype=bool)
    for i in range(3):
        x = points[:, i]
        at, up, down = moved(i, x), moved(i, x + step), moved(i, x - step)
        forward, backward = (up - at) / step, (at - down) / step
        slopes[:, i] = 0.5 * (forward + backward)
        clean[:, i] = np.abs(forward - backward) <= 1e-6 * np.abs(forward)
    return slopes, clean


@pytest.mark.slow
def test_node_resizer_moves_positions_and_turns_normals_as_python_does(exported, tmp_path):
    """The slider's path (createResizer) with dimensions: positions as the engine's, normals
    turned by the slope of the engine's own map (n' ~ n / slope per axis, the inverse
    transpose of its Jacobian)."""
    if not shutil.which("node"):
        if os.environ.get("CI"):
            pytest.fail("node is not installed: CI must run the Node tests")
        pytest.skip("node is not installed")
    jobs, checks = [], []
    for name, size, dims in CASES:
        asset, an, recipe = exported[name]
        # unit vectors of every direction: a box's own normals inside a run are across the axis,
        # which no slope turns
        normals = np.random.default_rng(25).normal(size=asset.mesh.vertices.shape)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        jobs.append({"recipe": recipe, "positions": asset.mesh.vertices.astype(np.float32).ravel().tolist(),
                     "normals": normals.astype(np.float32).ravel().tolist(), "size": size, "dims": dims})
        slopes, clean = _slopes(an, size, dims, asset.mesh.vertices, 1e-3)
        checks.append((name, dims, resize(asset.mesh, an, size, dims=dims).vertices, normals, slopes, clean))
    (tmp_path / "jobs.json").write_text(json.dumps(jobs))
    (tmp_path / "run.mjs").write_text(RESIZER_SCRIPT)
    run = subprocess.run(["node", str(tmp_path / "run.mjs"), (ROOT / "web" / "sar-runtime.js").as_uri(),
                          str(tmp_path / "jobs.json"), str(tmp_path / "out.json")],
                         capture_output=True, encoding="utf-8", timeout=120)
    assert run.returncode == 0, run.stderr
    stretched = 0
    for (name, dims, want, normals, slopes, clean), got in zip(checks, json.loads((tmp_path / "out.json").read_text())):
        positions = np.array(got["positions"]).reshape(-1, 3)
        extent = float(np.ptp(want, axis=0).max())
        assert np.abs(positions - want).max() <= 1e-6 * extent, (name, dims)
        np.testing.assert_allclose(got["lo"], want.min(axis=0), atol=1e-6 * extent)
        np.testing.assert_allclose(got["hi"], want.max(axis=0), atol=1e-6 * extent)
        turned = normals / slopes
        turned /= np.linalg.norm(turned, axis=1, keepdims=True)
        rows = clean.all(axis=1)
        assert rows.mean() > 0.5, name
        assert np.abs(np.array(got["normals"]).reshape(-1, 3)[rows] - turned[rows]).max() < 1e-5, (name, dims)
        stretched += int((np.abs(slopes[rows] - 1) > 1e-3).any(axis=1).sum())
    assert stretched > 0, "some vertices lie inside stretched runs (their normals turn)"
