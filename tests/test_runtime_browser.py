"""The configurator page in real headless Chromium (Debian's, driven by playwright-core).

The page is served from web/ with the examples exported into a temporary folder; the driver
(web/tools/browser.mjs) moves the width slider with the mouse and reads the mesh's bounding box
back from the page, which must match the Python engine's resize at the slider's value.
"""

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from SARWorkbench import io
from SARWorkbench.core import analyze, resize
from SARWorkbench.runtime import read_glb, write_glb

ROOT = Path(__file__).resolve().parent.parent
WEB = ROOT / "web"
COUCH = ROOT / "tests" / "data" / "corpus" / "couch2" / "couch2.obj"

pytestmark = pytest.mark.slow


def _need(condition, reason):
    if not condition:
        if os.environ.get("CI"):
            pytest.fail(f"{reason} (make setup installs it; CI must run the browser test)")
        pytest.skip(reason)


@pytest.fixture(scope="module")
def browser_run(tmp_path_factory):
    from scripts import web

    _need(shutil.which("node"), "node is not installed")
    _need((WEB / "node_modules" / "playwright-core").is_dir(), "playwright-core is not installed (make setup)")
    _need((WEB / "node_modules" / "three").is_dir(), "three is not installed (make setup)")
    _need(Path("/usr/bin/chromium").exists(), "Debian's chromium is not installed (make setup)")
    folder = tmp_path_factory.mktemp("web")
    examples = folder / "examples"
    web.build_examples(examples, models=("couch2",))
    # the same couch as a GLB without the sar extras, and one whose recipe is broken
    tree, binary = read_glb((examples / "couch2.glb").read_bytes())
    del tree["scenes"][0]["extras"]
    (examples / "plain.glb").write_bytes(write_glb(tree, binary))
    tree["scenes"][0]["extras"] = {"sar": {"version": 1, "up": "y", "axes": {"x": {"lo": 0}}}}
    (examples / "malformed.glb").write_bytes(write_glb(tree, binary))
    server, url = web.serve(examples=examples)
    config = {"url": url, "screenshot": str(folder / "sar.png"), "slabs_screenshot": str(folder / "slabs.png"),
              "naive_screenshot": str(folder / "naive.png"),
              "plain": "examples/plain.glb", "malformed": "examples/malformed.glb", "drop": "examples/couch2.glb"}
    try:
        run = subprocess.run(["node", str(WEB / "tools" / "browser.mjs"), json.dumps(config)],
                             capture_output=True, encoding="utf-8", timeout=150, cwd=ROOT)
    finally:
        server.shutdown()
    assert run.stdout, f"the browser driver printed nothing: {run.stderr[-2000:]}"
    result = json.loads(run.stdout)
    assert not result.get("failure"), result["failure"]
    assert run.returncode == 0, run.stderr[-2000:]
    result["folder"] = folder
    result["recipe"] = read_glb((examples / "couch2.glb").read_bytes())[0]["scenes"][0]["extras"]["sar"]
    return result


@pytest.fixture(scope="module")
def couch():
    asset = io.load(COUCH)
    return asset, analyze(asset.mesh)


def test_page_loads_the_example_with_its_recipe(browser_run, couch):
    start = browser_run["start"]
    assert start["state"]["hasRecipe"] and start["state"]["mode"] == "sar"
    assert start["notice"] is None and start["error"] is None
    assert start["state"]["up"] == "y"
    _, an = couch
    np.testing.assert_allclose(start["bbox"]["size"], an.extents, rtol=1e-6)
    # the sliders stop strictly above each axis' minimum (width x, height y, depth z)
    sliders = start["state"]["sliders"]
    for name, axis in (("width", 0), ("height", 1), ("depth", 2)):
        assert sliders[name]["axis"] == axis
        assert sliders[name]["min"] > an.axes[axis].min_extent
    page_errors = [m for m in browser_run["messages"] if m.startswith(("pageerror", "error"))]
    assert not page_errors, page_errors


def test_width_slider_resizes_as_the_engine_does(browser_run, couch):
    asset, an = couch
    moved = browser_run["moved"]
    width = moved["state"]["sliders"]["width"]["value"]
    assert moved["error"] is None
    assert width > 1.3 * an.axes[0].extent, "the click moved the slider well past the file's width"
    expected = resize(asset.mesh, an, (width, None, None), anchor="center")
    lo, hi = expected.bounds
    tol = 1e-5 * float(an.extents.max())
    np.testing.assert_allclose(moved["bbox"]["min"], lo, atol=tol)
    np.testing.assert_allclose(moved["bbox"]["max"], hi, atol=tol)
    # naive scaling reaches the same box; back to structure-aware gives the same shape again
    np.testing.assert_allclose(browser_run["naive"]["bbox"]["size"], hi - lo, atol=tol)
    np.testing.assert_allclose(browser_run["back"]["bbox"]["min"], lo, atol=tol)


def test_screenshot_shows_the_model(browser_run):
    from PIL import Image

    sar = np.asarray(Image.open(browser_run["folder"] / "sar.png").convert("RGB")).astype(int)
    slabs = np.asarray(Image.open(browser_run["folder"] / "slabs.png").convert("RGB")).astype(int)
    naive = np.asarray(Image.open(browser_run["folder"] / "naive.png").convert("RGB")).astype(int)
    assert sar.shape == (800, 1280, 3)
    background = np.array([0xEE, 0xF0, 0xF3])
    view = sar[:, 360:]  # right of the panel
    differs = np.abs(view - background).sum(axis=2) > 40
    assert differs.mean() > 0.03, f"only {differs.mean():.1%} of the view differs from the background"
    assert len(np.unique(view.reshape(-1, 3), axis=0)) > 500, "a rendered, textured model has many colours"
    # the slab boxes (x red, y green, z blue) tint the picture where they are drawn
    runs = sum(len(axis["slabs"]) for axis in browser_run["recipe"]["axes"].values())
    assert browser_run["slabs"] == runs, "one box per run of the couch that takes a growth"
    assert browser_run["widthSlabs"] == len(browser_run["recipe"]["axes"]["x"]["slabs"]), "so many along the width"
    tinted = np.abs(slabs - sar).sum(axis=2) > 30
    assert tinted[:, 360:].mean() > 0.02, "the slab boxes are drawn"
    assert np.abs(sar - naive).sum(axis=2).astype(bool).mean() > 0.01, "naive scaling looks different"


def test_glb_without_extras_is_scaled_naively_with_a_notice(browser_run, couch):
    plain = browser_run["plain"]
    assert plain["notice"] and "no SAR recipe" in plain["notice"] and "naive scaling" in plain["notice"]
    assert plain["sarDisabled"] and plain["state"]["mode"] == "naive" and not plain["state"]["hasRecipe"]
    width = plain["state"]["sliders"]["width"]["value"]
    assert plain["bbox"]["size"][0] == pytest.approx(width, rel=1e-5)


def test_malformed_recipe_gives_a_clear_error(browser_run):
    malformed = browser_run["malformed"]
    assert malformed["notice"] and "malformed" in malformed["notice"]
    assert "axes.x.hi must be a finite number" in malformed["notice"]
    assert malformed["state"]["mode"] == "naive"


def test_dropped_glb_is_loaded(browser_run):
    assert browser_run["drop"]["state"]["name"] == "couch2.glb"
    assert browser_run["drop"]["state"]["hasRecipe"]
