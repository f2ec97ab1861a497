"""Exact solid resizing with FreeCAD's Part module (real FreeCAD, imported into the venv)."""

import json
import math
import os
import stat
import subprocess
import sys

import numpy as np
import pytest

from tests.freecad_scripts.support import ROOT, require_freecad

FreeCAD = require_freecad()
import Part  # noqa: E402

from SARWorkbench.brep import analyze_shape, resize_shape  # noqa: E402
from SARWorkbench.brep import plans as brep_plans  # noqa: E402
from SARWorkbench.brep import resize as brep_resize  # noqa: E402
from SARWorkbench.brep.stepfile import read_step, resize_step_file, write_step  # noqa: E402
from SARWorkbench.core import ResizeError  # noqa: E402
from SARWorkbench.io import FileError  # noqa: E402
from tests.freecad_scripts import furniture  # noqa: E402

pytestmark = pytest.mark.freecad
V = FreeCAD.Vector

#: OCC integrates volumes of planes, cylinders and spheres to ~1e-12 relative; 1e-9 is far
#: below any error a wrong cut, a missed slab or a B-spline approximation would make.
VOLUME_RTOL = 1e-9
LENGTH_TOL = 1e-9


def extents(shape):
    box = shape.BoundBox
    return (box.XLength, box.YLength, box.ZLength)


def surface_kinds(shape):
    return sorted(type(f.Surface).__name__ for f in shape.Faces)


def assert_one_valid_solid(shape):
    assert shape.isValid()
    assert len(shape.Solids) == 1
    assert all(shell.isClosed() for shell in shape.Solids[0].Shells)


def assert_same_faces(shape, reference):
    """Face by face (in order): the same boxes (1e-6 mm) and areas."""
    for mine, theirs in zip(shape.Faces, reference.Faces):
        a, b = mine.BoundBox, theirs.BoundBox
        assert (a.XMin, a.XMax, a.YMin, a.YMax, a.ZMin, a.ZMax) == pytest.approx(
            (b.XMin, b.XMax, b.YMin, b.YMax, b.ZMin, b.ZMax), abs=1e-6)
        assert mine.Area == pytest.approx(theirs.Area, rel=1e-9)


@pytest.fixture(scope="module")
def rounded():
    shape = furniture.rounded_box(100.0, 60.0, 40.0, 5.0)
    return shape, analyze_shape(shape)


@pytest.mark.parametrize("d", [30.0, 250.0, -50.0, -89.0])
def test_growing_width_adds_d_times_the_rounded_cross_section(rounded, d):
    shape, analysis = rounded
    out = resize_shape(shape, analysis, (100.0 + d, None, None))
    assert_one_valid_solid(out)
    area = furniture.rounded_box_cross_section(60.0, 40.0, 5.0)
    assert out.Volume == pytest.approx(shape.Volume + d * area, rel=VOLUME_RTOL)
    assert extents(out) == pytest.approx((100.0 + d, 60.0, 40.0), abs=LENGTH_TOL)
    # same topology, same kinds of surfaces: planes stay planes, cylinders cylinders, no B-splines
    assert len(out.Faces) == len(shape.Faces)
    assert surface_kinds(out) == surface_kinds(shape)


def test_the_slab_is_where_the_fillets_end(rounded):
    _, analysis = rounded
    for axis, extent in zip(analysis.axes, (100.0, 60.0, 40.0)):
        (slab,) = axis.active_slabs
        assert (slab.lo, slab.hi) == pytest.approx((5.0, extent - 5.0), abs=1e-9)
        assert axis.min_extent == pytest.approx(10.0, abs=1e-9)


def test_all_three_axes_at_once_with_anchors(rounded):
    shape, analysis = rounded
    out = resize_shape(shape, analysis, (130.0, 80.0, 55.0), anchor=("center", "min", "max"))
    assert_one_valid_solid(out)
    box = out.BoundBox
    assert (box.XMin, box.XMax) == pytest.approx((-15.0, 115.0), abs=LENGTH_TOL)
    assert (box.YMin, box.YMax) == pytest.approx((0.0, 80.0), abs=LENGTH_TOL)
    assert (box.ZMin, box.ZMax) == pytest.approx((-15.0, 40.0), abs=LENGTH_TOL)
    # axis by axis: x adds 30 * A(60, 40), then y adds 20 * A(130, 40), then z 15 * A(130, 80)
    a = furniture.rounded_box_cross_section
    expected = shape.Volume + 30 * a(60, 40, 5) + 20 * a(130, 40, 5) + 15 * a(130, 80, 5)
    assert out.Volume == pytest.approx(expected, rel=VOLUME_RTOL)


