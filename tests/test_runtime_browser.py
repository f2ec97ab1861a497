"""The configurator page in real headless Chromium (Debian's, driven by playwright-core).

The page is served from web/ with the examples exported into a temporary folder; the driver
(web/tools/browser.mjs) moves the width slider with the mouse and reads the mesh's bounding box
back from the page, which must match the Python engine's resize at the slider's value. It
downloads the size made, checks the framing at desktop and phone width, a GLB without a
recipe, a malformed one, a Z-up model without a material and a dropped file.
"""

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import trimesh

from SARWorkbench import io
from SARWorkbench.core import analyze, resize
from SARWorkbench.io.glb import read_glb, write_glb
from SARWorkbench.io.runtime import export_runtime

from . import shapes

ROOT = Path(__file__).resolve().parent.parent
WEB = ROOT / "web"
COUCH = ROOT / "tests" / "data" / "corpus" / "couch2" / "couch2.obj"
BACKGROUND = np.array([0xEE, 0xF0, 0xF3])

pytestmark = pytest.mark.slow


def _need(condition, reason):
    if not condition:
        if os.environ.get("CI"):
            pytest.fail(f"{reason} (make setup installs it; CI must run the browser test)")
        pytest.skip(reason)


def zup_model(folder):
    """A Z-up GLB without any material, as `sar export-runtime` writes one of an STL: a box
    100 wide, 50 deep and 30 high with a knob on its front."""
    mesh = shapes.box_with_knob()
    stl = folder / "knob.stl"
    trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(stl)
    asset = io.load(stl)
    data, _ = export_runtime(asset, analyze(asset.mesh, groups=asset.part_masks()), up="z")
    (folder / "zup.glb").write_bytes(data)
    return asset.mesh.extents


def need_browser():
    """Skip (fail in CI) unless node, playwright-core, three and Debian's Chromium are there."""
    _need(shutil.which("node"), "node is not installed")
    _need((WEB / "node_modules" / "playwright-core").is_dir(), "playwright-core is not installed (make setup)")
    _need((WEB / "node_modules" / "three").is_dir(), "three is not installed (make setup)")
    _need(Path("/usr/bin/chromium").exists(), "Debian's chromium is not installed (make setup)")


@pytest.fixture(scope="module")
def browser_run(tmp_path_factory):
    from scripts import web

    need_browser()
    folder = tmp_path_factory.mktemp("web")
    examples = folder / "examples"
    web.build_examples(examples, models=("couch2",))
    # the same couch as a GLB without the sar extras, and one whose recipe is broken
    tree, binary = read_glb((examples / "couch2.glb").read_bytes())
    del tree["scenes"][0]["extras"]
    (examples / "plain.glb").write_bytes(write_glb(tree, binary))
    tree["scenes"][0]["extras"] = {"sar": {"version": 1, "up": "y", "axes": {"x": {"lo": 0}}}}
    (examples / "malformed.glb").write_bytes(write_glb(tree, binary))
    zup_extents = zup_model(examples)
    server, url = web.serve(examples=examples)
    config = {"url": url, "screenshot": str(folder / "sar.png"), "slabs_screenshot": str(folder / "slabs.png"),
              "naive_screenshot": str(folder / "naive.png"), "download": str(folder / "download.glb"),
              "plain": "examples/plain.glb", "malformed": "examples/malformed.glb",
              "zup": "examples/zup.glb", "zup_screenshot": str(folder / "zup.png"),
              "drop": "examples/couch2.glb", "drop_name": "my couch.glb",
              "phone": {"width": 390, "height": 844, "screenshot": str(folder / "phone.png"),
                        "open_screenshot": str(folder / "phone-open.png")}}
    try:
        run = subprocess.run(["node", str(WEB / "tools" / "browser.mjs"), json.dumps(config)],
                             capture_output=True, encoding="utf-8", timeout=240, cwd=ROOT)
    finally:
        server.shutdown()
    assert run.stdout, f"the browser driver printed nothing: {run.stderr[-2000:]}"
    result = json.loads(run.stdout)
    assert not result.get("failure"), result["failure"]
    assert run.returncode == 0, run.stderr[-2000:]
    result["folder"] = folder
    result["zup_extents"] = zup_extents
    result["recipe"] = read_glb((examples / "couch2.glb").read_bytes())[0]["scenes"][0]["extras"]["sar"]
    return result


@pytest.fixture(scope="module")
def couch():
    asset = io.load(COUCH)
    return asset, analyze(asset.mesh, groups=asset.part_masks(), up="y")


