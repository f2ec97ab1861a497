"""Parametric families: declared parameters, valid watertight builds at defaults and extremes,
exports that read back, and ground truth (resize of the base build vs the family rebuilt)."""

import functools

import numpy as np
import pytest

cq = pytest.importorskip("cadquery")

from pipeline import tol  # noqa: E402
from pipeline.build import FORMATS, build, export, get_family, output_format, tessellate  # noqa: E402
from pipeline.families import FAMILIES  # noqa: E402
from pipeline.families.parts import exact_bounds  # noqa: E402
from pipeline.openscad import UNDEF  # noqa: E402
from pipeline.params import SIZE_NAMES, Parameter, ParameterError, parse_assignments  # noqa: E402
from pipeline.truth import ground_truth  # noqa: E402
from SARWorkbench.core import analyze  # noqa: E402
from SARWorkbench.ops.watertight import check_mesh  # noqa: E402

NAMES = list(FAMILIES)


def extremes(family, which):
    """Every parameter at its default, its minimum or its maximum."""
    pick = {"defaults": lambda p: p.default, "min": lambda p: p.min, "max": lambda p: p.max}[which]
    return {p.name: pick(p) for p in family.parameters}


@functools.lru_cache(maxsize=None)
def built(name, which):
    family = FAMILIES[name]
    values = extremes(family, which)
    solid = build(family, values)
    return values, solid, tessellate(solid)


def assert_all_valid(*solids):
    for solid in solids:
        assert solid.isValid()
        assert len(solid.Solids()) == 1


def parts_of(name, values):
    """How many separate solids a build has: one, or an assembly family's parts."""
    family = FAMILIES[name]
    return len(family.parts(values)) if family.is_assembly else 1


def test_at_least_six_real_families():
    assert len(FAMILIES) >= 6
    for name in ("stool", "bench", "table", "sofa", "bookcase", "sideboard", "cabinet"):
        assert name in FAMILIES


@pytest.mark.parametrize("name", NAMES)
def test_parameters_are_declared_like_the_customizer(name):
    family = FAMILIES[name]
    assert family.description and "\n" not in family.description
    assert [p.name for p in family.parameters[:3]] == list(SIZE_NAMES)
    for p in family.parameters:
        data = p.to_dict()
        assert set(data) >= {"default", "unit", "min", "max", "description"}
        assert p.min <= p.default <= p.max and p.min < p.max
        assert p.description and "\n" not in p.description
        assert p.unit in ("mm", "count", "ratio")
    for name_ in SIZE_NAMES:
        assert family.parameter(name_).unit == "mm"
    # the rule that makes the rebuilt family the truth is spelled out, axis by axis
    for word in ("width", "depth", "height"):
        assert word in family.scaling


@pytest.mark.parametrize("which", ["defaults", "min", "max"])
@pytest.mark.parametrize("name", NAMES)
def test_builds_one_valid_watertight_solid(name, which):
    values, solid, mesh = built(name, which)
    if FAMILIES[name].is_assembly:  # separate boards, each its own valid solid
        assert solid.isValid() and len(solid.Solids()) == parts_of(name, values) > 1
        assert_all_valid(*solid.Solids())
    else:
        assert_all_valid(solid)
    lo, hi = exact_bounds(solid)
    # the contract: minimum corner at the origin, size exactly (width, depth, height)
    assert lo == pytest.approx((0, 0, 0), abs=1e-6)
    assert hi == pytest.approx([values[n] for n in SIZE_NAMES], abs=1e-6)
    np.testing.assert_allclose(np.ptp(mesh.vertices, axis=0), hi, atol=1e-6)
    report = check_mesh(mesh)
    assert report["is_watertight"], report
    assert report["num_parts"] == parts_of(name, values)  # fused, or the assembly's parts: nothing floats
    assert report["volume"] == pytest.approx(solid.Volume(), rel=2e-3)


