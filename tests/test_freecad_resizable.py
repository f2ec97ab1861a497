"""The Resizable document object against the real FreeCAD App modules (imported into the venv)."""

import json
import math

import pytest

from tests.freecad_scripts.support import require_freecad

FreeCAD = require_freecad()
import Mesh  # noqa: E402
import Part  # noqa: E402

import SARWorkbench.freecad as sar  # noqa: E402
from SARWorkbench.core import ResizeError  # noqa: E402
from SARWorkbench.freecad import export, variants  # noqa: E402
from tests.freecad_scripts import furniture  # noqa: E402

pytestmark = pytest.mark.freecad
V = FreeCAD.Vector
VOLUME_RTOL = 1e-9
AREA = furniture.rounded_box_cross_section(60.0, 40.0, 5.0)


@pytest.fixture
def doc():
    document = FreeCAD.newDocument("SARTest")
    name = document.Name
    yield document
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


@pytest.fixture(scope="module")
def rounded_shape():
    return furniture.rounded_box(100.0, 60.0, 40.0, 5.0)


@pytest.fixture
def solid(doc, rounded_shape):
    src = doc.addObject("Part::Feature", "Box")
    src.Shape = rounded_shape
    doc.recompute()
    return src


@pytest.fixture
def mesh_source(doc, rounded_shape):
    src = doc.addObject("Mesh::Feature", "BoxMesh")
    src.Mesh = Mesh.Mesh(rounded_shape.tessellate(0.05))
    doc.recompute()
    return src


def extents(box):
    return (box.XLength, box.YLength, box.ZLength)


def failed(obj):
    return "Invalid" in obj.State


def refused(obj):
    """A refusal is not an error of the document: no error mark, the Status says why."""
    return obj.Status.startswith("Refused") and not failed(obj)


def ok(obj):
    return obj.Status.startswith("OK") and not failed(obj)


def test_solid_source_gives_an_exact_part_feature(doc, solid):
    before = (solid.Shape.hashCode(), solid.Shape.Volume)
    obj = sar.make_resizable(solid)
    assert obj.TypeId == "Part::FeaturePython"
    assert (obj.Width.Value, obj.Depth.Value, obj.Height.Value) == pytest.approx((100, 60, 40))
    assert (obj.MinWidth.Value, obj.MinDepth.Value, obj.MinHeight.Value) == pytest.approx((10, 10, 10))
    assert obj.SlabsX == ["0: 5 .. 95 mm, clean, takes 100% of a growth"]
    assert obj.Watertight and obj.Status.startswith("OK")
    obj.Width = 175.0
    doc.recompute()
    assert ok(obj)
    assert obj.Shape.Volume == pytest.approx(solid.Shape.Volume + 75.0 * AREA, rel=VOLUME_RTOL)
    assert extents(obj.Shape.BoundBox) == pytest.approx((175, 60, 40), abs=1e-9)
    assert len(obj.Shape.Solids) == 1 and obj.Shape.isValid()
    assert (solid.Shape.hashCode(), solid.Shape.Volume) == before  # the source is never modified


def test_mesh_source_gives_a_mesh_feature(doc, mesh_source):
    points = mesh_source.Mesh.CountPoints
    obj = sar.make_resizable(mesh_source)
    assert obj.TypeId == "Mesh::FeaturePython"
    obj.Width, obj.Height = 250.0, 90.0
    doc.recompute()
    assert ok(obj) and obj.Watertight
    assert extents(obj.Mesh.BoundBox) == pytest.approx((250, 60, 90), abs=1e-4)  # float32 points
    assert obj.Mesh.CountPoints == points and obj.Mesh.CountFacets == mesh_source.Mesh.CountFacets
    assert extents(mesh_source.Mesh.BoundBox) == pytest.approx((100, 60, 40), abs=1e-4)
    assert obj.Mesh.isSolid() and not obj.Mesh.hasNonManifolds()


