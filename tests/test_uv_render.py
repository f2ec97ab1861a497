"""Offscreen pictures (VTK, EGL): meshes and assets with their textures, slab boxes, sheets."""

import io as stdio
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from SARWorkbench import io
from SARWorkbench.core import analyze, resize
from SARWorkbench.ops.render import compose_png, render_png, slab_boxes
from SARWorkbench.ops.textures import checker_image, wood_image

from .conftest import DATA, ROOT
from .test_uv_helpers import textured


def _rgb(png):
    return np.asarray(Image.open(stdio.BytesIO(png)).convert("RGB"), dtype=np.int64)


def _share(pixels, color, tolerance=40):
    return float((np.abs(pixels - np.array(color)).max(axis=2) < tolerance).mean())


def test_a_textured_mesh_shows_its_texture(tmp_path):
    mesh = textured("rounded_box")
    png = render_png(mesh, tmp_path / "box.png", texture=checker_image(256, 4), size=(320, 240))
    assert (tmp_path / "box.png").read_bytes() == png
    pixels = _rgb(png)
    assert pixels.shape == (240, 320, 3)
    assert _share(pixels, (255, 255, 255), 3) < 0.8  # something is drawn
    assert _share(pixels, (40, 90, 160), 60) > 0.02   # the checker's blue, lit
    assert _share(pixels, (235, 235, 230), 40) > 0.02  # and its light squares


def test_an_asset_is_drawn_with_each_part_s_own_texture():
    asset = io.load(DATA / "corpus" / "chair2" / "chair2.obj")
    pixels = _rgb(render_png(asset, size=(240, 320)))
    red = (pixels[:, :, 0] > pixels[:, :, 1] + 60) & (pixels[:, :, 0] > pixels[:, :, 2] + 40)
    assert red.mean() > 0.02  # the red seat fabric from NY_Chaise_Red.jpg


def test_a_resized_asset_and_slab_boxes():
    asset = io.load(DATA / "corpus" / "bedsideTable2" / "bedsideTable2.obj")
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (an.extents[0] * 1.6, None, None))
    plain = _rgb(render_png(asset, mesh=out, size=(320, 240), up="y"))
    boxed = _rgb(render_png(asset, mesh=out, size=(320, 240), up="y", boxes=[np.array(out.bounds)]))
    yellowish = lambda p: ((p[:, :, 0] > 150) & (p[:, :, 1] > 120) & (p[:, :, 2] < 110)).mean()  # noqa: E731
    assert yellowish(boxed) > yellowish(plain) + 0.05
    boxes = slab_boxes(an, "x")
    assert len(boxes) == len(an.axis("x").active_slabs) and boxes[0].shape == (8, 3)
    with pytest.raises(ValueError, match="same vertex count"):
        render_png(asset, mesh=textured("box"))


def test_the_camera_is_shared_through_bounds():
    mesh = textured("box")
    wide = mesh.replace(vertices=mesh.vertices * [2.0, 1.0, 1.0])
    bounds = np.array(wide.bounds)
    small = _rgb(render_png(mesh, size=(200, 150), bounds=bounds))
    large = _rgb(render_png(wide, size=(200, 150), bounds=bounds))
    drawn = lambda p: (np.abs(p - 255).max(axis=2) > 3).mean()  # noqa: E731
    assert drawn(large) > 1.5 * drawn(small)


def test_compose_puts_pictures_in_a_grid():
    tile = render_png(textured("box"), size=(100, 80))
    sheet = Image.open(stdio.BytesIO(compose_png([tile] * 4, labels=list("abcd"), columns=2, gap=10)))
    assert sheet.width == 2 * 100 + 3 * 10
    assert sheet.height > 2 * 80


def test_test_textures():
    assert checker_image(128, 4).size == (128, 128)
    wood = np.asarray(wood_image(128))
    assert wood.shape == (128, 128, 3) and wood.std() > 10
    # tiles seamlessly: the first and last columns are neighbours
    assert np.abs(wood[:, 0].astype(int) - wood[:, -1].astype(int)).mean() < 12


def test_bad_sources_are_refused():
    with pytest.raises(TypeError, match="cannot render"):
        render_png("not a mesh")
    with pytest.raises(ValueError, match="up must be"):
        render_png(textured("box"), up="x")


def test_the_first_picture_of_a_fresh_process_is_not_black(tmp_path):
    """VTK's OpenGL classes register on import; a mapper made before that draws nothing."""
    script = ("import sys, numpy as np, trimesh; sys.path.insert(0, %r)\n"
              "from SARWorkbench.core import Mesh\nfrom SARWorkbench.ops.render import render_png\n"
              "b = trimesh.creation.box((2, 1, 1))\n"
              "render_png(Mesh(b.vertices, b.faces), %r, size=(64, 48))\n") % (str(ROOT), str(tmp_path / "a.png"))
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, encoding="utf-8", timeout=120)
    assert run.returncode == 0, run.stderr
    pixels = np.asarray(Image.open(tmp_path / "a.png").convert("RGB"))
    assert pixels.mean() > 100  # white background and a grey box, not a black frame


def test_drawing_a_core_mesh_imports_no_trimesh(tmp_path):
    """A catalogue's thumbnails are of core meshes: drawing them does not pay for trimesh and
    scipy's import (seconds in each catalogue process)."""
    script = ("import sys; sys.path.insert(0, %r)\n"
              "from SARWorkbench.core import Mesh\nfrom SARWorkbench.ops.render import render_png\n"
              "box = Mesh([[0, 0, 0], [2, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])\n"
              "render_png(box, %r, size=(64, 48))\n"
              "print('trimesh' in sys.modules, 'scipy' in sys.modules)\n") % (str(ROOT), str(tmp_path / "a.png"))
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, encoding="utf-8", timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["False", "False"], run.stdout
    assert np.asarray(Image.open(tmp_path / "a.png").convert("RGB")).mean() < 255  # something drawn