def test_resolve_fills_defaults_and_parses_strings():
    family = get_family("bookcase")
    values = family.resolve({"width": "1000", "shelves": "5"})
    assert values["width"] == 1000.0 and values["shelves"] == 5 and isinstance(values["shelves"], int)
    assert values["depth"] == family.parameter("depth").default


@pytest.mark.parametrize("given, message", [
    ({"colour": "red"}, "bookcase has no parameter 'colour' (parameters: width, depth"),
    ({"width": "5000"}, "bookcase: width 5000 is out of range: allowed 400..1200 mm"),
    ({"width": "wide"}, "bookcase: width must be a number, got 'wide'"),
    ({"width": "nan"}, "must be a finite number"),
    ({"width": True}, "must be a number"),
    ({"shelves": "2.5"}, "bookcase: shelves must be a whole number, got 2.5"),
    ({"shelves": 9}, "bookcase: shelves 9 is out of range: allowed 1..6"),
])
def test_bad_parameters_are_refused_with_the_allowed_range(given, message):
    with pytest.raises(ParameterError, match=None) as info:
        get_family("bookcase").resolve(given, strict=True)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_names_the_family_does_not_have_are_ignored_unless_strict():
    # a Customizer file's label, flag and colour, as OpenSCAD's -D or a parameter file gives them
    family = get_family("bookcase")
    given = {"width": "1000", "label": "Oslo", "show_back": True, "colour": [0.5, 0.5, 0.5]}
    values = family.resolve(given)
    assert values["width"] == 1000.0 and "label" not in values
    assert family.unknown_names(given) == ["label", "show_back", "colour"]
    # undef (or JSON null) keeps the default
    assert family.resolve({"width": None, "depth": UNDEF}) == family.defaults


@pytest.mark.parametrize("given, message", [
    ({"width": [500]}, "bookcase: width must be a number, got [500]"),
    ({"width": True}, "bookcase: width must be a number, got true"),
    ({"width": {"a": 1}}, "bookcase: width must be a number, got an object"),
])
def test_openscad_values_that_are_no_number_are_refused_for_a_number(given, message):
    with pytest.raises(ParameterError) as info:
        get_family("bookcase").resolve(given)
    assert str(info.value) == message


def test_unknown_family_lists_the_known_ones():
    with pytest.raises(ParameterError, match="unknown family 'sofaa' .families: armrest, bed, bench"):
        get_family("sofaa")


def test_assignments_and_bad_declarations():
    assert parse_assignments(["width=1500", " height = 450 "]) == {"width": 1500.0, "height": 450.0}
    # OpenSCAD's literals and arithmetic, as `openscad -D` takes them (tests/test_openscad.py
    # checks the same values against the real binary)
    assert parse_assignments(['width="1500"', "depth=400+100", "height=500;", "legs=true",
                              "colour=[1, 0, 0]", "shelves=undef"]) == {
        "width": "1500", "depth": 500.0, "height": 500.0, "legs": True, "colour": [1.0, 0.0, 0.0],
        "shelves": UNDEF}
    values = get_family("bookcase").resolve(parse_assignments(['width="1000"', "depth=250+50;"]))
    assert (values["width"], values["depth"]) == (1000.0, 300.0)
    for bad in (["width"], ["=3"], ["width="]):
        with pytest.raises(ParameterError, match="-D wants name=value"):
            parse_assignments(bad)
    with pytest.raises(ParameterError, match="given twice"):
        parse_assignments(["width=1", "width=2"])
    with pytest.raises(ParameterError, match=r"^-D width=4OO: unexpected 'O' at character 2 of the value$"):
        parse_assignments(["width=4OO"])
    with pytest.raises(ParameterError, match=r"'2w' is not a parameter name"):
        parse_assignments(["2w=3"])
    with pytest.raises(ValueError, match="outside"):
        Parameter("width", 10, 20, 30, "too small a default")