def test_sizes_are_in_the_sources_own_frame_and_the_result_keeps_its_placement(doc, solid):
    placement = FreeCAD.Placement(V(500, 20, 0), FreeCAD.Rotation(V(0, 0, 1), 30))
    solid.Placement = placement
    doc.recompute()
    obj = sar.make_resizable(solid)
    assert obj.Width.Value == pytest.approx(100.0)  # not the turned bounding box
    obj.Width = 200.0
    doc.recompute()
    assert obj.Placement.Base == placement.Base
    assert obj.Placement.Rotation.Angle == pytest.approx(placement.Rotation.Angle, abs=1e-12)
    local = obj.Shape.copy()
    local.Placement = FreeCAD.Placement()
    assert extents(local.BoundBox) == pytest.approx((200, 60, 40), abs=1e-9)


def test_a_spreadsheet_drives_the_width(doc, solid):
    sheet = doc.addObject("Spreadsheet::Sheet", "Params")
    sheet.set("A1", "CabWidth")
    sheet.set("B1", "140")
    sheet.setAlias("B1", "CabWidth")
    doc.recompute()
    obj = sar.make_resizable(solid)
    obj.setExpression("Width", "Params.CabWidth")
    doc.recompute()
    assert obj.Width.Value == pytest.approx(140.0)
    assert obj.Shape.BoundBox.XLength == pytest.approx(140.0, abs=1e-9)
    sheet.set("B1", "260")
    doc.recompute()
    assert obj.Shape.BoundBox.XLength == pytest.approx(260.0, abs=1e-9)
    assert obj.Shape.Volume == pytest.approx(solid.Shape.Volume + 160.0 * AREA, rel=VOLUME_RTOL)


def test_below_the_minimum_is_refused_and_recovers(doc, solid):
    obj = sar.make_resizable(solid)
    obj.Width = 150.0
    doc.recompute()
    good = obj.Shape.Volume
    obj.Width = 7.5
    doc.recompute()
    assert refused(obj)
    assert "MinWidth" in obj.Status and "10" in obj.Status
    assert obj.Shape.Volume == pytest.approx(good)  # the last good result stays
    obj.Width = 120.0
    doc.recompute()
    assert ok(obj) and obj.Status.startswith("OK")
    assert obj.Shape.BoundBox.XLength == pytest.approx(120.0, abs=1e-9)


def test_bad_inputs_show_errors_and_never_crash(doc, solid, mesh_source):
    obj = sar.make_resizable(solid)
    obj.Epsilon = -1.0
    doc.recompute()
    assert refused(obj) and "epsilon" in obj.Status
    obj.Epsilon = 0.02
    obj.DisabledSlabs = ["q1"]
    doc.recompute()
    assert refused(obj) and "DisabledSlabs" in obj.Status
    obj.DisabledSlabs = ["x0"]  # the only slab along x: width cannot change any more
    obj.Width = 130.0
    doc.recompute()
    assert refused(obj) and "cannot make the Width" in obj.Status and "nothing along it can stretch" in obj.Status
    obj.DisabledSlabs = []
    doc.recompute()
    assert ok(obj)
    obj.Source = mesh_source  # a mesh for a solid's Resizable
    doc.recompute()
    assert refused(obj) and "make a new one" in obj.Status
    obj.Source = None
    doc.recompute()
    assert refused(obj) and "no source" in obj.Status
    face = doc.addObject("Part::Feature", "Face")
    face.Shape = Part.makePlane(10, 10)
    with pytest.raises(ResizeError, match="no solid"):
        sar.make_resizable(face)
    assert not [o for o in doc.Objects if o.Name.startswith("Resizable") and o.Source == face]


def test_the_analysis_is_cached_until_the_source_or_a_parameter_changes(doc, solid):
    obj = sar.make_resizable(solid)
    cache = obj.Proxy._cache
    for width in (120.0, 90.0, 200.0):
        obj.Width = width
        doc.recompute()
    assert obj.Proxy._cache is cache
    obj.ShortRun = 0.1
    doc.recompute()
    assert obj.Proxy._cache is not cache
    cache = obj.Proxy._cache
    solid.Shape = furniture.rounded_box(100.0, 60.0, 40.0, 8.0)
    doc.recompute()
    assert obj.Proxy._cache is not cache
    assert obj.MinWidth.Value == pytest.approx(16.0)


