"""The configurator page's named-dimension sliders in real headless Chromium.

The couch's example is served from web/ (exported into a temporary folder); the driver
(web/tools/dimensions.mjs) moves its seat-height slider with the mouse, reads the resized
positions back from the page, which must be the Python engine's ``resize(dims=...)`` at the
slider's value, and takes screenshots before, after and by naive scaling.
"""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from SARWorkbench import io
from SARWorkbench.core import analyze, resize
from SARWorkbench.core.dimensions import dimension_limits

from .test_runtime_browser import BACKGROUND, COUCH, WEB, need_browser, picture

ROOT = Path(__file__).resolve().parent.parent

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def couch():
    asset = io.load(COUCH)
    return asset, analyze(asset.mesh, groups=asset.part_masks(), up="y")


@pytest.fixture(scope="module")
def dims_run(tmp_path_factory):
    from scripts import web

    need_browser()
    folder = tmp_path_factory.mktemp("web-dims")
    examples = folder / "examples"
    web.build_examples(examples, models=("couch2",))
    server, url = web.serve(examples=examples)
    config = {"url": url, "model": "examples/couch2.glb", "dimension": "seat_height", "fraction": 0.36,
              "before": str(folder / "before.png"), "after": str(folder / "after.png"),
              "naive": str(folder / "naive.png")}
    try:
        run = subprocess.run(["node", str(WEB / "tools" / "dimensions.mjs"), json.dumps(config)],
                             capture_output=True, encoding="utf-8", timeout=240, cwd=ROOT)
    finally:
        server.shutdown()
    assert run.stdout, f"the browser driver printed nothing: {run.stderr[-2000:]}"
    result = json.loads(run.stdout)
    assert not result.get("failure"), result["failure"]
    result["folder"] = folder
    return result


def test_a_slider_per_dimension_bounded_by_its_limits_in_the_models_unit(dims_run, couch):
    _, an = couch
    state = dims_run["start"]["state"]
    shown = {d["name"]: d for d in state["dimensions"]}
    assert "seat_height" in shown and "arm_height" in shown
    for name, slider in shown.items():
        low, high = dimension_limits(an, an.dimension(name))
        assert slider["length"] == pytest.approx(an.dimension(name).length)
        assert low < slider["min"] < slider["length"], name       # strictly inside: a limit is refused
        assert slider["length"] < slider["max"] < high, name
        assert slider["text"].endswith(" cm") and all(r.endswith(" cm") for r in slider["range"])
    assert shown["seat_height"]["label"] == "Seat height"
    assert state["dims"] == {} and not [m for m in dims_run["messages"] if m.startswith(("pageerror", "error"))]


def test_moving_the_seat_height_resizes_as_the_engine_does(dims_run, couch):
    asset, an = couch
    moved = dims_run["moved"]
    seat = moved["state"]["dims"]["seat_height"]
    assert moved["state"]["error"] is None and not moved["error"]
    assert seat > 1.15 * an.dimension("seat_height").length, "the click moved the slider well past the seat's height"
    expected = resize(asset.mesh, an, (None, None, None), dims={"seat_height": seat})
    tol = 1e-5 * float(an.extents.max())
    lo, hi = expected.bounds
    np.testing.assert_allclose(moved["bbox"]["min"], lo, atol=tol)
    np.testing.assert_allclose(moved["bbox"]["max"], hi, atol=tol)
    # every coordinate where the engine puts it (the page's meshes in their own order: sorted)
    got = np.concatenate([np.reshape(p, (-1, 3)) for p in moved["positions"]])
    assert len(got) == asset.mesh.num_vertices
    for i in range(3):
        np.testing.assert_allclose(np.sort(got[:, i]), np.sort(expected.vertices[:, i]), atol=tol)
    # the height grows by the seat's change alone; the page says the size made
    change = seat - an.dimension("seat_height").length
    assert moved["bbox"]["size"][1] == pytest.approx(an.extents[1] + change, abs=tol)
    assert moved["state"]["made"][1] == pytest.approx(an.extents[1] + change, abs=tol)
    assert moved["state"]["sliders"]["height"]["text"] == f"{float(f'{an.extents[1] + change:.4g}'):g} cm"
    # the height slider, which the user did not move, follows the size the seat makes
    assert moved["state"]["sliders"]["height"]["value"] == pytest.approx(an.extents[1] + change, abs=tol)
    assert moved["state"]["activeDimension"] == "seat_height" and moved["state"]["dimensionBands"] == 1
    # the arms ride up with the seat: their height, not set, shows the shape's
    arm = next(d for d in moved["state"]["dimensions"] if d["name"] == "arm_height")
    assert arm["value"] == pytest.approx(an.dimension("arm_height").length + change, abs=tol)
    assert moved["state"]["dims"] == {"seat_height": seat}
    # naive scaling makes the same overall size; reset brings the file's shape back
    np.testing.assert_allclose(dims_run["naive"]["bbox"]["size"], hi - lo, atol=tol)
    np.testing.assert_allclose(dims_run["reset"]["bbox"]["size"], an.extents, atol=tol)
    assert dims_run["reset"]["state"]["dims"] == {}


def test_screenshots_show_the_seat_height_being_changed(dims_run):
    before, after, naive = (picture(dims_run["folder"] / f"{n}.png") for n in ("before", "after", "naive"))
    view = (slice(None), slice(360, None))   # right of the panel
    for shot in (before, after, naive):
        assert (np.abs(shot[view] - BACKGROUND).sum(axis=2) > 40).mean() > 0.03
    # the seat's band is drawn (orange) only while its slider is moved
    orange = np.array([0xF0, 0x8C, 0x2E])
    band = lambda shot: (np.abs(shot[view] - orange).sum(axis=2) < 60).sum()  # noqa: E731
    assert band(after) > 20 * max(band(before), 1)
    assert np.abs(after[view] - before[view]).sum(axis=2).astype(bool).mean() > 0.02
