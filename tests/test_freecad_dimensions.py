"""A Resizable's named dimensions (the Dimensions group) and Kind, against the real FreeCAD App
modules: a dining chair's mesh whose seat height is set alone, by hand, by a spreadsheet, undone,
saved and reopened; a sofa's solid refusing them in one line."""

import numpy as np
import pytest

from tests.freecad_scripts.support import require_freecad

FreeCAD = require_freecad()
import Mesh  # noqa: E402

import SARWorkbench.freecad as sar  # noqa: E402
from SARWorkbench.core import analyze, resize  # noqa: E402
from tests.freecad_scripts import furniture  # noqa: E402

from .test_core_function import family_stl  # noqa: E402

pytestmark = pytest.mark.freecad

#: FreeCAD keeps mesh points as float32: positions agree to this share of the model's size
FLOAT32 = 1e-6


@pytest.fixture(scope="module")
def chair_file(tmp_path_factory):
    return family_stl("chair", tmp_path_factory.mktemp("chair"))


@pytest.fixture
def doc():
    document = FreeCAD.newDocument("SARDimensions")
    name = document.Name
    yield document
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


@pytest.fixture
def chair(doc, chair_file):
    source = doc.addObject("Mesh::Feature", "Chair")
    source.Mesh = Mesh.Mesh(str(chair_file))
    doc.recompute()
    obj = sar.make_resizable(source)
    doc.recompute()
    return source, obj


def points(feature):
    return np.array([tuple(p.Vector) for p in feature.Mesh.Points])


def engine(source, size=(None, None, None), dims=None, kind=None):
    """What the engine makes of the source mesh (as FreeCAD holds it)."""
    from SARWorkbench.core import Mesh as CoreMesh

    mesh = CoreMesh(points(source), np.array([f.PointIndices for f in source.Mesh.Facets]))
    return resize(mesh, analyze(mesh, kind=kind), size, dims=dims).vertices


def dimension_properties(obj):
    return {p: getattr(obj, p).Value for p in obj.PropertiesList if obj.getGroupOfProperty(p) == "Dimensions"}


def test_the_dimensions_group_has_one_length_per_named_dimension(chair):
    source, obj = chair
    found = analyze(Mesh_of(source)).dimensions
    shown = dimension_properties(obj)
    assert set(shown) == {"".join(w.capitalize() for w in d.name.split("_")) for d in found}
    assert shown["SeatHeight"] == pytest.approx(460.0, abs=1e-6)
    assert obj.getTypeIdOfProperty("SeatHeight") == "App::PropertyLength"
    assert "floor to the seat" in obj.getDocumentationOfProperty("SeatHeight")
    assert obj.Kind == "Auto" and "Seating" in obj.getEnumerationsOfProperty("Kind")


def Mesh_of(source):
    from SARWorkbench.core import Mesh as CoreMesh

    return CoreMesh(points(source), np.array([f.PointIndices for f in source.Mesh.Facets]))


def test_a_seat_height_changes_the_legs_alone_and_the_height_follows(doc, chair):
    source, obj = chair
    obj.SeatHeight = 500.0
    doc.recompute()
    assert obj.Status.startswith("OK") and "SeatHeight 460 -> 500 mm" in obj.Status
    size = float(np.ptp(points(source)[:, 2]))
    np.testing.assert_allclose(points(obj), engine(source, dims={"seat_height": 500.0}), atol=FLOAT32 * size)
    assert obj.Height.Value == pytest.approx(size + 40.0, abs=1e-6), "Height shows the size made"
    # another edit keeps it; a new seat height moves Height with it
    obj.Width = obj.Width.Value + 100.0
    obj.SeatHeight = 520.0
    doc.recompute()
    assert obj.Height.Value == pytest.approx(size + 60.0, abs=1e-6)
    assert obj.Mesh.BoundBox.ZLength == pytest.approx(size + 60.0, abs=1e-3)
    # a Height the user sets is kept: the back takes the rest, the seat stays at 520
    obj.Height = 1000.0
    doc.recompute()
    want = engine(source, (obj.Width.Value, None, 1000.0), {"seat_height": 520.0})
    np.testing.assert_allclose(points(obj), want, atol=FLOAT32 * 1000.0)
    assert obj.Height.Value == pytest.approx(1000.0)


def test_a_seat_height_out_of_reach_is_refused_in_one_line_and_put_back(doc, chair):
    _, obj = chair
    obj.SeatHeight = 480.0
    doc.recompute()
    before = points(obj)
    obj.SeatHeight = 10.0
    doc.recompute()
    assert obj.Status.startswith("Refused: cannot make the seat height 10 mm: it must stay above")
    assert "Invalid" not in obj.State
    assert obj.SeatHeight.Value == pytest.approx(480.0), "put back to the last good result's"
    np.testing.assert_array_equal(points(obj), before)