def test_same_size_is_the_source(rounded):
    shape, analysis = rounded
    out = resize_shape(shape, analysis, (100.0, 60.0, 40.0))
    assert out.Volume == pytest.approx(shape.Volume, rel=1e-12)
    assert len(out.Faces) == len(shape.Faces)


def test_below_the_minimum_is_refused_naming_it(rounded):
    shape, analysis = rounded
    with pytest.raises(ResizeError, match=r"above 10\b") as caught:
        resize_shape(shape, analysis, (9.0, None, None))
    assert caught.value.axis == 0 and caught.value.minimum == pytest.approx(10.0)


def test_bench_legs_grow_when_the_height_does():
    shape = furniture.bench()
    analysis = analyze_shape(shape)
    (slab,) = analysis.axis("z").active_slabs
    assert (slab.lo, slab.hi) == pytest.approx((0.0, 400.0), abs=1e-9)
    out = resize_shape(shape, analysis, (None, None, 520.0))
    assert_one_valid_solid(out)
    legs = 4 * math.pi * 25.0 ** 2
    assert out.Volume == pytest.approx(shape.Volume + 80.0 * legs, rel=VOLUME_RTOL)
    assert extents(out) == pytest.approx((1200.0, 400.0, 520.0), abs=LENGTH_TOL)


def test_a_taper_is_not_a_prism_and_is_refused():
    """Faces leaning 0.06 degrees on x are slabs for a mesh (gamma < epsilon) but not prisms."""
    w1 = Part.makePolygon([V(0, 0, 0), V(0, 100, 0), V(0, 100, 50), V(0, 0, 50), V(0, 0, 0)])
    w2 = Part.makePolygon([V(500, 0, 0), V(500, 100.5, 0), V(500, 100.5, 50), V(500, 0, 50), V(500, 0, 0)])
    taper = Part.makeLoft([w1, w2], True)
    analysis = analyze_shape(taper)
    with pytest.raises(ResizeError, match="x"):
        resize_shape(taper, analysis, (700.0, None, None))
    # the other axes are prisms and resize exactly
    out = resize_shape(taper, analysis, (None, None, 80.0))
    assert out.Volume == pytest.approx(taper.Volume * 80.0 / 50.0, rel=VOLUME_RTOL)


def test_a_leaning_face_inside_a_slab_is_refused_with_a_reason():
    # a roof rising 0.4 mm over 50 mm (gamma 0.008 < epsilon) in the middle of a long run
    points = [(0, 0), (300, 0), (300, 50), (200, 50), (150, 50.4), (100, 50), (0, 50), (0, 0)]
    wire = Part.makePolygon([V(x, 0, z) for x, z in points])
    solid = Part.Face(wire).extrude(V(0, 100, 0))
    analysis = analyze_shape(solid)
    assert any("not parallel to x" in note for note in analysis.axis("x").notes)
    with pytest.raises(ResizeError, match="not parallel to x"):
        resize_shape(solid, analysis, (400.0, None, None))


def test_separate_solids_stay_separate():
    seat = furniture.rounded_box(1200.0, 400.0, 40.0, 8.0, (0.0, 0.0, 400.0))
    legs = [Part.makeCylinder(25.0, 400.0, V(x, y, 0.0)) for x in (60.0, 1140.0) for y in (60.0, 340.0)]
    compound = Part.makeCompound([seat] + legs)
    analysis = analyze_shape(compound)
    out = resize_shape(compound, analysis, (1800.0, None, 600.0))
    assert out.isValid() and len(out.Solids) == 5
    assert extents(out) == pytest.approx((1800.0, 400.0, 600.0), abs=LENGTH_TOL)
    area = furniture.rounded_box_cross_section(400.0, 40.0, 8.0)
    # width: the seat gains 600 * its section; height (440 -> 600): each leg gains 160 * its own
    expected = compound.Volume + 600.0 * area + 160.0 * 4 * math.pi * 25.0 ** 2
    assert out.Volume == pytest.approx(expected, rel=VOLUME_RTOL)


