"""The numpy OBJ reader (io.objfile.read_obj): every file it reads gives the asset trimesh's
reader gives (same parts, names, vertices, faces, UVs, materials and their images, warnings; same
bytes written back), every file it does not read goes to trimesh as before, and bad files fail as
they always did."""

import re
import subprocess
import sys

import numpy as np
import pytest

from SARWorkbench.io import asset as io_asset, objfile, reading, writing
from SARWorkbench.io.errors import FileError

SQUARE = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
UVS = "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
NORMALS = "vn 0 0 1\nvn 0 0 -1\n"
#: A pentagon's and a hexagon's points after the square's.
RING = "v 2 0 0\nv 3 0 0\nv 3.5 1 0\nv 3 2 0\nv 2 2 0\nv 1.5 1 0\n"

#: Hand-made files our reader must read, each like trimesh.
PLAIN = {
    "triangles": SQUARE + "f 1 2 3\nf 1 3 4\n",
    "texture corners": SQUARE + UVS + "f 1/1 2/2 3/3\nf 1/4 3/3 4/4\n",
    "normal corners": SQUARE + NORMALS + "f 1//1 2//1 3//2\nf 1//2 3//2 4//1\n",
    "full corners": SQUARE + UVS + NORMALS + "f 1/1/1 2/2/1 3/3/1\nf 1/4/2 3/3/1 4/4/2\nf 2/1/2 3/2/2 4/3/2\n",
    "quads": SQUARE + RING + "f 1 2 3 4\nf 5 6 8 9\n",
    "textured quads": SQUARE + UVS + "f 1/1 2/2 3/3 4/4\nf 4/1 3/2 2/3 1/4\n",
    "pentagons": SQUARE + RING + "f 5 6 7 8 9\nf 1 2 3 4 6\n",
    "mixed polygons": SQUARE + RING + "f 1 2 3\nf 1 2 3 4\nf 5 6 7 8 9 10\nf 5 6 7 8 9\nf 2 4 6\n",
    "mixed textured polygons": SQUARE + RING + UVS + "f 1/1 2/2 3/3\nf 5/1 6/2 7/3 8/4\nf 5/4 6/3 7/2 8/1 9/1\n",
    "negative indices": SQUARE + UVS + "f -4/-4 -3/-3 -2/-2\nf -4/-4 -2/-2 -1/-1\nf 1/1 3/3 4/4\n",
    "negative quads among others": SQUARE + RING + "f -10 -9 -8 -7\nf -6 -5 -4\n",
    "object named": "# a comment\n\no Sofa Left\n" + SQUARE + "s 1\nf 1 2 3\ng seat\nf 1 3 4\no second\nf 2 3 4\n",
    "group first": "g cushions\no Sofa\n" + SQUARE + "f 1 2 3\n",
    "smoothing first": "s off\no Sofa\n" + SQUARE + "f 1 2 3\n",
    "object after faces": SQUARE + "f 1 2 3\no late\nf 1 3 4\n",
    "interleaved parts": "o a\n" + SQUARE + "f 1 2 3\nf 1 3 4\no b\n" + RING + "f -6 -5 -4\nf 5 7 8\n",
    "unused vertices": SQUARE + RING + "f 9 10 5\nf 8 6 7\n",
    "crlf": (SQUARE + UVS + "o crlf\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n").replace("\n", "\r\n"),
    "no final newline": SQUARE + "f 1 2 3",
    "tabs and trailing spaces": "v 0\t0 0 \nv 1 0 0\t\nv 1 1 0\nf 1\t2  3 \n",
    "homogeneous w": "v 0 0 0 1\nv 1 0 0 1\nv 1 1 0 1\nf 1 2 3\n",
    "uvw": SQUARE + "vt 0 0 0\nvt 1 0 0\nvt 1 1 0\nf 1/1 2/2 3/3\n",
    "polylines ignored": SQUARE + "l 1 2\nf 1 2 3\nl 3 4\n",
    "exponents": "v 1e-3 2E+2 -3.5e1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "utf-8 name": "# caf\u00e9\no Chaise \u00e9t\u00e9\u00a0\n" + SQUARE + "f 1 2 3\n",
    "mixed corner forms": SQUARE + UVS + NORMALS + "f 1/1/1 2/2/1 3/3/1\nf 1//2 3//2 4//1\nf 1/1 2/2 4/4\n",
    "mixed corner forms, quads": SQUARE + UVS + NORMALS + "f 1/1/1 2/2/1 3/3/1 4/4/1\nf 4//2 3//2 2//1 1//1\n",
    "a two-corner face skipped": SQUARE + UVS + "f 1/1 2/2 3/3\nf 1/1 2/2\nf 4/4 3/3 2/2 1/1\n",
    "shared corners split": SQUARE + UVS + NORMALS + "f 1/1/1 2/2/1 3/3/1\nf 1/2/1 2/2/2 3/3/1\nf 1/1/1 3/3/1 4/4/2\n",
}

