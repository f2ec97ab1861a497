"""Textured files in and out: OBJ with MTL and images, GLB with embedded images, several
materials, missing images; the resized UVs survive the round trip and inputs never change."""

import hashlib
import shutil

import numpy as np
import pytest
import trimesh

from SARWorkbench import io
from SARWorkbench.core import analyze, resize
from SARWorkbench.core.uv import box_uvs, jacobian_error
from SARWorkbench.ops.textures import checker_image, wood_image

from .conftest import DATA
from .test_uv_helpers import plain_box


def _digest(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


def _by_geometry(asset):
    """{geometry name: (vertices, uvs)} of an asset's parts (file formats reorder parts)."""
    out = {}
    for part in asset.parts:
        uvs = asset.mesh.uvs[part.vertices] if part.has_uv else None
        out[part.geometry] = (asset.mesh.vertices[part.vertices], uvs)
    return out


def _texture(geometry):
    material = getattr(geometry.visual, "material", None)
    image = getattr(material, "image", None)
    return image if image is not None else getattr(material, "baseColorTexture", None)


def _pixels(image):
    return np.asarray(image.convert("RGB"), dtype=np.float64)


def _assert_same_parts(asset, out, back, atol):
    """The reloaded file holds the resized geometry and UVs, part by part."""
    expected = {}
    for part in asset.parts:
        expected[part.geometry] = (out.vertices[part.vertices],
                                   out.uvs[part.vertices] if part.has_uv else None)
    got = _by_geometry(back)
    assert sorted(got) == sorted(expected)
    for name, (vertices, uvs) in expected.items():
        np.testing.assert_allclose(got[name][0], vertices, atol=atol)
        if uvs is not None:
            np.testing.assert_allclose(got[name][1], uvs, atol=atol)


def two_material_glb(path):
    """A box-mapped sideboard-like piece: checker body and a wood top, two materials, one GLB."""
    body = box_uvs(plain_box((800.0, 400.0, 600.0)), 200.0)
    top = box_uvs(plain_box((820.0, 420.0, 30.0)), 300.0)
    scene = trimesh.Scene()
    for name, mesh, image, z in (("body", body, checker_image(256, 4), 300.0),
                                 ("top", top, wood_image(256), 615.0)):
        material = trimesh.visual.material.PBRMaterial(name=name, baseColorTexture=image)
        visual = trimesh.visual.TextureVisuals(uv=mesh.uvs, material=material)
        geometry = trimesh.Trimesh(mesh.vertices + (0, 0, z), mesh.faces, visual=visual, process=False)
        scene.add_geometry(geometry, geom_name=name, node_name=name)
    path.write_bytes(scene.export(file_type="glb"))
    return path


@pytest.mark.parametrize("name", ["chair2", "couch2", "bedsideTable2"])
@pytest.mark.parametrize("ext", ["obj", "glb"])
def test_textured_obj_round_trips_with_its_images(tmp_path, name, ext):
    source_dir = tmp_path / "in"
    shutil.copytree(DATA / "corpus" / name, source_dir)
    before = _digest(source_dir)
    asset = io.load(source_dir / f"{name}.obj")
    assert asset.warnings == []
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (an.extents[0] * 1.5, None, None))
    target_dir = tmp_path / "out"
    target_dir.mkdir()
    # the corpus is Y up in cm: a GLB (Y up, metres by its specification) gets 0.01 x the numbers
    written = io.save(asset, out, target_dir / f"wide.{ext}", unit="cm", up="y")
    assert np.allclose(written["matrix"], np.diag([1.0 if ext == "obj" else 0.01] * 3 + [1.0]))
    out = out.replace(vertices=io.units.apply(written["matrix"], out.vertices))
    assert _digest(source_dir) == before  # the input folder is untouched
    back = io.load(target_dir / f"wide.{ext}")
    assert back.warnings == []  # every texture the output names is there
    _assert_same_parts(asset, out, back, atol=1e-5)
    # each textured part still carries its picture
    for part in asset.parts:
        original = _texture(asset.scene.geometry[part.geometry])
        if original is None:
            continue
        carried = _texture(back.scene.geometry[part.geometry])
        assert carried is not None, f"{part.geometry} lost its texture"
        assert carried.size == original.size
        assert np.abs(_pixels(carried) - _pixels(original)).mean() < 1.0
    if ext == "obj":
        assert (target_dir / "wide.mtl").exists()


def test_textures_are_copied_not_re_encoded(tmp_path):
    """A JPEG texture is written with the input's bytes: no generation loss per resize."""
    source_dir = tmp_path / "in"
    shutil.copytree(DATA / "corpus" / "chair2", source_dir)
    asset = io.load(source_dir / "chair2.obj")
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (an.extents[0] * 1.3, None, None))
    io.save(asset, out, tmp_path / "a.obj")
    original = (source_dir / "NY_Chaise_Red.jpg").read_bytes()
    written = [p for p in tmp_path.iterdir() if p.suffix.lower() in (".jpg", ".jpeg")]
    assert len(written) == 1 and written[0].read_bytes() == original
    # and a second generation from the first output still carries the same bytes
    again = io.load(tmp_path / "a.obj")
    io.save(again, again.mesh, tmp_path / "second" / "b.obj") if (tmp_path / "second").mkdir() is None else None
    written = [p for p in (tmp_path / "second").iterdir() if p.suffix.lower() in (".jpg", ".jpeg")]
    assert len(written) == 1 and written[0].read_bytes() == original