def test_small_separate_parts_move_rigidly():
    """Knobs whose x ranges cover the whole plank: as separate small solids they move rigidly
    with the map at their centres, the plank stretches. They are a row at one pitch, kept
    regular: the end knobs keep their setback from the plank's edges and the gaps between
    knobs grow alike (52.2 -> 80 mm pitch)."""
    plank = furniture.rounded_box(1000.0, 200.0, 20.0, 5.0)
    knobs = [Part.makeSphere(30.0, V(30.0 + 940.0 * k / 18, 50.0 if k % 2 else 150.0, 50.0))
             for k in range(19)]
    compound = Part.makeCompound([plank] + knobs)
    analysis = analyze_shape(compound)
    axis = analysis.axis("x")
    assert len(analysis.rigid[0]) == 17 and axis.active_slabs
    out = resize_shape(compound, analysis, (1500.0, None, None))
    assert out.isValid() and len(out.Solids) == 20
    area = furniture.rounded_box_cross_section(200.0, 20.0, 5.0)
    assert out.Volume == pytest.approx(compound.Volume + 500.0 * area, rel=VOLUME_RTOL)
    from SARWorkbench.core import axis_maps
    grow = axis_maps(analysis.analysis, (1500.0, None, None))[0]
    moved = sorted((s for s in out.Solids if s.Volume < 1e6), key=lambda s: s.CenterOfMass.x)
    centres = np.array([s.CenterOfMass.x for s in moved])
    # a regular row, to the row's tessellated boxes (a sphere's facets lie within 0.05 mm of it)
    np.testing.assert_allclose(centres, np.linspace(30.0, 1470.0, 19), atol=0.05)
    for k, knob in enumerate(moved[1:-1], start=1):
        x = 30.0 + 940.0 * k / 18
        assert knob.CenterOfMass.x == pytest.approx(x + grow.displacement([x])[0], abs=1e-6)
        assert knob.Volume == pytest.approx(knobs[k].Volume, rel=1e-12)
    assert moved[0].CenterOfMass.x == pytest.approx(30.0, abs=1e-6)
    assert moved[-1].CenterOfMass.x == pytest.approx(970.0 + 500.0, abs=1e-6)
    # the inner knobs spread apart: the stretch lies between the end knobs
    gaps = np.diff([knob.CenterOfMass.x for knob in moved[1:-1]])
    assert np.all(gaps > 940.0 / 18)


def test_a_face_without_solid_is_refused():
    face = Part.makePlane(10, 10)
    with pytest.raises(ResizeError, match="closed solid"):
        analyze_shape(face)


def test_natural_frame_resizes_a_turned_part_exactly():
    shape = furniture.rounded_box(100.0, 60.0, 40.0, 5.0)
    shape.rotate(V(0, 0, 0), V(0, 0, 1), 3.0)
    analysis = analyze_shape(shape, frame="natural")
    assert analysis.axis("x").extent == pytest.approx(100.0, abs=1e-6)
    out = resize_shape(shape, analysis, (150.0, None, None))
    area = furniture.rounded_box_cross_section(60.0, 40.0, 5.0)
    assert out.Volume == pytest.approx(shape.Volume + 50.0 * area, rel=1e-7)
    assert len(out.Faces) == len(shape.Faces)


@pytest.fixture(scope="module")
def step_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("step") / "rounded.step"
    write_step(furniture.rounded_box(100.0, 60.0, 40.0, 5.0), path)
    return path