#: Files our reader leaves to trimesh (it would read them otherwise than we could match cheaply).
TRIMESH = {
    "usemtl inside a comment": SQUARE + "f 1 2 3\n# was usemtl wood\nf 1 3 4\n",  # trimesh splits there
    "mtllib inside a comment": "# see mtllib m.mtl\n" + SQUARE + "f 1 2 3\n",  # trimesh reads that one
    "usemtl and a tab": SQUARE + "usemtl\twood\nf 1 2 3\n",
    "vertex colours": "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nf 1 2 3\n",
    "mixed corner forms, as many numbers a line": SQUARE + RING + UVS + "f 1/1 2/2 3/3\nf 1 2 3 4 5 6\n",
    "a comment after numbers": SQUARE + "f 1 2 3 # first\n",
    "continued line": SQUARE + "f 1 2 \\\n3\n",
    "indented line": SQUARE + "  f 1 2 3\n",
    "parameter vertices": SQUARE + "vp 0.5\nf 1 2 3\n",
    "texture index out of range": SQUARE + "vt 0 0\nf 1/1 2/2 3/3\n",
    "no texture rows": SQUARE + "f 1/1 2/2 3/3\n",
    "a word for a number": SQUARE + "v 1 x 0\nf 1 2 3\n",
    "only two-corner faces": SQUARE + "f 1 2\nf 3 4\n",
    "lone carriage return": SQUARE.replace("\n", "\r") + "f 1 2 3\n",
    "latin-1 name": None,  # bytes, below
    "no faces": SQUARE,
}


#: A small texture (PNG bytes), made once.
_PNG = []


def _png():
    if not _PNG:
        import io

        from PIL import Image

        stream = io.BytesIO()
        Image.fromarray(np.arange(48, dtype=np.uint8).reshape(4, 4, 3)).save(stream, format="PNG")
        _PNG.append(stream.getvalue())
    return _PNG[0]


MTL = "newmtl wood\nKa 0.2 0.2 0.2\nKd 0.6 0.4 0.2\nNs 10\nmap_Kd wood.png\n\nnewmtl cloth\nKd 0.1 0.2 0.8\nd 0.5\n"
#: The files beside a case's OBJ (None for the texture image).
WITH_MTL = {"m.mtl": MTL, "wood.png": None}

