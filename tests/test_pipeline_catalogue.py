"""The catalogue runner: OpenSCAD parameter sets in, checked variants, manifest and index out;
resume, failures, parallel processes, a Dask cluster, STEP."""

import hashlib
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("cadquery")

from pipeline import tol  # noqa: E402
from pipeline.build import build, export  # noqa: E402
from pipeline.catalogue import (INDEX_NAME, MANIFEST_NAME, RECORD_NAME, CatalogueError, parse_formats,  # noqa: E402
                                plan_catalogue, read_parameter_sets, run_catalogue, slugify)
from pipeline.params import ParameterError  # noqa: E402
from SARWorkbench.io import load  # noqa: E402
from SARWorkbench.io.units import asset_points  # noqa: E402
from SARWorkbench.ops.watertight import check_mesh  # noqa: E402

DATA = Path(__file__).parent / "data" / "corpus"
CHAIR = DATA / "chair2" / "chair2.obj"

STOOL_SETS = {"fileFormatVersion": "1", "parameterSets": {
    "small": {"width": "320", "depth": 330},
    "bar stool": {"height": "780"},
    "base": {},
}}

#: What the issue shows for every variant in manifest.json.
VARIANT_KEYS = {"name", "parameters", "files", "size", "watertight", "deviation_mm"}


def write_json(path, data):
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return path


def sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def stool_catalogue(tmp_path_factory):
    """A stool catalogue made once: its folder, manifest and the progress events."""
    folder = tmp_path_factory.mktemp("stools")
    sets = read_parameter_sets(write_json(folder.parent / "stool-sets.json", STOOL_SETS))
    events = []
    manifest = run_catalogue("stool", sets, folder / "out", formats="stl,glb",
                             progress=lambda event, **data: events.append((event, data)))
    return folder / "out", manifest, events, sets


# ------------------------------------------------------------------ parameter sets

def test_reads_openscad_parameter_sets(tmp_path):
    path = write_json(tmp_path / "sets.json", STOOL_SETS)
    sets = read_parameter_sets(path)
    assert list(sets) == ["small", "bar stool", "base"]  # file order
    assert sets["small"] == {"width": "320", "depth": 330}
    assert read_parameter_sets(path, "base") == {"base": {}}
    with pytest.raises(CatalogueError, match=r"has no parameter set 'huge' \(sets: small, bar stool, base\)"):
        read_parameter_sets(path, "huge")


@pytest.mark.parametrize("content, message", [
    ("{not json", "not valid JSON: Expecting property name enclosed in double quotes at line 1 column 2"),
    ("[]", "expected OpenSCAD parameter sets"),
    ({"parameterSets": []}, "expected OpenSCAD parameter sets"),
    ({"fileFormatVersion": "1", "parameterSets": {}}, "parameterSets is empty"),
    ({"fileFormatVersion": "2", "parameterSets": {"a": {}}}, "fileFormatVersion '2' is not supported"),
    ({"parameterSets": {"a": 3}}, "parameter set 'a' must be an object of name: value, got int"),
])
def test_malformed_parameter_sets_are_refused_in_one_line(tmp_path, content, message):
    path = write_json(tmp_path / "sets.json", content)
    with pytest.raises(CatalogueError) as info:
        read_parameter_sets(path)
    assert message in str(info.value) and "\n" not in str(info.value)
    with pytest.raises(CatalogueError, match="no such parameter file"):
        read_parameter_sets(tmp_path / "missing.json")


def test_formats_and_names():
    assert parse_formats("STL, glb,stl,.stp") == ("stl", "glb", "step")
    with pytest.raises(CatalogueError, match=r"unknown output format 'dwg' \(use stl, glb, obj, 3mf, ply, step\)"):
        parse_formats("stl,dwg")
    assert slugify("bar stool / 780") == "bar-stool-780"
    assert slugify("***") == "variant"