def test_step_file_round_trip_is_exact(step_file, tmp_path):
    out = tmp_path / "wide.step"
    result = resize_step_file(step_file, out, (180.0, None, None), anchor="center")
    assert "x 100 -> 180" in result["summary"]
    shape = read_step(out)
    assert_one_valid_solid(shape)
    area = furniture.rounded_box_cross_section(60.0, 40.0, 5.0)
    assert shape.Volume == pytest.approx(read_step(step_file).Volume + 80.0 * area, rel=1e-7)
    assert (shape.BoundBox.XMin, shape.BoundBox.XMax) == pytest.approx((-40.0, 140.0), abs=1e-6)
    # what `sar resize --json` prints: plain JSON types only
    assert json.loads(json.dumps(result)) == result
    assert result["size_before"] == pytest.approx([100.0, 60.0, 40.0], abs=1e-9)
    assert result["size_after"] == pytest.approx([180.0, 60.0, 40.0], abs=1e-9)
    assert result["axes"]["x"] == {"strategy": "slabs", "resized": True, "num_slabs": 1,
                                   "num_active_slabs": 1, "min_extent": pytest.approx(10.0)}
    assert not result["axes"]["y"]["resized"] and not result["axes"]["z"]["resized"]
    assert result["volume_after"] == pytest.approx(result["volume_before"] + 80.0 * area, rel=1e-9)
    assert result["is_valid"] and result["num_solids"] == 1
    assert result["num_faces"] == result["num_faces_before"] == 26  # 6 faces, 12 edge, 8 corner
    assert result["frame"] is None and result["anchor"] == "center"


def test_step_output_has_ordinary_permissions(step_file, tmp_path):
    out = tmp_path / "perm.step"
    resize_step_file(step_file, out, (150.0, None, None))
    umask = os.umask(0o022)
    os.umask(umask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~umask  # not mkstemp's private 0600
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary left


@pytest.mark.parametrize("where", ["input", "missing folder", "unwritable folder"])
def test_step_output_that_cannot_be_written_is_refused_as_bad_input(step_file, tmp_path, where):
    before = step_file.read_bytes()
    out = {"input": step_file, "missing folder": tmp_path / "nodir" / "b.step",
           "unwritable folder": "/proc/b.step"}[where]
    with pytest.raises(FileError, match="overwrite the input" if where == "input" else "cannot write"):
        resize_step_file(step_file, out, (150.0, None, None))
    assert step_file.read_bytes() == before


@pytest.mark.parametrize("loose", ["face", "shell", "wire"])
def test_loose_faces_shells_and_wires_in_a_compound_are_refused(loose):
    box = furniture.rounded_box(100.0, 50.0, 30.0, 5.0)
    extra = {"face": Part.makePlane(20, 20, V(0, 0, 60)),
             "shell": Part.makeBox(20, 20, 20, V(0, 0, 60)).Shells[0],
             "wire": Part.makePolygon([V(0, 0, 60), V(20, 0, 60), V(20, 20, 60)])}[loose]
    compound = Part.makeCompound([box, extra])
    with pytest.raises(ResizeError, match=f"also holds 1 {loose} outside any solid"):
        analyze_shape(compound)
    # solids only (a compound of solids) is fine
    assert analyze_shape(Part.makeCompound([box, Part.makeBox(20, 20, 20, V(0, 0, 60))]))


def test_an_invalid_result_is_an_internal_fault_not_bad_input(rounded, monkeypatch):
    shape, analysis = rounded
    open_shell = Part.Solid(Part.Shell([Part.makePlane(10, 10)]))
    assert not open_shell.isValid()
    # a source that is not valid is the input's fault: bad input
    with pytest.raises(ResizeError, match="source solid is not valid"):
        resize_shape(open_shell, analyze_shape(open_shell), (None, None, None))
    # a valid source whose result fails OCC's check is ours: not a ResizeError (exit code 1)
    monkeypatch.setattr(brep_plans.SolidPlan, "stretched", lambda self, *args: None)  # cut and glue
    monkeypatch.setattr(brep_resize, "unify_cut_faces", lambda *args: open_shell)
    with pytest.raises(RuntimeError, match="resized solid is not valid") as caught:
        resize_shape(shape, analysis, (150.0, None, None))
    assert not isinstance(caught.value, ResizeError)


def test_sar_cli_writes_exact_step_and_refuses_below_the_minimum(step_file, tmp_path):
    out = tmp_path / "cli.step"
    run = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(step_file), "-o", str(out),
                          "--width", "250", "--height", "60"], capture_output=True, encoding="utf-8",
                         timeout=120, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    assert "exact solid" in run.stdout
    assert extents(read_step(out)) == pytest.approx((250.0, 60.0, 60.0), abs=1e-6)
    refused = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(step_file), "-o",
                              str(tmp_path / "no.step"), "--width", "8"], capture_output=True,
                             encoding="utf-8", timeout=120, cwd=ROOT)
    assert refused.returncode == 3
    assert "10" in refused.stderr and "Traceback" not in refused.stderr
    assert not (tmp_path / "no.step").exists()
    json.dumps(run.stdout)  # plain text, one line per result
    # the output may not be the input (as for meshes): bad input, exit 2, the input kept
    box = tmp_path / "box.step"
    box.write_bytes(step_file.read_bytes())
    same = subprocess.run([sys.executable, "-m", "SARWorkbench", "resize", str(box), "-o", str(box),
                           "--width", "250"], capture_output=True, encoding="utf-8", timeout=120, cwd=ROOT)
    assert same.returncode == 2, same.stderr
    assert "overwrite the input" in same.stderr and "Traceback" not in same.stderr
    assert box.read_bytes() == step_file.read_bytes()