#: Files with materials our reader must read, each like trimesh: (OBJ text, files beside it).
MATERIALS = {
    "two materials": ("mtllib m.mtl\no chair\n" + SQUARE + UVS
                      + "usemtl wood\nf 1/1 2/2 3/3\nusemtl cloth\nf 1 3 4\n", WITH_MTL),
    "a material used twice apart": ("mtllib m.mtl\n" + SQUARE + RING + UVS + "usemtl wood\nf 1/1 2/2 3/3\n"
                                    "usemtl cloth\nf 5 6 7\nusemtl wood\nf 1/1 3/3 4/4\n", WITH_MTL),
    "usemtl before any object": ("mtllib m.mtl\nusemtl cloth\no seat\n" + SQUARE
                                 + "f 1 2 3\nusemtl wood\nf 1 3 4\n", WITH_MTL),
    "faces before any usemtl": ("mtllib m.mtl\no seat\n" + SQUARE + "f 1 2 3\nusemtl wood\nf 1 3 4\n", WITH_MTL),
    "the MTL missing": ("mtllib gone.mtl\no seat\n" + SQUARE + "usemtl wood\nf 1 2 3\nusemtl cloth\nf 1 3 4\n", {}),
    "the texture missing": ("mtllib m.mtl\n" + SQUARE + UVS + "usemtl wood\nf 1/1 2/2 3/3\nusemtl cloth\nf 1 3 4\n",
                            {"m.mtl": MTL}),
    "UVs on some parts only": ("mtllib m.mtl\n" + SQUARE + RING + UVS
                               + "usemtl cloth\nf 5 6 7 8\nusemtl wood\nf 1/1 2/2 3/3 4/4\n", WITH_MTL),
    "negative indices": ("mtllib m.mtl\n" + SQUARE + UVS + "usemtl wood\nf -4/-4 -3/-3 -2/-2\nusemtl cloth\n"
                         + RING + "f -6 -5 -4 -3\nf 1 2 -1\n", WITH_MTL),
    "one material in the MTL": ("mtllib one.mtl\no sofa\n" + SQUARE + "usemtl wood\nf 1 2 3\nusemtl cloth\n"
                                "f 1 3 4\nusemtl glass\nf 2 3 4\n", {"one.mtl": "newmtl wood\nKd 1 0 0\n"}),
    "a material the MTL lacks": ("mtllib m.mtl\n" + SQUARE + "usemtl wood\nf 1 2 3\nusemtl glass\nf 1 3 4\n",
                                 WITH_MTL),
    "usemtl without mtllib": ("usemtl wood\n" + SQUARE + "f 1 2 3\nusemtl cloth\nf 1 3 4\n", {}),
    "usemtl without mtllib, one part": ("o seat\nusemtl wood\n" + SQUARE + "f 1 2 3\n", {}),
    "a usemtl of no faces": ("mtllib m.mtl\n" + SQUARE + "usemtl cloth\nusemtl wood\nf 1 2 3\nusemtl cloth\n", WITH_MTL),
    "corner forms differ by part": ("mtllib m.mtl\n" + SQUARE + UVS + NORMALS + "usemtl wood\nf 1/1 2/2 3/3\n"
                                    "f 1/1 3/3 4/4\nusemtl cloth\nf 1//1 2//2 4//1\nf 2 3 4\n", WITH_MTL),
    "texture options": ("mtllib m.mtl\n" + SQUARE + UVS + "usemtl wood\nf 1/1 2/2 3/3\nusemtl cloth\nf 1 3 4\n",
                        {"m.mtl": MTL.replace("map_Kd wood", "map_Kd -s 1 1 1 wood"), "wood.png": None}),
    "a texture in a folder": ("mtllib m.mtl\n" + SQUARE + UVS + "usemtl wood\nf 1/1 2/2 3/3 4/4\n",
                              {"m.mtl": MTL.replace("wood.png", "maps/wood.png"), "maps/wood.png": None}),
    "part names taken": ("mtllib names.mtl\n" + SQUARE + "usemtl a_1\nf 1 2 3\nusemtl a\nf 1 3 4\nusemtl b\nf 2 3 4\n",
                         {"names.mtl": "newmtl a\nnewmtl a_1\n"}),
    "crlf": (("mtllib m.mtl\no c\n" + SQUARE + UVS + "usemtl wood\nf 1/1 2/2 3/3\nusemtl cloth\nf 1 3 4\n")
             .replace("\n", "\r\n"), WITH_MTL),
}