def picture(path):
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def test_page_loads_the_example_with_its_recipe_and_units(browser_run, couch):
    start = browser_run["start"]
    state = start["state"]
    assert state["hasRecipe"] and state["mode"] == "sar"
    assert start["notice"] is None and start["error"] is None
    assert state["up"] == "y"
    _, an = couch
    np.testing.assert_allclose(start["bbox"]["size"], an.extents, rtol=1e-6)
    # the corpus is in centimetres: the recipe says so and the page shows it everywhere
    assert browser_run["recipe"]["unit"] == "cm"
    assert state["unit"] == "cm" and state["unitStated"] and start["units"].startswith("Sizes in cm")
    assert state["sliders"]["width"]["text"] == f"{float(f'{an.extents[0]:.4g}'):g} cm"
    assert all(r.endswith(" cm") for s in state["sliders"].values() for r in s["range"] if r)
    # the summary a shop shows: the model's name, its size in width x depth x height
    sizes = " × ".join(f"{float(f'{an.extents[i]:.4g}'):g}" for i in (0, 2, 1))
    assert state["summary"] == {"name": "Couch", "size": f"{sizes} cm", "canDownload": True}
    assert state["menu"]["text"] == "Couch"
    # the sliders stop strictly above each axis' minimum (width x, height y, depth z)
    sliders = state["sliders"]
    for name, axis in (("width", 0), ("height", 1), ("depth", 2)):
        assert sliders[name]["axis"] == axis
        assert sliders[name]["min"] > an.axes[axis].min_extent
    assert start["framing"]["inside"], start["framing"]
    page_errors = [m for m in browser_run["messages"] if m.startswith(("pageerror", "error"))]
    assert not page_errors, page_errors
    for stage in ("module", "index", "fetched", "parsed", "setup", "ready"):
        assert stage in start["timings"]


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


def test_the_model_stays_framed_without_jumping_on_every_step(browser_run):
    start, moved = browser_run["start"]["framing"], browser_run["moved"]["framing"]
    nudged, widest = browser_run["nudged"], browser_run["widest"]["framing"]
    for f in (moved, nudged, widest, browser_run["back_to_moved"]["framing"]):
        assert f["inside"], f  # the whole model on screen, beside the panel
    # the first large step refits; a small one after it moves no camera
    assert moved["refits"] == start["refits"] + 1 and moved["distance"] > start["distance"]
    assert nudged["refits"] == moved["refits"] and nudged["distance"] == moved["distance"]
    # three times the width needs the camera further back still
    assert widest["refits"] == nudged["refits"] + 1 and widest["distance"] > nudged["distance"]
    assert browser_run["widest"]["state"]["size"][0] > 2.5 * browser_run["start"]["state"]["extents"][0]


def test_download_writes_this_size_as_a_glb_others_read(browser_run, couch):
    asset, an = couch
    download = browser_run["download"]
    width = download["state"]["sliders"]["width"]["value"]
    assert download["name"] == f"couch2-{float(f'{width:.4g}'):g}x{float(f'{an.extents[2]:.4g}'):g}x" \
                               f"{float(f'{an.extents[1]:.4g}'):g}cm.glb"
    assert download["validator"] == {"errors": 0, "warnings": 0, "messages": []}
    path = browser_run["folder"] / "download.glb"
    tree, _ = read_glb(path.read_bytes())
    extras = tree["scenes"][0]["extras"]
    assert "sar" not in extras, "the recipe describes the file's own size: not in the download"
    assert extras["sarResized"]["size"]["width"] == pytest.approx(width)
    assert extras["sarResized"]["unit"] == "cm" and extras["sarResized"]["mode"] == "sar"
    assert not [n for m in tree["meshes"] for p in m["primitives"] for n in p["attributes"] if n.startswith("_SAR_")]
    # trimesh reads it: the resized couch, where the engine puts it, with its texture
    scene = trimesh.load(path)
    expected = resize(asset.mesh, an, (width, None, None), anchor="center")
    tol = 1e-5 * float(an.extents.max())
    np.testing.assert_allclose(scene.bounds, expected.bounds, atol=tol)
    vertices = np.concatenate([g.vertices for g in scene.dump()])
    assert len(vertices) == asset.mesh.num_vertices
    assert any(getattr(g.visual, "material", None) is not None and g.visual.material.baseColorTexture is not None
               for g in scene.geometry.values())


def test_screenshot_shows_the_model(browser_run):
    sar, slabs, naive = (picture(browser_run["folder"] / f"{n}.png") for n in ("sar", "slabs", "naive"))
    assert sar.shape == (800, 1280, 3)
    view = sar[:, 360:]  # right of the panel
    differs = np.abs(view - BACKGROUND).sum(axis=2) > 40
    assert differs.mean() > 0.03, f"only {differs.mean():.1%} of the view differs from the background"
    # flat shading gives a few dozen colours; the couch's dark fabric texture some hundreds
    assert len(np.unique(view.reshape(-1, 3), axis=0)) > 250, "a rendered, textured model has many colours"
    # the slab boxes (x red, y green, z blue) tint the picture where they are drawn
    runs = sum(len(axis["slabs"]) for axis in browser_run["recipe"]["axes"].values())
    assert browser_run["slabs"] == runs, "one box per run of the couch that takes a growth"
    assert browser_run["widthSlabs"] == len(browser_run["recipe"]["axes"]["x"]["slabs"]), "so many along the width"
    tinted = np.abs(slabs - sar).sum(axis=2) > 30
    assert tinted[:, 360:].mean() > 0.02, "the slab boxes are drawn"
    assert np.abs(sar - naive).sum(axis=2).astype(bool).mean() > 0.01, "naive scaling looks different"