def test_save_close_reopen_keeps_working(doc, solid, mesh_source, tmp_path):
    a = sar.make_resizable(solid)
    b = sar.make_resizable(mesh_source)
    a.Width, b.Depth = 180.0, 75.0
    doc.recompute()
    path = str(tmp_path / "resizable.FCStd")
    doc.saveAs(path)
    volume = a.Shape.Volume
    names = a.Name, b.Name
    FreeCAD.closeDocument(doc.Name)
    reopened = FreeCAD.openDocument(path)
    try:
        a, b = (reopened.getObject(n) for n in names)
        assert a.Proxy.version == sar.VERSION and a.Shape.Volume == pytest.approx(volume)
        assert b.Mesh.BoundBox.YLength == pytest.approx(75.0, abs=1e-4)
        a.Width = 230.0
        b.Depth = 90.0
        reopened.recompute()
        assert ok(a) and ok(b)
        assert a.Shape.Volume == pytest.approx(solid_volume(reopened) + 130.0 * AREA, rel=VOLUME_RTOL)
        assert b.Mesh.BoundBox.YLength == pytest.approx(90.0, abs=1e-4)
    finally:
        FreeCAD.closeDocument(reopened.Name)


def solid_volume(document):
    return document.getObject("Box").Shape.Volume


def test_edits_are_undoable(doc, solid):
    doc.UndoMode = 1
    doc.openTransaction("make")
    obj = sar.make_resizable(solid)
    doc.commitTransaction()
    doc.openTransaction("width")
    obj.Width = 160.0
    doc.commitTransaction()
    doc.recompute()
    assert obj.Shape.BoundBox.XLength == pytest.approx(160.0, abs=1e-9)
    doc.undo()
    doc.recompute()
    assert obj.Width.Value == pytest.approx(100.0)
    assert obj.Shape.BoundBox.XLength == pytest.approx(100.0, abs=1e-9)
    doc.redo()
    doc.recompute()
    assert obj.Shape.BoundBox.XLength == pytest.approx(160.0, abs=1e-9)


def test_anchor_center_keeps_the_middle(doc, solid):
    obj = sar.make_resizable(solid)
    obj.Anchor = "Center"
    obj.Width = 300.0
    doc.recompute()
    box = obj.Shape.BoundBox
    assert (box.XMin, box.XMax) == pytest.approx((-100.0, 200.0), abs=1e-9)


def test_slab_boxes_surround_the_stretched_slabs(doc, solid):
    obj = sar.make_resizable(solid)
    obj.Width = 190.0
    doc.recompute()
    assert len(obj.SlabFlags) == 3 and len(obj.SlabBoxes) == 6
    lo, hi = obj.SlabBoxes[0], obj.SlabBoxes[1]
    assert (lo.x, hi.x) == pytest.approx((5.0, 185.0))  # the x slab, stretched
    assert lo.y < 0 < 60 < hi.y and lo.z < 0 < 40 < hi.z  # around the part


@pytest.mark.parametrize("suffix", ["step", "stl", "3mf", "obj"])
def test_export_with_a_watertight_report(doc, solid, tmp_path, suffix):
    obj = sar.make_resizable(solid)
    obj.Width = 150.0
    doc.recompute()
    report = export.export_result(obj, tmp_path / f"out.{suffix}")
    assert report["is_watertight"], report
    expected = solid.Shape.Volume + 50.0 * AREA
    tolerance = 1e-9 if suffix == "step" else 1e-3  # a mesh's chords cut the fillets a little
    assert report["volume"] == pytest.approx(expected, rel=tolerance)
    if suffix == "step":
        assert Part.read(str(tmp_path / "out.step")).Volume == pytest.approx(expected, rel=1e-7)


def test_a_mesh_result_refuses_step(doc, mesh_source, tmp_path):
    obj = sar.make_resizable(mesh_source)
    with pytest.raises(ResizeError, match="STEP needs an exact solid"):
        export.export_result(obj, tmp_path / "out.step")
    assert export.export_result(obj, tmp_path / "out.stl")["is_watertight"]


