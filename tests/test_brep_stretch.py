"""The exact resize on the source's own faces across the catalogue's families: every axis
stretches without a cut, later axes carry the source's plans (equal to walking the solid again),
the source's BREP never changes, and a catalogue's STEP variants equal the cut-once ones."""

import numpy as np
import pytest

from tests.freecad_scripts.support import require_freecad

FreeCAD = require_freecad()

from SARWorkbench.brep import plans as brep_plans  # noqa: E402
from SARWorkbench.brep import resize as brep_resize  # noqa: E402
from SARWorkbench.brep import stretch as brep_stretch  # noqa: E402
from SARWorkbench.brep.analysis import analyze_shape, exact_bounds, to_frame  # noqa: E402
from SARWorkbench.brep.cells import CellResizer  # noqa: E402
from SARWorkbench.brep.stepfile import StepVariants, read_step  # noqa: E402
from tests.freecad_scripts import furniture  # noqa: E402

pytestmark = pytest.mark.freecad

#: As in test_brep_resize: far below what a wrong cut or a lost prism would make.
VOLUME_RTOL = 1e-9
#: Exact bounds of the two ways agree to rounding (both are the source's coordinates mapped).
BOUNDS_MM = 1e-7
#: Vertex coordinates across the stretched axis are the source's to rounding. (The boxes of
#: faces are not compared: a curved face's box is OCC's, padded by a few mm on a new face and
#: bounding the tessellation the analysis left on the source's; what the ranges decide, which
#: faces and edges only move and by how much, is compared exactly.)
COORDINATE_MM = 1e-9


def family_step(family, folder):
    from pipeline.build import build, export

    return export(build(family, {}), folder / f"{family}.step")


def sizes_of(family, count):
    """Sizes spread over the family's ranges, all three axes changing (as the catalogue bench)."""
    from pipeline.families import FAMILIES

    p = {name: FAMILIES[family].parameter(name) for name in ("width", "depth", "height")}
    out = []
    for k in range(count):
        t = (k + 0.5) / count
        out.append((round(p["width"].min + t * (p["width"].max - p["width"].min)),
                    round(p["depth"].min + ((3 * t) % 1) * (p["depth"].max - p["depth"].min)),
                    round(p["height"].min + ((7 * t) % 1) * (p["height"].max - p["height"].min))))
    return out


def assert_same_state(carried, walked):
    for name in brep_stretch.StretchPlan.STATE + ("counts",):
        if name == "vertex_x":
            assert np.array(carried[name]) == pytest.approx(np.array(walked[name]), abs=COORDINATE_MM)
        elif name not in ("face_ranges", "edge_ranges"):
            assert carried[name] == walked[name], name


@pytest.mark.parametrize("family", ["sofa", "table", "sideboard", "cabinet", "armrest"])
def test_every_axis_stretches_and_later_axes_carry_the_walked_plan(family, tmp_path, monkeypatch):
    shape = read_step(family_step(family, tmp_path))
    analysis = analyze_shape(shape)
    before = shape.exportBrepToString()
    carried_to, build = brep_stretch.StretchPlan.carried_to, brep_stretch.StretchPlan.build
    compared = []

    def carried_and_walked(plan, solid, known_valid=False):
        out = carried_to(plan, solid, known_valid)
        assert out is not None, "the stage kept the source's faces but not their counts"
        out.walked = brep_stretch.StretchPlan(solid, plan.i)
        assert_same_state(out.to_state(), out.walked.to_state())
        return out

    def build_compared(plan, axis, delta, offset):
        if hasattr(plan, "walked"):
            mine, theirs = (brep_stretch._Moves(p, axis, delta, offset) for p in (plan, plan.walked))
            for name in ("rigid_faces", "rigid_edges", "vertex_shift", "face_shift", "edge_shift"):
                assert np.array_equal(getattr(mine, name), getattr(theirs, name)), name
            compared.append(plan.i)
        return build(plan, axis, delta, offset)

    monkeypatch.setattr(brep_stretch.StretchPlan, "carried_to", carried_and_walked)
    monkeypatch.setattr(brep_stretch.StretchPlan, "build", build_compared)
    resizer = brep_resize.ShapeResizer(shape, analysis)
    for size in sizes_of(family, 2):
        out = resizer.resize(size)
        assert out.isValid() and len(out.Faces) == len(shape.Faces)
        box = exact_bounds(to_frame(out, analysis.analysis.frame))
        assert box[1] - box[0] == pytest.approx(size, abs=1e-6)
    assert resizer.num_glued == 0  # every solid on every axis on its own faces
    assert set(resizer.source_plans().values()) == {"walked"}
    assert compared, "no later stage carried a plan"
    assert shape.exportBrepToString() == before