def test_glb_with_embedded_textures_and_two_materials(tmp_path):
    source = two_material_glb(tmp_path / "piece.glb")
    before = source.read_bytes()
    asset = io.load(source)
    assert sorted(p.geometry for p in asset.parts) == ["body", "top"]
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (1400.0, 700.0, None))
    error, valid = jacobian_error(asset.mesh, out)
    assert error[valid].max() < 1e-6
    for ext in ("glb", "obj"):
        target = tmp_path / f"wide.{ext}"
        io.save(asset, out, target)
        back = io.load(target)
        assert back.warnings == []
        if ext == "obj":  # a metre input's OBJ (a format that states no unit) is written in mm
            _assert_same_parts(asset, out.replace(vertices=out.vertices * 1000.0), back, atol=1e-1)
        else:
            _assert_same_parts(asset, out, back, atol=1e-4)
        for name in ("body", "top"):
            original = _texture(asset.scene.geometry[name])
            carried = _texture(back.scene.geometry[name])
            assert carried is not None and carried.size == original.size
            # PNG in, PNG out: lossless
            assert np.array_equal(_pixels(carried), _pixels(original))
    assert source.read_bytes() == before


def test_saving_next_to_the_input_never_changes_its_textures(tmp_path):
    """An output in the input's own folder may write a texture of the same name: the input's
    picture must stay exactly as it was."""
    folder = tmp_path / "model"
    shutil.copytree(DATA / "corpus" / "upperShelves", folder)
    before = _digest(folder)
    asset = io.load(folder / "upperShelves.obj")
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (None, an.extents[1] * 1.4, None))
    io.save(asset, out, folder / "upperShelves-tall.obj")
    after = _digest(folder)
    for name, digest in before.items():
        assert after[name] == digest, f"{name} changed"


def test_a_missing_texture_is_a_warning_and_the_geometry_still_resizes(tmp_path):
    folder = tmp_path / "model"
    shutil.copytree(DATA / "corpus" / "bedsideTable2", folder)
    (folder / "wood10.jpg").unlink()
    asset = io.load(folder / "bedsideTable2.obj")
    assert any("wood10.jpg" in w and "missing" in w for w in asset.warnings)
    assert asset.mesh.uvs is not None
    an = analyze(asset.mesh)
    out = resize(asset.mesh, an, (an.extents[0] * 1.5, None, None))
    error, valid = jacobian_error(asset.mesh, out)
    assert np.median(error[valid]) < 1e-6  # the UVs are still corrected
    io.save(asset, out, tmp_path / "wide.obj")
    back = io.load(tmp_path / "wide.obj")
    np.testing.assert_allclose(back.mesh.extents[0], an.extents[0] * 1.5, rtol=1e-6)


def test_a_missing_material_file_is_a_warning(tmp_path):
    folder = tmp_path / "model"
    shutil.copytree(DATA / "corpus" / "upperShelves", folder)
    (folder / "upperShelves.mtl").unlink()
    asset = io.load(folder / "upperShelves.obj")
    assert any("upperShelves.mtl" in w for w in asset.warnings)
    an = analyze(asset.mesh)
    resize(asset.mesh, an, (an.extents[0] * 1.5, None, None))


@pytest.mark.parametrize("bad", ["nan nan", "inf 0.5"])
def test_non_finite_uvs_in_a_file_are_refused_with_one_line(tmp_path, bad):
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                    f"vt 0 0\nvt 1 0\nvt {bad}\n"
                    "f 1/1 2/2 3/3\n")
    with pytest.raises(io.FileError, match="non-finite") as caught:
        io.load(path)
    assert "\n" not in str(caught.value)


def test_the_cli_resizes_a_textured_obj_with_each_uv_mode(tmp_path):
    import subprocess
    import sys

    source = DATA / "corpus" / "bedsideTable2" / "bedsideTable2.obj"
    results = {}
    for mode in ("gradient", "paper", "off"):
        target = tmp_path / mode / "wide.obj"
        target.parent.mkdir()
        run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(source), "-o", str(target),
                              "--up", "y", "--width", "80", "--uv", mode], capture_output=True, encoding="utf-8")
        assert run.returncode == 0, run.stderr
        back = io.load(target)
        assert back.warnings == []
        results[mode] = back.mesh.uvs
    assert not np.allclose(results["gradient"], results["off"])
    original = io.load(source).mesh
    # "off" keeps the input's UVs, part by part (the order of parts may differ in the file)
    assert np.allclose(np.sort(results["off"], axis=0), np.sort(original.uvs, axis=0), atol=1e-6)