def test_variants_from_a_parameter_set_file(doc, solid, tmp_path):
    sets = tmp_path / "sets.json"
    sets.write_text(json.dumps({"fileFormatVersion": "1", "parameterSets": {
        "narrow": {"width": "80"}, "long low": {"width": "300", "height": "30"},
        "impossible": {"width": "4"}}}))
    obj = sar.make_resizable(solid)
    made = variants.make_variants(obj, variants.sets_from_openscad(sets))
    labels = {v.Label: v for v in made}
    # the impossible set gets no object (none at the source's size either)
    assert set(labels) == {f"{obj.Label}_narrow", f"{obj.Label}_long low"}
    assert not doc.getObjectsByLabel(f"{obj.Label}_impossible")
    assert extents(labels[f"{obj.Label}_long low"].Shape.BoundBox) == pytest.approx((300, 60, 30), abs=1e-9)
    # side by side along x, in order, each a gap (10% of the source's width) after the one
    # before, not on top of each other
    row = [obj] + made
    boxes = [o.Shape.BoundBox for o in row]
    for before, after in zip(boxes, boxes[1:]):
        assert after.XMin - before.XMax == pytest.approx(10.0, abs=1e-6)
        assert (after.YMin, after.ZMin) == pytest.approx((before.YMin, before.ZMin), abs=1e-9)
    assert [round(b.XLength, 6) for b in boxes] == [100.0, 80.0, 300.0]
    reports = variants.export_variants(obj, variants.sets_from_openscad(sets), tmp_path / "out", "step")
    by_name = {r["name"]: r for r in reports}
    assert by_name["narrow"]["is_watertight"] and (tmp_path / "out" / "narrow.step").exists()
    assert (tmp_path / "out" / "long_low.step").exists()
    assert by_name["impossible"]["error"].startswith("cannot make the Width 4 mm: it must stay above 10 mm")


def test_variants_from_a_spreadsheet_table(doc, solid):
    sheet = doc.addObject("Spreadsheet::Sheet", "Sizes")
    for address, value in {"A1": "Name", "B1": "Width", "C1": "Height", "A2": "small",
                           "B2": "70", "C2": "35", "A3": "large", "B3": "=2*110"}.items():
        sheet.set(address, value)
    doc.recompute()
    assert variants.sets_from_spreadsheet(sheet) == {"small": (70.0, None, 35.0),
                                                      "large": (220.0, None, None)}
    obj = sar.make_resizable(solid)
    made = variants.make_variants(obj, variants.sets_from_spreadsheet(sheet))
    assert [round(v.Shape.BoundBox.XLength, 6) for v in made] == [70.0, 220.0]


def test_a_bench_mesh_stretches_its_seat_not_its_legs(doc):
    bench = furniture.bench()
    src = doc.addObject("Mesh::Feature", "Bench")
    src.Mesh = Mesh.Mesh(bench.tessellate(0.2))
    doc.recompute()
    obj = sar.make_resizable(src)
    obj.Width = 2000.0
    doc.recompute()
    assert ok(obj)
    points = obj.Mesh.Topology[0]
    # the legs keep their 50 mm diameter: the points below the seat span two 50 mm bands per side
    xs = sorted(p.x for p in points if p.z < 300)
    assert xs[0] == pytest.approx(35.0, abs=1e-3) and xs[-1] == pytest.approx(2000 - 35.0, abs=1e-3)
    left = [x for x in xs if x < 1000]
    assert max(left) - min(left) == pytest.approx(50.0, abs=1e-3)
    assert math.isclose(obj.Mesh.BoundBox.XLength, 2000.0, abs_tol=1e-3)


def test_a_new_source_starts_at_its_own_size(doc, solid):
    obj = sar.make_resizable(solid)
    obj.Width = 150.0
    doc.recompute()
    other = doc.addObject("Part::Feature", "Plank")
    other.Shape = furniture.rounded_box(300.0, 80.0, 20.0, 4.0)
    doc.recompute()
    obj.Source = other
    doc.recompute()
    assert ok(obj)
    assert (obj.Width.Value, obj.Depth.Value, obj.Height.Value) == pytest.approx((300, 80, 20))
    assert extents(obj.Shape.BoundBox) == pytest.approx((300, 80, 20), abs=1e-9)
    assert "Touched" not in obj.State