def _write(folder, name, text, files=None):
    path = folder / (re.sub(r"\W+", "_", name) + ".obj")
    if text is None:  # not UTF-8: trimesh guesses the encoding
        path.write_bytes(b"o Chaise \xe9t\xe9\n" + SQUARE.encode() + b"f 1 2 3\n")
    else:
        path.write_bytes(text.encode("utf-8"))
    for file_name, content in (files or {}).items():
        (folder / file_name).parent.mkdir(parents=True, exist_ok=True)
        (folder / file_name).write_bytes(_png() if content is None else content.encode())
    return path


def _material_state(material):
    """What a trimesh material holds, its image as format, mode, size, pixels and info."""
    if material is None:
        return None
    state = {key: np.asarray(value).tolist() if isinstance(value, np.ndarray) else value
             for key, value in vars(material).items() if key != "image"}
    image = getattr(material, "image", None)
    if image is not None:
        state["image"] = (image.format, image.mode, image.size, np.asarray(image).tobytes(), dict(image.info))
    return type(material).__name__, state


def _written_files(folder):
    """Every file under folder by name: its bytes, a 3MF's members with their UUIDs blanked
    (trimesh's 3MF exporter draws new random ones each time a file is written)."""
    import io
    import zipfile

    files = {}
    for path in sorted(folder.rglob("*")):
        if path.is_file():
            data = path.read_bytes()
            if path.suffix == ".3mf":
                with zipfile.ZipFile(io.BytesIO(data)) as archive:
                    data = {name: re.sub(rb'p:UUID="[^"]*"', b'p:UUID=""', archive.read(name))
                            for name in archive.namelist()}
            files[path.relative_to(folder).as_posix()] = data
    return files


#: What a resized copy is written as, for both readers' assets.
WRITE_FORMATS = ("obj", "glb", "stl", "3mf", "ply")


def assert_same_asset(ours, theirs, folder, formats=WRITE_FORMATS):
    """Two assets of one file are the same: mesh, parts, materials, unit, warnings, and the files
    a copy stretched 1.3 times in x writes (every file: an OBJ's MTL and textures too)."""
    assert ours.mesh.num_faces == theirs.mesh.num_faces and ours.mesh.num_vertices == theirs.mesh.num_vertices
    assert np.array_equal(ours.mesh.vertices, theirs.mesh.vertices)
    assert np.array_equal(ours.mesh.faces, theirs.mesh.faces)
    assert (ours.mesh.uvs is None) == (theirs.mesh.uvs is None)
    if ours.mesh.uvs is not None:
        assert np.array_equal(ours.mesh.uvs, theirs.mesh.uvs)
    assert [(p.name, p.geometry, p.vertices, p.faces, p.has_uv) for p in ours.parts] == \
        [(p.name, p.geometry, p.vertices, p.faces, p.has_uv) for p in theirs.parts]
    assert all(np.array_equal(a.transform, b.transform) for a, b in zip(ours.parts, theirs.parts))
    assert (ours.unit, ours.warnings, ours.kind, ours.sources) == \
        (theirs.unit, theirs.warnings, theirs.kind, theirs.sources)
    for label in ("ours", "theirs"):
        (folder / label).mkdir(exist_ok=True)
    for ext in formats:  # what each writes back, byte for byte (one name: an OBJ names its MTL after itself)
        for label, asset in (("ours", ours), ("theirs", theirs)):
            (folder / label / ext).mkdir()
            writing.save(asset, asset.mesh.replace(vertices=asset.mesh.vertices * [1.3, 1.0, 1.0]),
                          folder / label / ext / f"out.{ext}")
        written = [_written_files(folder / label / ext) for label in ("ours", "theirs")]
        assert list(written[0]) == list(written[1]) and written[0] == written[1], ext
    # the scenes' geometry (after writing: comparing pixels decodes the images)
    assert list(ours.scene.geometry) == list(theirs.scene.geometry)
    assert list(ours.scene.graph.nodes_geometry) == list(theirs.scene.graph.nodes_geometry)
    for part in ours.parts:
        mine, other = ours.scene.geometry[part.geometry], theirs.scene.geometry[part.geometry]
        assert type(mine.visual) is type(other.visual)
        assert np.array_equal(mine.vertices, other.vertices) and np.array_equal(mine.faces, other.faces)
        mine_uv, other_uv = getattr(mine.visual, "uv", None), getattr(other.visual, "uv", None)
        assert (mine_uv is None) == (other_uv is None) and (mine_uv is None or np.array_equal(mine_uv, other_uv))
        assert _material_state(getattr(mine.visual, "material", None)) == \
            _material_state(getattr(other.visual, "material", None))
        mine_normals = mine._cache.cache.get("vertex_normals")
        other_normals = other._cache.cache.get("vertex_normals")
        assert (mine_normals is None) == (other_normals is None)
        assert mine_normals is None or np.array_equal(mine_normals, other_normals)