@pytest.mark.parametrize("source, sets, formats, message", [
    ("sofaa", {"a": {}}, "stl", "unknown family 'sofaa' (families: "),
    ("stool", {"a": {"colour": "red"}}, "stl", "set 'a': stool has no parameter 'colour'"),
    ("stool", {"a": {"width": 5000}}, "stl", "set 'a': width 5000 is out of range: allowed 300..600 mm"),
    ("stool", {"a": {}}, "stl,dwg", "unknown output format 'dwg'"),
    (str(CHAIR), {"a": {}}, "step", "step output needs a STEP input"),
    (str(CHAIR), {"a": {"shelves": 3}}, "stl", "set 'a': a model file (it takes width, depth and height) has no parameter 'shelves'"),
    (str(CHAIR), {"a": {"width": "-3"}}, "stl", "set 'a': width must be a positive size, got '-3'"),
    (str(CHAIR), {"a": {"width": True}}, "stl", "set 'a': width must be a number, got True"),
    ("stool", {"a": {"width": True}}, "stl", "set 'a': width must be a number, got true"),
    ("stool", {"a": {"width": [1]}}, "stl", "set 'a': width must be a number, got [1]"),
    ("missing.obj", {"a": {}}, "stl", "no such file: missing.obj"),
])
def test_bad_input_is_refused_before_anything_is_written(tmp_path, source, sets, formats, message):
    out = tmp_path / "out"
    with pytest.raises(ParameterError) as info:
        run_catalogue(source, sets, out, formats=formats, strict=True)
    assert message in str(info.value) and "\n" not in str(info.value)
    assert not out.exists()


def test_design_options_the_source_lacks_make_the_variant_approximate():
    sets = {"a": {"width": "350", "label": "Oslo", "legs": "true", "$fn": 64}, "b": {"colour": "[1, 0, 0]"},
            "c": {"height": 500}}
    plan = plan_catalogue("stool", sets, "stl")
    # label and OpenSCAD's $ variables are no parameters: neither ignored nor approximate
    assert plan.ignored == {"legs": ["a"], "colour": ["b"]} and plan.rejected == {}
    assert [v.parameters for v in plan.variants] == [{"width": 350.0}, {}, {"height": 500.0}]
    assert [v.approximate for v in plan.variants] == [
        'stool has no design option legs = "true": made without it',
        'stool has no design option colour = "[1, 0, 0]": made without it', None]
    plan = plan_catalogue(str(CHAIR), {"a": {"width": 80, "label": "x", "depth": None}}, "stl", up="y")
    assert plan.ignored == {} and plan.variants[0].size == (80.0, None, None) and not plan.variants[0].approximate


def test_every_set_is_checked_and_a_bad_one_is_named_and_skipped():
    sets = {"big": {"width": "3200"}, "unit": {"width": "2400mm"}, "typo": {"widht": "2000"},
            "ok": {"width": "2000"}, "shelfs": {"shelfs": 2}}
    plan = plan_catalogue("sofa", sets, "stl")
    assert [v.name for v in plan.variants] == ["ok", "shelfs"]  # sofa has no shelves: a design option
    assert plan.rejected == {
        "big": "set 'big': width 3200 is out of range: allowed 1800..3000 mm",
        "unit": "set 'unit': width must be a number, got '2400mm' (write the number alone: width is in mm)",
        "typo": "set 'typo': unknown parameter 'widht': did you mean 'width'? (--ignore-unknown makes it "
                "anyway, without it)"}
    # a misspelt name is refused for a family that has the parameter it resembles
    plan = plan_catalogue("bookcase", {"a": {"shelfs": 2}, "b": {}}, "stl")
    assert plan.rejected == {"a": "set 'a': unknown parameter 'shelfs': did you mean 'shelves'? "
                                  "(--ignore-unknown makes it anyway, without it)"}
    plan = plan_catalogue("bookcase", {"a": {"shelfs": 2}}, "stl", ignore_unknown=True)
    assert plan.variants[0].approximate == "bookcase has no design option shelfs = 2: made without it"
    with pytest.raises(ParameterError, match="^no parameter set can be made: set 'a': width 9 is out of range"):
        plan_catalogue("bookcase", {"a": {"width": 9}}, "stl")