def test_a_spreadsheet_drives_the_seat_height(doc, chair):
    source, obj = chair
    sheet = doc.addObject("Spreadsheet::Sheet", "Params")
    sheet.set("B1", "450")
    sheet.setAlias("B1", "Seat")
    doc.recompute()
    obj.setExpression("SeatHeight", "Params.Seat")
    doc.recompute()
    size = float(np.ptp(points(source)[:, 2]))
    assert obj.Mesh.BoundBox.ZLength == pytest.approx(size - 10.0, abs=1e-3)
    sheet.set("B1", "490")
    doc.recompute()
    assert obj.SeatHeight.Value == pytest.approx(490.0)
    np.testing.assert_allclose(points(obj), engine(source, dims={"seat_height": 490.0}), atol=FLOAT32 * size)


def test_a_seat_height_is_undone(doc, chair):
    source, obj = chair
    doc.UndoMode = 1
    size = float(np.ptp(points(source)[:, 2]))
    doc.openTransaction("seat")
    obj.SeatHeight = 500.0
    doc.commitTransaction()
    doc.recompute()
    assert obj.Mesh.BoundBox.ZLength == pytest.approx(size + 40.0, abs=1e-3)
    doc.undo()
    doc.recompute()
    assert obj.SeatHeight.Value == pytest.approx(460.0)
    assert obj.Mesh.BoundBox.ZLength == pytest.approx(size, abs=1e-3)
    assert obj.Height.Value == pytest.approx(size, abs=1e-6), "the Height it drove goes back too"
    doc.redo()
    doc.recompute()
    assert obj.Mesh.BoundBox.ZLength == pytest.approx(size + 40.0, abs=1e-3)


def test_a_seat_height_is_saved_and_reopened(doc, chair, tmp_path):
    source, obj = chair
    obj.SeatHeight = 500.0
    doc.recompute()
    made = points(obj)
    path = str(tmp_path / "chair.FCStd")
    doc.saveAs(path)
    name = obj.Name
    FreeCAD.closeDocument(doc.Name)
    reopened = FreeCAD.openDocument(path)
    try:
        again = reopened.getObject(name)
        assert again.SeatHeight.Value == pytest.approx(500.0)
        assert again.getGroupOfProperty("SeatHeight") == "Dimensions"
        np.testing.assert_allclose(points(again), made, atol=1e-9)
        again.SeatHeight = 520.0
        reopened.recompute()
        assert again.Status.startswith("OK")
        assert again.Mesh.BoundBox.ZLength == pytest.approx(np.ptp(made[:, 2]) + 20.0, abs=1e-3)
    finally:
        FreeCAD.closeDocument(reopened.Name)


def test_kind_other_drops_the_dimensions_and_the_height_rule(doc, chair):
    source, obj = chair
    obj.Height = 1000.0
    doc.recompute()
    seating = points(obj)
    obj.Kind = "Other"
    doc.recompute()
    assert obj.Status.startswith("OK") and dimension_properties(obj) == {}
    other = points(obj)
    size = float(np.ptp(points(source)[:, 2]))
    np.testing.assert_allclose(other, engine(source, (None, None, 1000.0), kind="other"), atol=FLOAT32 * size)
    np.testing.assert_allclose(seating, engine(source, (None, None, 1000.0)), atol=FLOAT32 * size)
    assert not np.allclose(seating, other), "seating keeps the seat's height; other does not"


def test_exact_solids_refuse_a_dimension_in_one_line(doc):
    source = doc.addObject("Part::Feature", "Sofa")
    source.Shape = furniture.sofa()
    doc.recompute()
    obj = sar.make_resizable(source)
    doc.recompute()
    shown = dimension_properties(obj)
    assert "SeatHeight" in shown, shown
    volume = obj.Shape.Volume
    obj.SeatHeight = shown["SeatHeight"] + 50.0
    doc.recompute()
    assert obj.Status.startswith("Refused: SeatHeight: named dimensions resize meshes"), obj.Status
    assert "\n" not in obj.Status and "Invalid" not in obj.State
    assert obj.SeatHeight.Value == pytest.approx(shown["SeatHeight"])
    assert obj.Shape.Volume == pytest.approx(volume)
    obj.Width = 2000.0   # its sizes still work
    doc.recompute()
    assert obj.Status.startswith("OK") and obj.Shape.BoundBox.XLength == pytest.approx(2000.0, abs=1e-6)