def test_natural_frame_sizes_a_turned_part_along_its_own_faces(doc, rounded_shape):
    turned = rounded_shape.copy()
    turning = FreeCAD.Matrix()
    turning.rotateZ(math.radians(4.0))
    turned.transformShape(turning, True)  # drawn 4 degrees off in the geometry, not the placement
    src = doc.addObject("Part::Feature", "Turned")
    src.Shape = turned
    mesh = doc.addObject("Mesh::Feature", "TurnedMesh")
    mesh.Mesh = Mesh.Mesh(turned.tessellate(0.05))
    doc.recompute()
    solid, meshed = sar.make_resizable(src), sar.make_resizable(mesh)
    for obj in (solid, meshed):
        assert obj.Width.Value > 100.5  # own frame: the turned box's x extent
        obj.Frame = "Natural"
        doc.recompute()
        assert ok(obj), obj.Status
        # sizes the user never set follow the part's size in the new frame, so the part is not
        # stretched by the frame change (keeping 100.5 would stretch it by 0.5 mm)...
        assert (obj.Width.Value, obj.Depth.Value) == pytest.approx((100.0, 60.0), abs=1e-5)
        assert "source size" in obj.Status
        assert any("natural frame: turned 4.000 degrees" in n for n in obj.Notes)
        obj.Width = 160.0
        doc.recompute()
        assert ok(obj), obj.Status
    assert solid.Shape.Volume == pytest.approx(turned.Volume + 60.0 * AREA, rel=1e-7)
    assert meshed.Mesh.Volume == pytest.approx(mesh.Mesh.Volume + 60.0 * AREA, rel=1e-3)
    assert solid.SlabFrame.Rotation.Angle == pytest.approx(math.radians(4.0), abs=1e-9)
    # a variant has the same analysis settings (ANALYSIS_PROPERTIES), the frame too
    (wide,) = variants.make_variants(solid, {"wide": (180.0, None, None)})
    assert wide.Frame == "Natural" and ok(wide), wide.Status
    assert wide.Shape.Volume == pytest.approx(turned.Volume + 80.0 * AREA, rel=1e-7)


def test_an_imported_step_is_a_solid_source(doc, rounded_shape, tmp_path):
    import Import

    from SARWorkbench.brep.stepfile import write_step

    path = tmp_path / "part.step"
    write_step(rounded_shape, path)
    Import.insert(str(path), doc.Name)
    imported = [o for o in doc.Objects if o.isDerivedFrom("Part::Feature")][-1]
    obj = sar.make_resizable(imported)
    obj.Depth = 90.0
    doc.recompute()
    assert ok(obj)
    area_y = furniture.rounded_box_cross_section(100.0, 40.0, 5.0)
    assert obj.Shape.Volume == pytest.approx(rounded_shape.Volume + 30.0 * area_y, rel=1e-7)


def test_parts_without_slabs_or_thickness_stay_valid_at_their_size(doc):
    ball = doc.addObject("Part::Feature", "Ball")
    ball.Shape = Part.makeSphere(10.0)  # nothing straight: no slab on any axis
    flat = doc.addObject("Mesh::Feature", "Flat")
    triangle = Mesh.Mesh()
    triangle.addFacet(V(0, 0, 0), V(10, 0, 0), V(0, 10, 0))  # no thickness along z
    flat.Mesh = triangle
    doc.recompute()
    sphere, sheet = sar.make_resizable(ball), sar.make_resizable(flat)
    assert ok(sphere) and sphere.Status.startswith("OK")
    assert ok(sheet) and sheet.Status.startswith("OK")
    sphere.Width = 30.0
    sheet.Width = 25.0
    doc.recompute()
    assert refused(sphere) and "cannot make the Width" in sphere.Status
    assert ok(sheet) and sheet.Mesh.BoundBox.XLength == pytest.approx(25.0)