def _filleted_plank():
    """A plank 1000 x 100 x 20 on two legs, its long top edges rounded (cylinders along x that
    the slab between the legs crosses, ending on the plank's flat ends)."""
    plank = Part.makeBox(1000.0, 100.0, 20.0, V(0, 0, 300))
    top = [e for e in plank.Edges if e.BoundBox.XLength > 999.0 and e.BoundBox.ZMin > 319.0]
    plank = plank.makeFillet(4.0, top)
    legs = [Part.makeBox(40.0, 100.0, 300.0, V(x, 0, 0)) for x in (0.0, 960.0)]
    return plank.fuse(legs).Solids[0]


class _NoCut:
    def __init__(self, *args, **kwargs):
        raise AssertionError("the resize cut the solid")


@pytest.mark.parametrize("width", [1400.0, 700.0])
def test_a_crossed_fillet_resizes_on_the_source_faces_without_a_cut(monkeypatch, width):
    """Faces that only move and faces the slab crosses (planes and the fillets' cylinders) are
    the source's own, rebuilt in place: the same faces in the same order, the exact volume, the
    source untouched, and no cut, fuse or sewing (the glue plan is never made)."""
    shape = _filleted_plank()
    analysis = analyze_shape(shape)
    glued = brep_resize.ShapeResizer(shape, analysis)
    monkeypatch.setattr(brep_plans.SolidPlan, "stretched", lambda self, *args: None)
    reference = glued.resize((width, None, None))
    monkeypatch.undo()
    before = shape.exportBrepToString()
    monkeypatch.setattr(brep_plans, "GluePlan", _NoCut)
    out = brep_resize.ShapeResizer(shape, analysis).resize((width, None, None))
    assert_one_valid_solid(out)
    (slab,) = analysis.axis("x").active_slabs
    section = shape.common(Part.makeBox(1.0, 200.0, 400.0, V(500.0, -50.0, -50.0))).Volume
    assert out.Volume == pytest.approx(shape.Volume + (width - 1000.0) * section, rel=VOLUME_RTOL)
    assert out.Volume == pytest.approx(reference.Volume, rel=VOLUME_RTOL)
    # FaceN of the result is the source's FaceN resized (the glue path's reorder gives the same)
    assert [type(f.Surface).__name__ for f in out.Faces] == [type(f.Surface).__name__ for f in shape.Faces]
    assert surface_kinds(out).count("Cylinder") == 2
    assert_same_faces(out, reference)
    assert len(out.Edges) == len(shape.Edges) and len(out.Vertexes) == len(shape.Vertexes)
    assert shape.exportBrepToString() == before  # the source's edges never took the new curves