def test_a_z_up_model_without_material_stands_lit(browser_run):
    zup = browser_run["zup"]
    state = zup["state"]
    assert state["up"] == "z" and state["hasRecipe"] and state["defaultMaterials"] == 1
    assert state["mode"] == "sar", "the plain GLB before it fell back to naive scaling; this one need not"
    # three is Y up: the model's height (its z) is the world's y, so it stands, not lies
    width, depth, height = browser_run["zup_extents"]
    np.testing.assert_allclose(state["worldSize"], [width, height, depth], rtol=1e-6)
    assert state["unit"] == "" and "states no unit" in zup["units"] and "Z up" in zup["units"]
    assert zup["framing"]["inside"]
    # lit, not a flat silhouette: the faces turned to the lights differ in shade
    image = picture(browser_run["folder"] / "zup.png")
    box = zup["framing"]["screen"]
    region = image[int(box["y"]):int(box["y"] + box["height"]), int(box["x"]):int(box["x"] + box["width"])]
    model = region[np.abs(region - BACKGROUND).sum(axis=2) > 40]
    assert len(model) > 1000
    shades = np.unique((model.mean(axis=1) // 8).astype(int))
    assert len(shades) >= 4 and model.mean(axis=1).std() > 8, "the box's faces are shaded differently"
    assert model.mean() < 235, "not drawn white"


def test_glb_without_extras_is_scaled_naively_with_a_notice(browser_run):
    plain = browser_run["plain"]
    assert plain["notice"] and "no SAR recipe" in plain["notice"] and "naive scaling" in plain["notice"]
    assert plain["sarDisabled"] and plain["state"]["mode"] == "naive" and not plain["state"]["hasRecipe"]
    width = plain["state"]["sliders"]["width"]["value"]
    assert plain["bbox"]["size"][0] == pytest.approx(width, rel=1e-5)
    assert plain["state"]["menu"]["text"] == "plain.glb (your file)"


def test_malformed_recipe_gives_a_clear_error(browser_run):
    malformed = browser_run["malformed"]
    assert malformed["notice"] and "malformed" in malformed["notice"]
    assert "axes.x.hi must be a finite number" in malformed["notice"]
    assert malformed["state"]["mode"] == "naive"


def test_a_dropped_glb_is_loaded_and_named_in_the_menu(browser_run):
    state = browser_run["drop"]["state"]
    assert state["name"] == "my couch.glb" and state["hasRecipe"]
    assert state["menu"] == {"value": "", "text": "my couch.glb (your file)"}
    assert state["summary"]["name"] == "my couch.glb"
    picked = browser_run["picked"]["state"]  # the example chosen again from the menu
    assert picked["name"] == "couch2.glb" and picked["menu"]["text"] == "Couch"


def test_at_phone_width_the_panel_is_a_sheet_that_leaves_the_model_free(browser_run):
    phone = browser_run["phone"]
    for key in ("start", "open", "moved", "folded"):
        framing, panel = phone[key]["framing"], phone[key]["state"]["panel"]["rect"]
        assert framing["inside"], (key, framing)
        screen = framing["screen"]
        assert screen["y"] + screen["height"] <= panel["top"] + 0.5, (key, "the model is above the sheet")
        assert panel["left"] == 0 and panel["width"] == 390 and panel["bottom"] == pytest.approx(844)
    assert phone["start"]["state"]["panel"]["collapsed"] and not phone["open"]["state"]["panel"]["collapsed"]
    # folded, the sheet keeps the summary and the download button, and is small
    assert phone["start"]["state"]["panel"]["rect"]["height"] < 0.3 * 844
    assert phone["start"]["state"]["summary"]["canDownload"]
    assert phone["open"]["state"]["panel"]["rect"]["height"] <= 0.53 * 844
    image = picture(browser_run["folder"] / "phone.png")
    assert image.shape == (844, 390, 3)
    top = image[: int(phone["folded"]["state"]["panel"]["rect"]["top"])]
    assert (np.abs(top - BACKGROUND).sum(axis=2) > 40).mean() > 0.05, "the model is drawn above the sheet"
    assert not [m for m in browser_run["phone_messages"] if m.startswith(("pageerror", "error"))]