def test_a_catalogue_makes_the_good_sets_reports_the_bad_and_cleans_up_removed_ones(tmp_path):
    out = tmp_path / "out"
    sets = {"small": {"width": 320}, "big": {"width": "5000"}, "legs": {"legs": 5}, "gone": {"height": 500}}
    manifest = run_catalogue("stool", sets, out, formats="stl", thumbnails=False, truth=False)
    assert manifest["rejected"] == [{"name": "big", "error": "set 'big': width 5000 is out of range: allowed 300..600 mm"}]
    by_name = {v["name"]: v for v in manifest["variants"]}
    assert list(by_name) == ["small", "legs", "gone"] and manifest["num_failed"] == 0
    assert by_name["small"]["status"] == "ok" and by_name["legs"]["status"] == "approximate"
    assert by_name["legs"]["approximate"] == "stool has no design option legs = 5: made without it"
    assert manifest["num_approximate"] == 1 and "width 5000 is out of range" in (out / INDEX_NAME).read_text()
    assert (out / "gone" / RECORD_NAME).is_file() and not (out / "big").exists()
    # the rerun without "gone": its folder goes, the made variants (approximate too) are up to date
    del sets["gone"]
    manifest = run_catalogue("stool", sets, out, formats="stl", thumbnails=False, truth=False)
    assert manifest["removed"] == ["gone"] and not (out / "gone").exists()
    assert manifest["num_skipped"] == 2 and [v["name"] for v in manifest["variants"]] == ["small", "legs"]


# ------------------------------------------------------------------ a family catalogue

def test_manifest_has_the_shape_the_issue_shows(stool_catalogue):
    out, manifest, _, _ = stool_catalogue
    assert json.loads((out / MANIFEST_NAME).read_text(encoding="utf-8")) == manifest
    assert manifest["num_variants"] == 3 and manifest["num_failed"] == 0
    by_name = {v["name"]: v for v in manifest["variants"]}
    assert list(by_name) == ["small", "bar stool", "base"]
    expected = {"small": [320, 330, 450], "bar stool": [400, 400, 780], "base": [400, 400, 450]}
    for name, v in by_name.items():
        assert VARIANT_KEYS <= set(v)
        assert v["status"] == "ok" and v["error"] is None
        assert v["size"] == pytest.approx(expected[name], abs=1e-6)
        assert v["watertight"] is True
        if name == "base":  # the sampled truth check takes the two sets farthest from the base
            assert v["deviation_mm"] is None and v["truth_checked"] is False
        else:
            assert 0 <= v["deviation_mm"] <= tol.TRUTH_TOLERANCE_MM and v["truth_checked"] is True
        assert set(v["files"]) == {"stl", "glb"}
        for path in v["files"].values():
            assert (out / path).is_file() and not Path(path).is_absolute()
    assert manifest["truth"]["mode"] == "sample" and manifest["truth"]["checked"] == ["small", "bar stool"]
    assert by_name["small"]["parameters"] == {"width": 320.0, "depth": 330.0}
    assert by_name["bar stool"]["files"]["stl"] == "bar-stool/bar-stool.stl"


def test_variant_files_are_watertight_and_the_base_resized(stool_catalogue):
    out, manifest, _, _ = stool_catalogue
    [base] = manifest["bases"]
    for v in manifest["variants"]:
        for fmt, path in v["files"].items():
            asset = load(out / path)
            assert check_mesh(asset.mesh)["is_watertight"], (v["name"], fmt)
            # the same triangles as the base build: resized, never rebuilt
            assert asset.mesh.num_faces == base["triangles"]
            # in mm, z up: a GLB holds metres, y up, as its specification says
            extent = np.ptp(asset_points(asset, "mm", "z"), axis=0)
            assert extent == pytest.approx(v["size"], abs=1e-3)


def test_index_page_shows_one_card_per_variant_without_a_server(stool_catalogue):
    out, manifest, _, _ = stool_catalogue
    page = (out / INDEX_NAME).read_text(encoding="utf-8")
    assert page.count('<div class="card">') == 3
    assert "http://" not in page and "https://" not in page and "<script" not in page
    for v in manifest["variants"]:
        assert f'src="{v["thumbnail"]}"' in page
        png = (out / v["thumbnail"]).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        from PIL import Image

        with Image.open(out / v["thumbnail"]) as image:
            assert image.size == (320, 240)
            assert len(set(image.convert("L").getdata())) > 10  # a picture, not a blank
    assert "watertight" in page and "deviation from the rebuilt truth" in page


def test_progress_reports_every_variant(stool_catalogue):
    _, _, events, _ = stool_catalogue
    assert events[0] == ("start", {"total": 3, "skipped": 0})
    done = [data["record"]["name"] for event, data in events[1:] if event == "variant"]
    assert sorted(done) == ["bar stool", "base", "small"]