@pytest.mark.parametrize("family", ["sofa", "bench"])
def test_step_variants_on_the_source_faces_equal_the_cut_once_ones(family, tmp_path):
    variants = StepVariants(family_step(family, tmp_path))
    cells = CellResizer(variants.shape, variants.shape_analysis, keep_face_order=False)
    frame = variants.shape_analysis.analysis.frame
    before = variants.shape.exportBrepToString()
    for k, size in enumerate(sizes_of(family, 3)):
        data, report = variants.resize(size, f"v{k}")
        made = read_step_bytes(data, tmp_path / f"v{k}.step")
        reference = cells.resize(size)
        assert report["is_valid"] and made.isValid()
        assert report["volume_after"] == pytest.approx(reference.Volume, rel=VOLUME_RTOL)
        assert made.Volume == pytest.approx(reference.Volume, rel=VOLUME_RTOL)
        assert report["num_faces"] == len(reference.Faces) == len(made.Faces)
        expected = exact_bounds(to_frame(reference, frame))
        assert report["size_after"] == pytest.approx(list(expected[1] - expected[0]), abs=BOUNDS_MM)
    assert not variants.is_cut and variants.resizer.num_glued == 0
    assert cells.num_fallbacks == 0
    assert variants.shape.exportBrepToString() == before


def read_step_bytes(data, path):
    path.write_bytes(data)
    return read_step(path)


def test_step_variants_cut_once_after_a_size_needed_a_cut(tmp_path, monkeypatch):
    """Where the own faces do not cover a solid (here: made to decline), the first size is cut
    and glued axis by axis, and the sizes after it are cut once into cells: the same solids."""
    path = tmp_path / "rounded.step"
    furniture.rounded_box(100.0, 60.0, 40.0, 5.0).exportStep(str(path))
    monkeypatch.setattr(brep_plans.SolidPlan, "stretched", lambda self, *args: None)
    variants = StepVariants(path)
    reference = brep_resize.ShapeResizer(variants.shape, variants.shape_analysis)
    for k, size in enumerate([(140.0, 80.0, 30.0), (60.0, 30.0, 60.0), (120.0, 70.0, 50.0)]):
        _, report = variants.resize(size, f"v{k}")
        assert variants.is_cut  # from the first size on
        expected = reference.resize(size)
        assert report["volume_after"] == pytest.approx(expected.Volume, rel=VOLUME_RTOL)
        assert report["num_faces"] == len(expected.Faces)
        assert report["size_after"] == pytest.approx(list(size), abs=1e-6)
    assert variants._cells.num_fallbacks == 0  # the later sizes came from the cells


@pytest.mark.parametrize("way", ["cut and glued", "cut once"])
@pytest.mark.parametrize("family", ["bench", "cabinet"])
def test_cutting_leaves_the_source_brep_as_it_was(family, way, tmp_path, monkeypatch):
    """Both ways that cut (a stage's pieces, the cells) work on a copy of the source: OCC's cut
    and its sewing write their curves into the edges they are given (the bench read from STEP
    showed the cut, the cabinet's boards that no plane cuts the sewing)."""
    shape = read_step(family_step(family, tmp_path))
    analysis = analyze_shape(shape)
    before = shape.exportBrepToString()
    monkeypatch.setattr(brep_plans.SolidPlan, "stretched", lambda self, *args: None)
    size = sizes_of(family, 1)[0]
    if way == "cut once":
        resizer = CellResizer(shape, analysis)
    else:
        resizer = brep_resize.ShapeResizer(shape, analysis)
    out = resizer.resize(size)
    assert out.isValid() and len(out.Faces) == len(shape.Faces)
    assert shape.exportBrepToString() == before
    if way == "cut once":
        assert resizer.num_fallbacks == 0
    else:
        assert resizer.num_glued >= 3