@pytest.mark.parametrize("name", sorted(PLAIN))
def test_plain_obj_reads_as_trimesh_reads_it(tmp_path, name):
    path = _write(tmp_path, name, PLAIN[name])
    assert objfile.read_obj(path.read_bytes()) is not None, "left to trimesh"
    ours = reading.load(path)
    assert isinstance(ours.scene, io_asset.LazyScene)
    assert_same_asset(ours, reading._load_trimesh(path, "obj"), tmp_path)


@pytest.mark.parametrize("name", sorted(MATERIALS))
def test_obj_with_materials_reads_as_trimesh_reads_it(tmp_path, name):
    text, files = MATERIALS[name]
    path = _write(tmp_path, name, text, files)
    assert objfile.read_obj(path.read_bytes()) is not None, "left to trimesh"
    ours = reading.load(path)
    assert isinstance(ours.scene, io_asset.LazyScene)
    assert_same_asset(ours, reading._load_trimesh(path, "obj"), tmp_path)


def test_material_cases_hold_what_they_claim(tmp_path):
    """The material cases give what their names say (a check on the table above, not on the
    reader): parts named after materials or the object, warnings on missing files, UVs on some
    parts only, a texture image read."""
    loaded = {}
    for name, (text, files) in MATERIALS.items():
        (tmp_path / re.sub(r"\W+", "_", name)).mkdir()
        loaded[name] = reading._load_trimesh(_write(tmp_path / re.sub(r"\W+", "_", name), name, text, files), "obj")
    assert [p.name for p in loaded["two materials"].parts] == ["cloth", "wood"]
    assert [p.name for p in loaded["a material used twice apart"].parts] == ["cloth", "wood"]
    assert [p.name for p in loaded["one material in the MTL"].parts] == ["sofa", "sofa_1", "sofa_2"]
    assert [p.has_uv for p in loaded["UVs on some parts only"].parts] == [True, False]
    assert any("gone.mtl is missing" in w for w in loaded["the MTL missing"].warnings)
    assert any("wood.png named in m.mtl is missing" in w for w in loaded["the texture missing"].warnings)
    assert any("-s 1 1 1 wood.png" in w for w in loaded["texture options"].warnings)
    scene = loaded["a texture in a folder"].scene
    assert scene.geometry[loaded["a texture in a folder"].parts[0].geometry].visual.material.image.size == (4, 4)


@pytest.mark.parametrize("name", sorted(TRIMESH))
def test_other_obj_goes_to_trimesh_as_before(tmp_path, name):
    path = _write(tmp_path, name, TRIMESH[name])
    assert objfile.read_obj(path.read_bytes()) is None
    try:
        theirs = reading._load_trimesh(path, "obj")
    except FileError as error:
        with pytest.raises(FileError) as raised:
            reading.load(path)
        assert str(raised.value) == str(error)
    else:
        ours = reading.load(path)
        assert not isinstance(ours.scene, io_asset.LazyScene)
        assert np.array_equal(ours.mesh.vertices, theirs.mesh.vertices)
        assert np.array_equal(ours.mesh.faces, theirs.mesh.faces)