def test_resume_skips_what_is_up_to_date_and_remakes_the_rest(stool_catalogue, tmp_path):
    source, _, _, sets = stool_catalogue
    out = tmp_path / "out"
    shutil.copytree(source, out)
    before = {p: sha(p) for p in out.rglob("*.stl")}
    manifest = run_catalogue("stool", sets, out, formats="stl,glb")
    assert manifest["num_skipped"] == 3
    assert {p: sha(p) for p in out.rglob("*.stl")} == before

    changed = dict(sets, small={"width": "340", "depth": 330})   # a new size for one set
    (out / "base" / "base.glb").write_bytes(b"broken")          # a damaged output
    events = []
    manifest = run_catalogue("stool", changed, out, formats="stl,glb",
                             progress=lambda event, **data: events.append((event, data)))
    remade = sorted(d["record"]["name"] for e, d in events if e == "variant" and not d["skipped"])
    assert remade == ["base", "small"]
    assert manifest["num_skipped"] == 1
    small = next(v for v in manifest["variants"] if v["name"] == "small")
    assert small["size"][0] == pytest.approx(340)
    assert load(out / "base" / "base.glb").mesh.num_faces > 0
    assert not list(out.rglob(".*.tmp"))  # atomic writes leave no temporaries


def test_a_run_of_some_sets_keeps_the_others_in_the_manifest(stool_catalogue, tmp_path):
    source, _, _, sets = stool_catalogue
    out = tmp_path / "out"
    shutil.copytree(source, out)
    manifest = run_catalogue("stool", {"small": sets["small"]}, out, formats="stl,glb", keep_others=True)
    assert [v["name"] for v in manifest["variants"]] == ["small", "bar stool", "base"]
    assert manifest["num_skipped"] == 1 and manifest["num_made"] == 0
    alone = run_catalogue("stool", {"small": sets["small"]}, out, formats="stl,glb")
    assert [v["name"] for v in alone["variants"]] == ["small"]


# ------------------------------------------------------------------ a model file

def test_a_model_file_with_one_unreachable_size(tmp_path):
    """A non-watertight asset-store OBJ (Y up): reported as such, never made worse; one
    variant asks for less than the protected features take and fails alone."""
    sets = {"wide": {"width": 80}, "narrow": {"width": 30}, "tall": {"height": 120}}
    manifest = run_catalogue(CHAIR, sets, tmp_path / "out", formats="obj,glb", up="y")
    by_name = {v["name"]: v for v in manifest["variants"]}
    assert manifest["num_failed"] == 1 and manifest["unit"] == "mm"  # an OBJ states none: mm assumed
    narrow = by_name["narrow"]
    assert narrow["status"] == "failed" and narrow["error_kind"] == "unreachable"
    assert narrow["error"].startswith("cannot make the width 30 mm: it must stay above")
    assert narrow["files"] == {} and not (tmp_path / "out" / "narrow" / "narrow.obj").exists()
    [base] = manifest["bases"]
    for name in ("wide", "tall"):
        v = by_name[name]
        assert v["status"] == "ok" and v["deviation_mm"] is None  # no truth for a file
        assert v["watertight"] == base["watertight"]
        if not base["watertight"]:
            assert "no worse" in v["note"]
        assert (tmp_path / "out" / name / f"{name}.mtl").is_file()  # materials come along
    assert by_name["wide"]["size"][0] == pytest.approx(80)
    assert by_name["tall"]["size"][1] == pytest.approx(120)  # --up y: height is y


# ------------------------------------------------------------------ scale

def comparable(manifest):
    return [(v["name"], v["status"], v["size"], v["watertight"], v["deviation_mm"], v["files"])
            for v in manifest["variants"]]


@pytest.mark.slow
def test_two_processes_make_the_same_catalogue(stool_catalogue, tmp_path):
    source, manifest, _, sets = stool_catalogue
    parallel = run_catalogue("stool", sets, tmp_path / "out", formats="stl,glb", jobs=2)
    assert comparable(parallel) == comparable(manifest)
    for v in manifest["variants"]:
        assert sha(tmp_path / "out" / v["files"]["stl"]) == sha(source / v["files"]["stl"])


