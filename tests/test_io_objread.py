"""The numpy OBJ reader (io.objfile.read_plain_obj): every file it reads gives the asset
trimesh's reader gives (same part, vertices, faces, UVs, same bytes written back), every file it
does not read goes to trimesh as before, and bad files fail as they always did."""

import re
import subprocess
import sys

import numpy as np
import pytest

from SARWorkbench.io import meshfile, objfile
from SARWorkbench.io.meshfile import FileError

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
    "materials": "mtllib m.mtl\nusemtl wood\n" + SQUARE + "f 1 2 3\n",
    "usemtl without mtllib": "usemtl wood\n" + SQUARE + "f 1 2 3\nusemtl cloth\nf 1 3 4\n",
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


def _write(folder, name, text):
    path = folder / (re.sub(r"\W+", "_", name) + ".obj")
    if text is None:  # not UTF-8: trimesh guesses the encoding
        path.write_bytes(b"o Chaise \xe9t\xe9\n" + SQUARE.encode() + b"f 1 2 3\n")
    else:
        path.write_bytes(text.encode("utf-8"))
    return path


def assert_same_asset(ours, theirs, folder):
    """Two assets of one file are the same: mesh, parts, unit, warnings, and what they write."""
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
    ours_normals = ours.scene._normals
    theirs_geometry = theirs.scene.geometry[theirs.parts[0].geometry]
    theirs_normals = theirs_geometry._cache.cache.get("vertex_normals")
    assert (ours_normals is None) == (theirs_normals is None)
    if ours_normals is not None:
        assert np.array_equal(ours_normals, theirs_normals)
    for ext in ("obj", "glb", "stl"):  # what each writes back, byte for byte
        written = {}
        for label, asset in (("ours", ours), ("theirs", theirs)):
            (folder / label).mkdir(exist_ok=True)
            out = folder / label / f"out.{ext}"  # one name: an OBJ names its MTL after itself
            meshfile.save(asset, asset.mesh, out)
            written[label] = out.read_bytes()
        assert written["ours"] == written["theirs"], ext


@pytest.mark.parametrize("name", sorted(PLAIN))
def test_plain_obj_reads_as_trimesh_reads_it(tmp_path, name):
    path = _write(tmp_path, name, PLAIN[name])
    assert objfile.read_plain_obj(path.read_bytes()) is not None, "left to trimesh"
    ours = meshfile.load(path)
    assert isinstance(ours.scene, meshfile.LazyScene)
    assert_same_asset(ours, meshfile._load_trimesh(path, "obj"), tmp_path)


@pytest.mark.parametrize("name", sorted(TRIMESH))
def test_other_obj_goes_to_trimesh_as_before(tmp_path, name):
    path = _write(tmp_path, name, TRIMESH[name])
    assert objfile.read_plain_obj(path.read_bytes()) is None
    try:
        theirs = meshfile._load_trimesh(path, "obj")
    except FileError as error:
        with pytest.raises(FileError) as raised:
            meshfile.load(path)
        assert str(raised.value) == str(error)
    else:
        ours = meshfile.load(path)
        assert not isinstance(ours.scene, meshfile.LazyScene)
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
    (SQUARE + "f 1 2 9\n", "out of bounds"),   # an index past the vertices: trimesh's words
    (SQUARE + "f 1 2 0\n", "line 5 uses index 0"),
    ("v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"),
])
def test_bad_obj_fails_in_one_line_as_before(tmp_path, text, words):
    path = tmp_path / "bad.obj"
    path.write_text(text)
    with pytest.raises(FileError) as raised:
        meshfile.load(path)
    message = str(raised.value)
    assert words in message and "\n" not in message and path.name in message


def imports_trimesh_to_copy(path, out):
    """Whether loading ``path`` and saving it as ``out`` (another process) imports trimesh."""
    code = ("import sys\nfrom SARWorkbench.io import meshfile\n"
            f"asset = meshfile.load({str(path)!r})\n"
            f"meshfile.save(asset, asset.mesh, {str(out)!r})\n"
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
    asset = meshfile.load(path)
    assert isinstance(asset.scene, meshfile.LazyScene)
    moved = asset.mesh.replace(vertices=asset.mesh.vertices * [2.0, 1.0, 1.0])
    (tmp_path / "plain").mkdir(), (tmp_path / "scene").mkdir()
    meshfile.save(asset, moved, tmp_path / "plain" / "out.obj")
    meshfile._write_scene(meshfile.scene_with(asset, moved), tmp_path / "scene" / "out.obj", "obj")
    for name in ("out.obj", "out.mtl"):
        assert (tmp_path / "plain" / name).read_bytes() == (tmp_path / "scene" / name).read_bytes(), name


def test_lazy_scene_pickles_with_its_normals(tmp_path):
    import pickle

    path = tmp_path / "n.obj"
    path.write_text(PLAIN["normal corners"])
    asset = meshfile.load(path)
    again = pickle.loads(pickle.dumps(asset))
    assert np.array_equal(again.scene._normals, asset.scene._normals)
    assert list(again.scene.geometry) == [asset.parts[0].geometry]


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
        ours = meshfile.load(path)
        if not isinstance(ours.scene, meshfile.LazyScene):
            left.append(source.name)
            continue
        assert_same_asset(ours, meshfile._load_trimesh(path, "obj"), folder)
    assert not left, f"left to trimesh: {left}"


@pytest.mark.corpus
def test_corpus_with_materials_is_left_to_trimesh(corpus):
    for source in _corpus_objs(corpus):
        assert objfile.read_plain_obj(source.read_bytes()) is None, source.name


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
        ours = meshfile.load(path)
        assert isinstance(ours.scene, meshfile.LazyScene), path.read_text()[:200]
        theirs = meshfile._load_trimesh(path, "obj")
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
                                  "a two-corner face skipped", "interleaved parts"])
def test_a_file_read_a_few_lines_at_a_time_reads_the_same(tmp_path, monkeypatch, name):
    """Steps of two lines (or one long one): what one step learns (the corner form, the
    numbers a line) carries to the next."""
    path = _write(tmp_path, name, PLAIN[name])
    whole = objfile.read_plain_obj(path.read_bytes())
    monkeypatch.setattr(objfile, "READ_LINES", 2)
    monkeypatch.setattr(objfile, "STEP_BYTES", 12)
    stepped = objfile.read_plain_obj(path.read_bytes())
    for a, b in zip((whole.vertices, whole.faces, whole.uvs, whole.normals),
                    (stepped.vertices, stepped.faces, stepped.uvs, stepped.normals)):
        assert (a is None and b is None) or np.array_equal(a, b)
    assert_same_asset(meshfile.load(path), meshfile._load_trimesh(path, "obj"), tmp_path)