@pytest.mark.parametrize("size", [(160.0, None, None), (70.0, 90.0, 30.0)])
def test_a_curved_face_beside_a_crossed_cylinder_resizes_on_the_source_faces(rounded, monkeypatch, size):
    """The rounded box's corner spheres meet the crossed fillets: the spheres only move, on edges
    of their own that carry the spheres' curves already (from a copy of each sphere's face), so
    ShapeFix gives the fillets their curves without touching a sphere. No cut, the source's BREP
    unchanged, and the cut-and-glue result: volume, faces in order, their boxes and areas."""
    shape, analysis = rounded
    glued = brep_resize.ShapeResizer(shape, analysis)
    monkeypatch.setattr(brep_plans.SolidPlan, "stretched", lambda self, *args: None)
    reference = glued.resize(size)
    monkeypatch.undo()
    before = shape.exportBrepToString()
    monkeypatch.setattr(brep_plans, "GluePlan", _NoCut)
    resizer = brep_resize.ShapeResizer(shape, analysis)
    out = resizer.resize(size)
    assert_one_valid_solid(out)
    assert set(resizer.source_plans().values()) == {"walked"}
    area = furniture.rounded_box_cross_section(60.0, 40.0, 5.0)
    if size[1] is None:
        assert out.Volume == pytest.approx(shape.Volume + 60.0 * area, rel=VOLUME_RTOL)
    assert out.Volume == pytest.approx(reference.Volume, rel=VOLUME_RTOL)
    assert [type(f.Surface).__name__ for f in out.Faces] == [type(f.Surface).__name__ for f in shape.Faces]
    assert_same_faces(out, reference)
    assert len(out.Edges) == len(shape.Edges) and len(out.Vertexes) == len(shape.Vertexes)
    assert shape.exportBrepToString() == before  # no edge or vertex of the source was written to


def test_two_axes_on_the_source_faces_chain_without_a_cut(monkeypatch):
    """Width then height: the second axis runs on the first one's result (known valid, not
    checked again), the legs' planes stretch, the plank only moves up."""
    shape = _filleted_plank()
    analysis = analyze_shape(shape)
    section = shape.common(Part.makeBox(1.0, 200.0, 400.0, V(500.0, -50.0, -50.0))).Volume
    monkeypatch.setattr(brep_plans, "GluePlan", _NoCut)
    resizer = brep_resize.ShapeResizer(shape, analysis)
    for width, height in [(1300.0, 400.0), (1300.0, 450.0), (900.0, 450.0)]:
        out = resizer.resize((width, None, height))
        assert_one_valid_solid(out)
        assert extents(out) == pytest.approx((width, 100.0, height), abs=LENGTH_TOL)
        legs = 2 * 40.0 * 100.0  # the legs' section across z, which the width does not change
        expected = shape.Volume + (width - 1000.0) * section + (height - 320.0) * legs
        assert out.Volume == pytest.approx(expected, rel=VOLUME_RTOL)
        assert [type(f.Surface).__name__ for f in out.Faces] == [type(f.Surface).__name__ for f in shape.Faces]


def test_a_kept_stretch_state_gives_the_same_resize_without_walking_the_faces(monkeypatch):
    """What a document keeps of the plans (their state, OCC's check of the source) makes a new
    resizer whose plans are read, not walked, and whose resize (no cut) is the walked one's; a state of
    another solid (other counts) is ignored and the faces walked again."""
    shape = _filleted_plank()
    analysis = analyze_shape(shape)
    walked = brep_resize.ShapeResizer(shape, analysis)
    walked.prepare()
    assert set(walked.source_plans().values()) == {"walked"}
    states = json.loads(json.dumps({f"{i} {j}": s for (i, j), s in walked.stretch_states().items()}))
    states = {tuple(map(int, k.split())): s for k, s in states.items()}  # through JSON, as a document
    reference = walked.resize((1300.0, None, 400.0))
    monkeypatch.setattr(brep_plans, "GluePlan", _NoCut)
    kept = brep_resize.ShapeResizer(shape, analysis, source_valid=True, stretch_states=states)
    kept.prepare()
    assert set(kept.source_plans().values()) == {"kept"}
    out = kept.resize((1300.0, None, 400.0))
    assert_one_valid_solid(out)
    assert out.Volume == pytest.approx(reference.Volume, rel=1e-12)
    for mine, theirs in zip(out.Faces, reference.Faces):
        a, b = mine.BoundBox, theirs.BoundBox
        assert (a.XMin, a.XMax, a.ZMin, a.ZMax) == pytest.approx((b.XMin, b.XMax, b.ZMin, b.ZMax), abs=1e-9)
    other = Part.makeBox(1000.0, 100.0, 320.0)  # fewer faces than the plank: its state does not fit
    other_resizer = brep_resize.ShapeResizer(other, analyze_shape(other), stretch_states=states)
    other_resizer.prepare()
    assert "kept" not in other_resizer.source_plans().values()