@pytest.mark.parametrize("kind", ["solid", "mesh"])
def test_a_resizable_follows_its_source(doc, kind):
    """A new shape or mesh in the source recomputes the Resizable; sizes the user never set
    follow the source's new size, a size the user set stays the target."""
    def geometry(width, height):
        shape = furniture.rounded_box(width, 60.0, height, 5.0)
        return shape if kind == "solid" else Mesh.Mesh(shape.tessellate(0.05))

    prop = "Shape" if kind == "solid" else "Mesh"
    src = doc.addObject("Part::Feature" if kind == "solid" else "Mesh::Feature", "Source")
    setattr(src, prop, geometry(100.0, 40.0))
    doc.recompute()
    obj = sar.make_resizable(src)
    obj.Depth = 80.0
    doc.recompute()
    setattr(src, prop, geometry(200.0, 50.0))
    assert "Touched" in obj.State  # the change reaches it before the recompute
    doc.recompute()
    assert ok(obj) and obj.Status.startswith("OK"), obj.Status
    assert (obj.Width.Value, obj.Depth.Value, obj.Height.Value) == pytest.approx((200, 80, 50))
    box = getattr(obj, prop).BoundBox
    assert extents(box) == pytest.approx((200, 80, 50), abs=1e-4)
    assert "Touched" not in obj.State
    # what it follows is a property (saved, undoable), hidden and read-only, not proxy state
    assert {"Hidden", "ReadOnly"} <= set(obj.getTypeOfProperty("FittedSize"))
    assert tuple(obj.FittedSize) == pytest.approx((200, 60, 50), abs=1e-6)
    assert obj.Proxy.dumps() == {"version": sar.VERSION}
    # an expression keeps driving its size
    obj.setExpression("Width", "150 mm")
    doc.recompute()
    setattr(src, prop, geometry(120.0, 30.0))
    doc.recompute()
    assert (obj.Width.Value, obj.Depth.Value, obj.Height.Value) == pytest.approx((150, 80, 30))


def test_a_compound_with_a_loose_face_is_refused(doc):
    box = furniture.rounded_box(100.0, 50.0, 30.0, 5.0)
    src = doc.addObject("Part::Feature", "WithFace")
    src.Shape = Part.makeCompound([box, Part.makePlane(20, 20, V(0, 0, 60))])
    doc.recompute()
    names = [o.Name for o in doc.Objects]
    with pytest.raises(ResizeError, match="1 face outside any solid"):
        sar.make_resizable(src)
    assert [o.Name for o in doc.Objects] == names


@pytest.mark.parametrize("kind", ["solid", "mesh"])
def test_any_failure_of_the_first_analysis_leaves_nothing_behind(doc, solid, mesh_source, kind,
                                                                   monkeypatch):
    """Not only refusals: an OCC error or a mesh FreeCAD cannot hand over (injected into our
    own code, FreeCAD itself is real) leaves no half-made object and names the source."""
    from SARWorkbench import brep
    from SARWorkbench.brep import meshkernel

    def occ_fails(*args, **kwargs):
        raise Part.OCCError("BRep_API: command not done")

    def dump_fails(*args, **kwargs):
        raise meshkernel.MeshFormatError("not a FreeCAD mesh dump")

    if kind == "solid":
        monkeypatch.setattr(brep, "analyze_shape", occ_fails)
    else:
        monkeypatch.setattr(meshkernel, "dump", dump_fails)
    source = solid if kind == "solid" else mesh_source
    names = [o.Name for o in doc.Objects]
    with pytest.raises(RuntimeError, match=f"cannot make {source.Label} resizable: "
                                           f"{'OCCError' if kind == 'solid' else 'MeshFormatError'}"):
        sar.make_resizable(source)
    assert [o.Name for o in doc.Objects] == names


def test_the_display_map_is_the_cores_map(doc, mesh_source):
    """Slab boxes and result bounds use the core's maps: the map of the source's points is the
    core's resize of them."""
    import numpy as np

    from SARWorkbench.core import axismap
    from SARWorkbench.core import resize
    from SARWorkbench.freecad.display import mapped_bounds

    obj = sar.make_resizable(mesh_source)
    cache = obj.Proxy.analysis(obj)
    size = (230.0, 45.0, 70.0)
    deltas, offsets = axismap.steps(cache.analysis, size, "center")
    moved = resize(cache.mesh, cache.analysis, size, anchor="center", uv="off").vertices
    samples = cache.analysis.sample_points()
    for i, axis in enumerate(cache.axes):
        mapped = axismap.mapped(axis, deltas[i], offsets[i], samples[:, i])
        np.testing.assert_allclose(mapped, moved[:, i], rtol=0, atol=1e-9)
        assert axismap.mapped(axis, deltas[i], offsets[i], float(axis.lo)) == pytest.approx(moved[:, i].min())
    box = mapped_bounds(cache.axes, deltas, offsets,
                        np.array([[a.lo for a in cache.axes], [a.hi for a in cache.axes]]))
    np.testing.assert_allclose(box, [moved.min(axis=0), moved.max(axis=0)], atol=1e-9)