def read_back(path):
    """Extents of a written file, and whether its mesh is watertight (None for solids)."""
    kind = output_format(path)
    if kind == "brep":
        shape = cq.Shape.importBrep(str(path))
        assert_all_valid(shape)
        lo, hi = exact_bounds(shape)
        return tuple(np.subtract(hi, lo)), None
    from SARWorkbench.io import load

    from SARWorkbench.io.units import asset_points

    asset = load(path)
    v = asset_points(asset, "mm", "z")[np.unique(asset.mesh.faces)]  # a GLB holds metres, y up
    return tuple(np.ptp(v, axis=0)), check_mesh(asset.mesh)["is_watertight"]


@pytest.mark.parametrize("fmt", [f for f in FORMATS if f != "stp"])
def test_export_round_trip(fmt, tmp_path):
    values, solid, mesh = built("stool", "defaults")
    path = export(solid, tmp_path / f"stool.{fmt}", mesh=mesh)
    assert path.is_file() and path.stat().st_size > 0
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temporaries left
    extents, watertight = read_back(path)
    # STEP is re-tessellated on reading (to 0.1 mm), meshes come back as written
    assert extents == pytest.approx([values[n] for n in SIZE_NAMES], abs=0.11 if fmt == "step" else 1e-3)
    assert watertight in (None, True)


def test_export_refuses_unknown_formats_and_missing_folders(tmp_path):
    _, solid, _ = built("stool", "defaults")
    with pytest.raises(ParameterError, match=r"unknown format \.dwg \(use one of step, stp, brep, stl"):
        export(solid, tmp_path / "stool.dwg")
    with pytest.raises(ParameterError, match="does not exist"):
        export(solid, tmp_path / "missing" / "stool.stl")
    assert list(tmp_path.iterdir()) == []


def test_the_engine_finds_the_runs_each_family_declares():
    """The rule in each family's docstring, seen by the engine on its default build."""
    def active(name, axis):
        _, _, mesh = built(name, "defaults")
        return [s.length for s in analyze(mesh).axis(axis).runs("grow")]

    sofa = FAMILIES["sofa"].defaults
    runs = active("sofa", "x")
    assert len(runs) == sofa["cushions"] and np.ptp(runs) < 1e-6   # one per cushion, equal
    assert len(active("sofa", "z")) == 1                            # the back above the arms
    shelves = FAMILIES["bookcase"].defaults["shelves"]
    runs = active("bookcase", "z")
    assert len(runs) == shelves + 1 and np.ptp(runs) < 1e-6         # the openings, equal
    runs = active("sideboard", "x")
    assert len(runs) == 2 * FAMILIES["sideboard"].defaults["doors"] and np.ptp(runs) < 1e-3  # knobs centred
    runs = active("stool", "z")
    position = FAMILIES["stool"].defaults["stretcher_position"]
    assert len(runs) == 2 and runs[0] / sum(runs) == pytest.approx(position)


#: One target per family that changes all three sizes at once, towards their extremes.
def combined_target(family):
    p = {q.name: q for q in family.parameters}
    return {"width": p["width"].max, "depth": p["depth"].min, "height": p["height"].max}


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_ground_truth_sar_is_near_zero_naive_is_not(name):
    family = FAMILIES[name]
    [row] = ground_truth(family, [combined_target(family)], methods=("sar", "naive"), samples=30_000)
    assert row["sar"] <= tol.TRUTH_TOLERANCE_MM, row
    assert row["naive"] > 2.0, row  # naive scaling squashes knobs, legs and rounded edges


@pytest.mark.slow
@pytest.mark.parametrize("name", ["bench", "sofa"])
def test_ground_truth_holds_for_other_forms(name):
    """The base is the family at its default sizes with the set's other parameters."""
    family = FAMILIES[name]
    form = {p.name: p.max for p in family.parameters if p.name not in SIZE_NAMES}
    [row] = ground_truth(family, [combined_target(family)], form=form, methods=("sar",), samples=30_000)
    assert row["sar"] <= tol.TRUTH_TOLERANCE_MM, row