@pytest.mark.slow
def test_a_dask_cluster_makes_the_same_catalogue(stool_catalogue, tmp_path):
    distributed = pytest.importorskip("distributed")
    _, manifest, _, sets = stool_catalogue
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        remote = run_catalogue("stool", sets, tmp_path / "out", formats="stl,glb",
                               scheduler=cluster.scheduler_address)
    assert comparable(remote) == comparable(manifest)
    assert (tmp_path / "out" / INDEX_NAME).is_file()


# ------------------------------------------------------------------ exact solids

def freecad_available():
    try:
        from SARWorkbench.brep.freecad_env import is_available
    except ImportError:
        return False
    return is_available()


needs_freecad = pytest.mark.skipif(not freecad_available(), reason="STEP variants need FreeCAD's Part")


@pytest.mark.slow
@pytest.mark.freecad
@needs_freecad
def test_step_variants_of_a_family_match_the_rebuilt_truth(tmp_path):
    sets = {"wide": {"width": 560, "height": 500}}
    manifest = run_catalogue("stool", sets, tmp_path / "out", formats="step,stl")
    [v] = manifest["variants"]
    assert v["status"] == "ok", v["error"]
    assert v["step_deviation_mm"] <= tol.TRUTH_TOLERANCE_MM
    assert v["deviation_mm"] <= tol.TRUTH_TOLERANCE_MM
    assert "1 solid(s)" in v["step_report"]


@pytest.mark.slow
@pytest.mark.freecad
@needs_freecad
def test_a_step_only_catalogue_checks_the_solids_it_writes(tmp_path):
    sets = {"wide": {"width": 560, "height": 500}, "small": {"width": 330, "depth": 340}}
    manifest = run_catalogue("stool", sets, tmp_path / "out", formats="step", truth="all")
    for v in manifest["variants"]:
        assert v["status"] == "ok", v["error"]
        assert v["watertight"] is True  # OCC's check of the solid written (no mesh is written)
        assert v["deviation_mm"] is None and v["step_deviation_mm"] <= tol.TRUTH_TOLERANCE_MM
        assert set(v["files"]) == {"step"}
        solid = load(tmp_path / "out" / v["files"]["step"]).mesh
        assert np.ptp(solid.vertices, axis=0) == pytest.approx(v["size"], abs=1e-3)


@pytest.mark.slow
@pytest.mark.freecad
@needs_freecad
def test_a_step_file_catalogue(tmp_path):
    step = export(build("bench"), tmp_path / "bench.step")
    manifest = run_catalogue(step, {"long": {"width": 1800}}, tmp_path / "out", formats="step,glb")
    [v] = manifest["variants"]
    assert v["status"] == "ok", v["error"]
    assert manifest["unit"] == "mm"
    assert v["size"][0] == pytest.approx(1800)
    assert load(tmp_path / "out" / v["files"]["step"]).mesh.num_faces > 0
    assert v["watertight"] is True


def test_the_truth_check_samples_the_sets_farthest_from_their_base():
    # the stool's base is 400 x 400 x 450; "c" has another form, so another base
    sets = {"near": {"width": 410}, "far": {"width": 600, "height": 700}, "shrunk": {"depth": 300},
            "c": {"width": 420, "leg_size": 30}, "same": {}}
    plan = plan_catalogue("stool", sets)
    assert plan.truth == "sample"
    # the farthest of each base first, then the next farthest: "far", "c", then "shrunk"
    assert [v.name for v in plan.variants if v.truth] == ["far", "c"]
    assert [v.name for v in plan_catalogue("stool", sets).variants if v.truth] == ["far", "c"]
    one_base = {k: v for k, v in sets.items() if k != "c"}
    assert [v.name for v in plan_catalogue("stool", one_base).variants if v.truth] == ["far", "shrunk"]
    assert all(v.truth for v in plan_catalogue("stool", sets, truth="all").variants)
    assert not any(v.truth for v in plan_catalogue("stool", sets, truth="none").variants)
    assert not any(v.truth for v in plan_catalogue("stool", sets, truth=False).variants)
    # whether a set is checked is part of what made its files: a rerun with --truth all remakes it
    digests = {v.name: v.digest for v in plan.variants}
    checked_all = {v.name: v.digest for v in plan_catalogue("stool", sets, truth="all").variants}
    assert digests["far"] == checked_all["far"] and digests["near"] != checked_all["near"]
    with pytest.raises(CatalogueError, match="truth must be one of sample, all, none"):
        plan_catalogue("stool", sets, truth="some")