def test_expected_cases_are_what_the_reader_splits_apart():
    """The hand-made cases hold what they claim: polygons in both of trimesh's orders, each
    corner form, negative indices (a check on the table above, not on the reader)."""
    forms = {re.sub(r"-?\d+", "n", line.split()[1]) for text in PLAIN.values()
             for line in text.splitlines() if line.startswith("f ")}
    assert forms == {"n", "n/n", "n//n", "n/n/n"}
    assert any("f -" in text for text in PLAIN.values()) and any("\r\n" in text for text in PLAIN.values())


@pytest.mark.parametrize("text, words", [
    (SQUARE + "f 1 2 9\n", "line 5 names vertex 9, and the file holds 4 vertices"),
    (SQUARE + "f 1 2 0\n", "line 5 uses index 0"),
    ("v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"),
])
def test_bad_obj_fails_in_one_line_as_before(tmp_path, text, words):
    path = tmp_path / "bad.obj"
    path.write_text(text)
    with pytest.raises(FileError) as raised:
        reading.load(path)
    message = str(raised.value)
    assert words in message and "\n" not in message and path.name in message


def imports_trimesh_to_copy(path, out):
    """Whether loading ``path`` and saving it as ``out`` (another process) imports trimesh."""
    code = ("import sys\nfrom SARWorkbench.io import reading, writing\n"
            f"asset = reading.load({str(path)!r})\n"
            f"writing.save(asset, asset.mesh, {str(out)!r})\n"
            "print('trimesh' in sys.modules)\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return run.stdout.strip() == "True"


def test_reading_a_plain_obj_and_writing_stl_needs_no_trimesh(tmp_path):
    path = tmp_path / "square.obj"
    path.write_text(SQUARE + UVS + "f 1/1 2/2 3/3 4/4\n")
    assert not imports_trimesh_to_copy(path, tmp_path / "out.stl")
    assert (tmp_path / "out.stl").stat().st_size == 84 + 50 * 2


def test_a_plain_obj_written_as_obj_needs_no_trimesh(tmp_path):
    path = tmp_path / "square.obj"
    path.write_text("o seat\n" + SQUARE + "f 1 2 3 4\n")
    assert not imports_trimesh_to_copy(path, tmp_path / "out.obj")
    assert "usemtl seat_colour" in (tmp_path / "out.obj").read_text()


def test_an_stl_written_as_obj_without_a_scene_is_what_the_scene_writes(tmp_path):
    """The one-part OBJ written straight from the mesh (no trimesh scene) has the bytes, MTL
    included, that writing it through trimesh's scene gives."""
    import trimesh

    path = tmp_path / "ball.stl"
    trimesh.creation.icosphere(subdivisions=1).export(path)
    asset = reading.load(path)
    assert isinstance(asset.scene, io_asset.LazyScene)
    moved = asset.mesh.replace(vertices=asset.mesh.vertices * [2.0, 1.0, 1.0])
    (tmp_path / "plain").mkdir(), (tmp_path / "scene").mkdir()
    writing.save(asset, moved, tmp_path / "plain" / "out.obj")
    writing._write_scene(writing.scene_with(asset, moved), tmp_path / "scene" / "out.obj", "obj")
    for name in ("out.obj", "out.mtl"):
        assert (tmp_path / "plain" / name).read_bytes() == (tmp_path / "scene" / name).read_bytes(), name


def test_lazy_scene_pickles_with_its_normals(tmp_path):
    import pickle

    path = tmp_path / "n.obj"
    path.write_text(PLAIN["normal corners"])
    asset = reading.load(path)
    again = pickle.loads(pickle.dumps(asset))
    assert np.array_equal(again.scene._normals[0], asset.scene._normals[0])
    assert list(again.scene.geometry) == [asset.parts[0].geometry]


def test_lazy_scene_pickles_with_its_materials(tmp_path):
    import pickle

    text, files = MATERIALS["two materials"]
    asset = reading.load(_write(tmp_path, "two", text, files))
    again = pickle.loads(pickle.dumps(asset))
    for part in asset.parts:
        material = again.scene.geometry[part.geometry].visual.material
        assert material.name == part.name
    wood = again.scene.geometry["wood"].visual.material.image
    assert np.array_equal(np.asarray(wood), np.asarray(asset.scene.geometry["wood"].visual.material.image))


def _corpus_objs(corpus):
    paths = sorted(corpus.rglob("*.obj"))
    assert len(paths) >= 100, f"expected the 116 OBJ files of {corpus}"
    return paths


def _without_materials(source, folder):
    """A copy of an OBJ with its mtllib and usemtl lines removed."""
    lines = source.read_bytes().splitlines(keepends=True)
    path = folder / source.name
    path.write_bytes(b"".join(line for line in lines if not line.lstrip().startswith((b"mtllib", b"usemtl"))))
    return path


@pytest.mark.corpus
def test_corpus_without_materials_reads_as_trimesh_reads_it(corpus, tmp_path):
    """Every corpus OBJ, its materials taken out: our reader reads it and the asset is trimesh's
    (the comparison writes each back as OBJ, GLB and STL)."""
    left = []
    for source in _corpus_objs(corpus):
        folder = tmp_path / source.parent.name
        folder.mkdir()
        path = _without_materials(source, folder)
        ours = reading.load(path)
        if not isinstance(ours.scene, io_asset.LazyScene):
            left.append(source.name)
            continue
        assert_same_asset(ours, reading._load_trimesh(path, "obj"), folder)
    assert not left, f"left to trimesh: {left}"


@pytest.mark.corpus
def test_corpus_reads_as_trimesh_reads_it(corpus, tmp_path):
    """Every corpus OBJ, with its MTL and textures: our reader reads it and the asset is
    trimesh's (parts, materials and their images, warnings; the comparison writes a stretched
    copy of each as OBJ with its MTL and textures, GLB, STL, 3MF and PLY)."""
    left = []
    for k, source in enumerate(_corpus_objs(corpus)):
        ours = reading.load(source)
        if not isinstance(ours.scene, io_asset.LazyScene):
            left.append(source.name)
            continue
        folder = tmp_path / str(k)
        folder.mkdir()
        assert_same_asset(ours, reading._load_trimesh(source, "obj"), folder)
    assert not left, f"left to trimesh: {left}"


def _random_obj(rng):
    """An OBJ of random polygons in one corner form, with positive and negative indices,
    objects, comments and blank lines between, LF or CRLF."""
    n_v, n_vt, n_vn = rng.integers(3, 40, size=3)
    form = rng.choice(["n", "n/n", "n//n", "n/n/n"])
    lines = [f"v {x:.6g} {y:.6g} {z:.6g}" for x, y, z in rng.normal(size=(n_v, 3))]
    lines += [f"vt {u:.4g} {v:.4g}" for u, v in rng.random((n_vt, 2))]
    lines += [f"vn {x:.4g} {y:.4g} {z:.4g}" for x, y, z in rng.normal(size=(n_vn, 3))]
    rng.shuffle(lines)  # v, vt and vn lines mixed, before the faces
    if rng.random() < 0.5:
        lines.insert(0, f"o part{rng.integers(100)}")
    sizes = rng.choice([3, 4, 5, 6], size=rng.integers(1, 30), p=[0.5, 0.3, 0.1, 0.1])
    if rng.random() < 0.3:
        sizes[:] = sizes[0]  # every face alike: trimesh reads them as one array

    def index(count):
        k = int(rng.integers(count))
        return str(k + 1) if rng.random() < 0.8 else str(k - count)

    for size in sizes:
        corners = []
        for _ in range(size):
            v, vt, vn = index(n_v), index(n_vt), index(n_vn)
            corners.append({"n": v, "n/n": f"{v}/{vt}", "n//n": f"{v}//{vn}", "n/n/n": f"{v}/{vt}/{vn}"}[form])
        lines.append("f " + " ".join(corners))
        if rng.random() < 0.1:
            lines.append(rng.choice(["", "# note", "s 1", "g group", "o later"]))
    return ("\r\n" if rng.random() < 0.2 else "\n").join(lines) + "\n"


def test_random_plain_objs_read_as_trimesh_reads_them(tmp_path):
    rng = np.random.default_rng(15)
    for k in range(40):
        path = tmp_path / f"random{k}" / "model.obj"
        path.parent.mkdir()
        path.write_bytes(_random_obj(rng).encode())
        ours = reading.load(path)
        assert isinstance(ours.scene, io_asset.LazyScene), path.read_text()[:200]
        theirs = reading._load_trimesh(path, "obj")
        assert np.array_equal(ours.mesh.vertices, theirs.mesh.vertices)
        assert np.array_equal(ours.mesh.faces, theirs.mesh.faces)
        assert (ours.mesh.uvs is None) == (theirs.mesh.uvs is None)
        assert ours.mesh.uvs is None or np.array_equal(ours.mesh.uvs, theirs.mesh.uvs)
        assert [p.name for p in ours.parts] == [p.name for p in theirs.parts]


@pytest.mark.parametrize("largest, columns", [(50, 2), (40, 3), (3_000_000, 3), (2 ** 33, 2)])
def test_unmerge_corners_orders_vertices_as_trimesh(largest, columns):
    """Both of trimesh's row keys (packed integers; the rows' bytes past 2**20 with three
    columns, 2**31 with two) give its vertex order."""
    from trimesh.visual.texture import unmerge_faces

    rng = np.random.default_rng(columns)
    indices = [rng.integers(-5, largest, 30_000) for _ in range(columns)]
    vertex_of_corner, masks = objfile.unmerge_corners(indices)
    faces, *theirs = unmerge_faces(*(index.reshape(-1, 3) for index in indices))
    assert np.array_equal(vertex_of_corner, faces.ravel())
    assert len(masks) == len(theirs) and all(np.array_equal(a, b) for a, b in zip(masks, theirs))


@pytest.mark.parametrize("name", ["full corners", "mixed polygons", "mixed corner forms", "crlf",
                                  "a two-corner face skipped", "interleaved parts",
                                  "a material used twice apart", "corner forms differ by part"])
def test_a_file_read_a_few_lines_at_a_time_reads_the_same(tmp_path, monkeypatch, name):
    """Steps of two lines (or one long one): what one step learns (the corner form, the
    numbers a line) carries to the next."""
    text, files = MATERIALS[name] if name in MATERIALS else (PLAIN[name], {})
    path = _write(tmp_path, name, text, files)
    whole = objfile.read_obj(path.read_bytes())
    monkeypatch.setattr(objfile, "READ_LINES", 2)
    monkeypatch.setattr(objfile, "STEP_BYTES", 12)
    stepped = objfile.read_obj(path.read_bytes())
    assert [p.material for p in whole.parts] == [p.material for p in stepped.parts]
    for one, other in zip(whole.parts, stepped.parts):
        for a, b in zip((one.vertices, one.faces, one.uvs, one.normals),
                        (other.vertices, other.faces, other.uvs, other.normals)):
            assert (a is None and b is None) or np.array_equal(a, b)
    assert_same_asset(reading.load(path), reading._load_trimesh(path, "obj"), tmp_path)