def test_planning_builds_nothing_and_groups_forms():
    sets = {"a": {"width": 320}, "b": {"width": 340}, "c": {"width": 340, "leg_size": 30}}
    plan = plan_catalogue("stool", sets)
    assert len(plan.forms) == 2  # one base per form: a and b share one
    assert len({v.digest for v in plan.variants}) == 3
    assert plan.variants[0].base_key == plan.variants[1].base_key != plan.variants[2].base_key


def test_a_form_that_cannot_be_built_fails_only_its_variants(tmp_path, monkeypatch):
    from pipeline.families import FAMILIES

    family = FAMILIES["armrest"]
    original = family.build

    def fragile(values):
        if values["roll_radius"] == 41:
            raise ValueError("fillet failed")
        return original(values)

    monkeypatch.setitem(FAMILIES, "armrest", type(family)(family.name, family.description,
                                                          family.parameters, fragile, family.scaling))
    sets = {"fine": {"width": 200}, "broken": {"width": 200, "roll_radius": 41}}
    manifest = run_catalogue("armrest", sets, tmp_path / "out", formats="stl", truth=False)
    by_name = {v["name"]: v for v in manifest["variants"]}
    assert by_name["fine"]["status"] == "ok"
    assert by_name["broken"]["status"] == "failed"
    assert by_name["broken"]["error"] == "the base model could not be built: ValueError: fillet failed"


def test_the_variant_check_is_check_mesh_at_manifold3d_cost():
    """The check of a variant reuses the base's weld and edge counts only where the resize
    provably kept them: it says what the full check says, for a family and a model file, and
    falls back to the full check where two positions come together or a triangle changes."""
    from SARWorkbench.core import Mesh, analyze, resize
    from SARWorkbench.ops.watertight import ResizedMeshChecker

    from pipeline.build import tessellate

    for mesh in (tessellate(build("stool")), load(CHAIR).mesh):
        checker = ResizedMeshChecker(mesh)
        assert checker.report == check_mesh(mesh)
        analysis = analyze(mesh)
        for scale in ((1.4, 0.9, 1.1), (0.95, 1.3, 0.9)):
            variant = resize(mesh, analysis, analysis.extents * np.array(scale), anchor="min")
            assert checker.check(variant) == check_mesh(variant)
        assert checker.num_full_checks == 0
    # one corner of a triangle moved onto another: two positions meet, the weld changes
    vertices = mesh.vertices.copy()
    vertices[mesh.faces[0, 1]] = vertices[mesh.faces[0, 0]]
    squashed = mesh.replace(vertices=vertices)
    assert checker.check(squashed) == check_mesh(squashed)
    assert checker.num_full_checks == 1
    reversed_faces = Mesh(mesh.vertices, mesh.faces[:, ::-1])
    assert checker.check(reversed_faces) == check_mesh(reversed_faces)
    assert checker.num_full_checks == 2


def test_a_variant_is_measured_against_the_truth_its_caller_rebuilt():
    """With workers, the parent rebuilds the truth (cadquery is loaded there) and sends it: the
    variant is measured against what it is given, and fails with the rebuild's own error."""
    from pipeline.build import tessellate
    from pipeline.catalogue import make_variant, prepare_bases, rebuilt_truth

    plan = plan_catalogue("stool", {"wide": {"width": 400}}, formats="stl", truth="all")
    [base] = prepare_bases(plan).values()
    [variant] = plan.variants
    own, _ = make_variant(base, variant, plan.formats)
    given, _ = make_variant(base, variant, plan.formats, rebuilt=rebuilt_truth(base, variant))
    assert given["deviation_mm"] == own["deviation_mm"] <= tol.TRUTH_TOLERANCE_MM
    # a truth 30 mm taller than the variant: the deviation says it is not this variant's
    taller = tessellate(build("stool", {**variant.values, "height": variant.values["height"] + 30}))
    record, _ = make_variant(base, variant, plan.formats, rebuilt=taller)
    assert 5 < record["deviation_mm"] <= 30 + 1e-6
    record, files = make_variant(base, variant, plan.formats, rebuilt=ValueError("no such leg"))
    assert record["status"] == "failed" and files == {}
    assert record["error"] == "internal error: ValueError: no such leg"
