"""Furniture as designers build it in FreeCAD, resized as one piece: PartDesign bodies, Part
primitives in lists, App::Parts (placed or not), groups, compounds, links and a MultiFuse, all
made with FreeCAD's own tools (tests/freecad_scripts/documents.py), against the real FreeCAD."""

import json
import subprocess
import sys

import pytest

from tests.freecad_scripts.support import require_freecad

FreeCAD = require_freecad()
import Mesh  # noqa: E402
import Part  # noqa: E402

import SARWorkbench.freecad as sar  # noqa: E402
from SARWorkbench.ops.cutlist import read_cutlist  # noqa: E402
from SARWorkbench.freecad import cache, export, keys, parts, variants  # noqa: E402
from tests.freecad_scripts import documents  # noqa: E402

pytestmark = pytest.mark.freecad
V = FreeCAD.Vector
#: OCC integrates volumes of planes and cylinders to ~1e-12 relative; 1e-9 is far below what a
#: missed slab, a wrong cut or a lost face would change.
VOLUME_RTOL = 1e-9
LENGTH_TOL = 1e-6
#: Growing and shrinking factors tried on every axis (all above the furniture's minimum sizes).
FACTORS = (1.25, 0.85)


def _partdesign_table(doc):
    return documents.partdesign_table(doc)


def _partdesign_chair(doc):
    return documents.partdesign_chair(doc)


def _partdesign_bench(doc):
    return documents.partdesign_bench(doc)


def _listed(doc):
    return documents.part_table(doc)


def _in_app_part(doc):
    container = doc.addObject("App::Part", "Table")
    documents.part_table(doc, container=container)
    return container


def _in_placed_app_part(doc):
    container = documents.placed_container(doc, "Table", (300.0, 2000.0, 0.0), 30.0)
    documents.part_table(doc, container=container)
    return container


def _through_link(doc):
    container = documents.placed_container(doc, "Table", (0.0, 2000.0, 0.0))
    documents.part_table(doc, container=container)
    link = doc.addObject("App::Link", "TableLink")
    link.LinkedObject = container
    link.Placement = FreeCAD.Placement(V(4000.0, -500.0, 0.0), FreeCAD.Rotation(V(0, 0, 1), 90.0))
    doc.recompute()
    return link


def _in_group(doc):
    group = doc.addObject("App::DocumentObjectGroup", "Table")
    documents.part_table(doc, container=group)
    return group


def _compound(doc):
    compound = doc.addObject("Part::Compound", "Table")
    compound.Links = documents.part_table(doc)
    doc.recompute()
    return compound


def _multifuse_in_placed_container(doc):
    container = documents.placed_container(doc, "Room", (0.0, 2000.0, 0.0), 30.0)
    return documents.multifuse_table(doc, "Fused", container)


FURNITURE = {
    "partdesign-table": _partdesign_table,
    "partdesign-chair": _partdesign_chair,
    "partdesign-bench": _partdesign_bench,
    "five-listed": _listed,
    "app-part": _in_app_part,
    "placed-app-part": _in_placed_app_part,
    "link": _through_link,
    "group": _in_group,
    "compound": _compound,
    "multifuse-in-placed-container": _multifuse_in_placed_container,
}


class Made:
    """A document with one piece of furniture and its Resizable, and what the source was."""

    def __init__(self, kind):
        self.doc = FreeCAD.newDocument(f"SAR_{kind.replace('-', '_')}")
        self.source = FURNITURE[kind](self.doc)
        self.obj = sar.make_resizable(self.source)
        cache = self.obj.Proxy._cache
        self.compound = cache.compound.copy()  # the source's solids in the Resizable's frame
        self.axes = cache.axes
        self.extents = [float(a.extent) for a in self.axes]
        self.source_solids = [s.copy() for s in self.compound.Solids]

    def close(self):
        if self.doc.Name in FreeCAD.listDocuments():
            FreeCAD.closeDocument(self.doc.Name)


@pytest.fixture(scope="module", params=sorted(FURNITURE))
def made(request):
    piece = Made(request.param)
    yield request.param, piece
    piece.close()


def same_placement(a, b, tol):
    ma, mb = a.toMatrix(), b.toMatrix()
    return all(abs(x - y) <= tol for x, y in zip(ma.A, mb.A))


def local(shape):
    out = shape.copy()
    out.Placement = FreeCAD.Placement()
    return out


def expected_volume(solids, axis, i, delta):
    """The source's volume plus, per active slab, its growth times its cross-section (the
    source's volume inside the slab over its length: the slab's pieces are prisms)."""
    total = sum(s.Volume for s in solids)
    box = Part.makeCompound(solids).BoundBox
    lows = [box.XMin - 1, box.YMin - 1, box.ZMin - 1]
    size = [box.XLength + 2, box.YLength + 2, box.ZLength + 2]
    for slab in axis.active_slabs:
        corner = list(lows)
        corner[i] = slab.lo
        extent = list(size)
        extent[i] = slab.length
        cell = Part.makeBox(*extent, V(*corner))
        inside = sum(s.common(cell).Volume for s in solids)
        from SARWorkbench.core import axismap

        # a slab's growth: its share of each stage of the change (a deep shrink has two)
        total += (axismap.new_length(axis, slab, delta) - slab.length) * inside / slab.length
    return total


def cylinders(shape):
    """(radius, axis direction, axis position across it) of every cylindrical face."""
    out = []
    for face in shape.Faces:
        surface = face.Surface
        if isinstance(surface, Part.Cylinder):
            out.append((surface.Radius, tuple(abs(c) for c in surface.Axis), tuple(surface.Center)))
    return out


@pytest.mark.parametrize("factor", FACTORS)
@pytest.mark.parametrize("i", [0, 1, 2])
def test_each_axis_up_and_down_moves_every_part_by_one_map(made, i, factor):
    kind, piece = made
    obj, doc = piece.obj, piece.doc
    name = sar.SIZE_NAMES[i]
    target = piece.extents[i] * factor
    axis = piece.axes[i]
    assert target > axis.min_extent, f"{kind}: {name} {target} is below the minimum"
    setattr(obj, name, target)
    doc.recompute()
    try:
        assert obj.Status.startswith("OK"), obj.Status
        result = local(obj.Shape)
        box = result.BoundBox
        expected = list(piece.extents)
        expected[i] = target
        assert [box.XLength, box.YLength, box.ZLength] == pytest.approx(expected, abs=LENGTH_TOL)
        source_box = piece.compound.BoundBox
        # anchor Min: the low corner stays where the source's is
        assert (box.XMin, box.YMin, box.ZMin) == pytest.approx(
            (source_box.XMin, source_box.YMin, source_box.ZMin), abs=LENGTH_TOL)
        # every solid valid, as many as the source, with the source's faces (none merged)
        solids = result.Solids
        assert len(solids) == len(piece.source_solids)
        for before, after in zip(piece.source_solids, solids):
            assert after.isValid() and all(sh.isClosed() for sh in after.Shells)
            assert len(after.Faces) == len(before.Faces)
            assert sorted(type(f.Surface).__name__ for f in after.Faces) == \
                sorted(type(f.Surface).__name__ for f in before.Faces)
        delta = target - piece.extents[i]
        volume = expected_volume(piece.source_solids, axis, i, delta)
        assert result.Volume == pytest.approx(volume, rel=VOLUME_RTOL)
        # the rounded features (legs, fillets) keep their radius and move with the map
        from SARWorkbench.core import axismap

        offset = 0.0  # anchor Min
        moved = []
        for radius, direction, centre in cylinders(piece.compound):
            if direction[i] > 0.5:  # along the resized axis: stretched, axis line unchanged
                moved.append((round(radius, 6), direction, tuple(round(c, 4) for k, c in enumerate(centre)
                                                                 if k != i)))
                continue
            shifted = list(centre)
            shifted[i] = axismap.mapped(axis, delta, offset, centre[i])
            moved.append((round(radius, 6), direction, tuple(round(c, 4) for c in shifted)))
        found = []
        for radius, direction, centre in cylinders(result):
            if direction[i] > 0.5:
                found.append((round(radius, 6), direction, tuple(round(c, 4) for k, c in enumerate(centre)
                                                                 if k != i)))
            else:
                found.append((round(radius, 6), direction, tuple(round(c, 4) for c in centre)))
        assert sorted(found) == sorted(moved)
    finally:
        setattr(obj, name, piece.extents[i])
        doc.recompute()


def test_the_result_stands_where_the_source_stands(made):
    """Made in the source's container, at the source's global placement: at the source's own
    size it covers the source exactly, in the document."""
    kind, piece = made
    obj, source = piece.obj, piece.source
    found = parts.assembly_of(source)
    if found.parent is not None:
        assert obj in found.parent.Group, kind
    if isinstance(source, list):
        expected, reference = FreeCAD.Placement(), [_global_shape(o) for o in source]
    elif parts.is_link(source):  # a link at the top level: its placement is its global one
        expected, reference = FreeCAD.Placement(source.Placement), [Part.getShape(source)]
    else:
        # a group has no placement of its own: its Resizable stands in the group's holder
        expected = source.getGlobalPlacement() if hasattr(source, "getGlobalPlacement") else FreeCAD.Placement()
        reference = [_global_shape(p.obj) for p in found.parts]
    assert same_placement(obj.getGlobalPlacement(), expected, 1e-9), kind
    reference = Part.makeCompound(reference)
    result = _global_shape(obj)
    a, b = result.BoundBox, reference.BoundBox
    assert [a.XMin, a.YMin, a.ZMin, a.XMax, a.YMax, a.ZMax] == pytest.approx(
        [b.XMin, b.YMin, b.ZMin, b.XMax, b.YMax, b.ZMax], abs=1e-6), kind
    assert result.Volume == pytest.approx(reference.Volume, rel=1e-12)
    assert result.common(reference).Volume == pytest.approx(reference.Volume, rel=1e-9)


def _global_shape(obj):
    """An object's shape where the document shows it (its containers' placements applied)."""
    shape = obj.Shape.copy()
    parent = obj.getParentGeoFeatureGroup()
    if parent is not None and not parent.isDerivedFrom("PartDesign::Body"):
        shape.Placement = parent.getGlobalPlacement().multiply(shape.Placement)
    return shape


def test_save_reopen_and_edit_without_analysing_again(made, tmp_path):
    kind, piece = made
    doc, obj = piece.doc, piece.obj
    obj.Width = piece.extents[0] * 1.1
    doc.recompute()
    volume, name = obj.Shape.Volume, obj.Name
    path = str(tmp_path / f"{kind}.FCStd")
    doc.saveAs(path)
    assert json.loads(obj.AnalysisState)["key"]  # the analysis is kept in the document saved
    FreeCAD.closeDocument(doc.Name)
    piece.doc = reopened = FreeCAD.openDocument(path)
    piece.obj = obj = reopened.getObject(name)
    assert obj.Shape.Volume == pytest.approx(volume, rel=1e-12)
    # made ready while the document opened: the analysis and the plans read from the document
    prepared = cache.SHARED[keys.analysis_key(obj, keys.assembly(obj))]
    assert prepared.restored
    assert prepared.resizer.source_plans(), "no plan made while opening"
    assert set(prepared.resizer.source_plans().values()) <= {"kept", "cut"}
    obj.Width = piece.extents[0] * 1.2
    reopened.recompute()
    assert obj.Status.startswith("OK"), obj.Status
    assert obj.Proxy._cache is prepared, "reopening analysed the parts again"
    assert "analysis read from the document" in obj.Notes[-1]
    assert local(obj.Shape).BoundBox.XLength == pytest.approx(piece.extents[0] * 1.2, abs=LENGTH_TOL)
    delta = piece.extents[0] * 0.2
    assert local(obj.Shape).Volume == pytest.approx(
        expected_volume(piece.source_solids, piece.axes[0], 0, delta), rel=VOLUME_RTOL)
    piece.axes = obj.Proxy._cache.axes
    obj.Width = piece.extents[0]
    reopened.recompute()


@pytest.fixture
def doc():
    document = FreeCAD.newDocument("SARParts")
    name = document.Name
    yield document
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


def test_a_hidden_part_is_still_a_part(doc):
    container = doc.addObject("App::Part", "Table")
    pieces = documents.part_table(doc, container=container)
    pieces[3].Visibility = False  # Part.getShape of the container drops it: the old bug
    assert len(Part.getShape(container).Solids) == 4
    obj = sar.make_resizable(container)
    assert list(obj.PartNames) == [p.Label for p in pieces]
    obj.Width = 2000.0
    doc.recompute()
    assert len(obj.Shape.Solids) == 5 and obj.Status.startswith("OK")
    legs = sorted(round(s.BoundBox.XMin, 6) for s in obj.Shape.Solids[1:])
    assert legs == pytest.approx([45.0, 45.0, 1905.0, 1905.0])


def test_a_part_selected_with_its_container_counts_once(doc):
    container = doc.addObject("App::Part", "Table")
    pieces = documents.part_table(doc, container=container)
    obj = sar.make_resizable([container, pieces[0]])
    assert list(obj.PartNames) == [p.Label for p in pieces]


def test_a_container_gives_a_container_of_resized_parts(doc):
    container = documents.placed_container(doc, "Table", (0.0, 2000.0, 0.0), 30.0)
    pieces = documents.part_table(doc, container=container)
    obj = sar.make_resizable(container)
    resized = obj.PartsContainer
    assert resized.isDerivedFrom("App::Part") and same_placement(resized.Placement, container.Placement, 1e-12)
    assert [c.Label for c in resized.Group] == [f"{p.Label}_resized" for p in pieces]
    obj.Width = 1800.0
    doc.recompute()
    for child, piece in zip(resized.Group, pieces):
        assert same_placement(child.Placement, piece.Placement, 1e-12)  # the parts' own placements
        assert child.Shape.isValid() and child.Shape.Volume > 0
    # the parts, where they stand in their container, are the Resizable's result (both in the
    # container's own frame)
    together = Part.makeCompound([c.Shape for c in resized.Group])
    box, expected = together.BoundBox, local(obj.Shape).BoundBox
    assert [box.XMin, box.XMax, box.YMin, box.YMax] == pytest.approx(
        [expected.XMin, expected.XMax, expected.YMin, expected.YMax], abs=1e-6)
    assert together.Volume == pytest.approx(obj.Shape.Volume, rel=1e-12)
    # the far legs moved 400 mm along the table's own x; they are still 25 mm round
    far = resized.Group[3]
    assert local(far.Shape).BoundBox.XMin == pytest.approx(-25.0 + 400.0, abs=1e-6)
    assert {round(r, 9) for r, _, _ in cylinders(far.Shape)} == {25.0}


def test_meshes_in_a_container_resize_as_meshes(doc):
    container = doc.addObject("App::Part", "MeshTable")
    for piece in documents.part_table(doc, "Solid"):
        mesh = doc.addObject("Mesh::Feature", piece.Name.replace("Solid", "Mesh"))
        mesh.Mesh = Mesh.Mesh(local(piece.Shape).tessellate(0.5))
        mesh.Placement = piece.Placement
        container.addObject(mesh)
    doc.recompute()
    obj = sar.make_resizable(container)
    assert obj.TypeId == "Mesh::FeaturePython" and len(obj.PartNames) == 5
    obj.Width = 2000.0
    doc.recompute()
    assert obj.Status.startswith("OK") and obj.Watertight
    box = obj.Mesh.BoundBox
    assert (box.XLength, box.YLength, box.ZLength) == pytest.approx((2000.0, 800.0, 750.0), abs=1e-3)
    assert obj.Mesh.CountFacets == sum(m.Mesh.CountFacets for m in container.Group)
    legs = [c for c in obj.PartsContainer.Group if "Leg" in c.Label]
    far = max(legs, key=lambda c: c.Mesh.BoundBox.XMin)
    assert far.Mesh.BoundBox.XMin == pytest.approx(1930.0 - 25.0, abs=1e-3)


def test_solids_and_meshes_together(doc, tmp_path):
    top, *legs = documents.part_table(doc)
    meshes = []
    for leg in legs:
        mesh = doc.addObject("Mesh::Feature", f"{leg.Name}Mesh")
        mesh.Mesh = Mesh.Mesh(local(leg.Shape).tessellate(0.5))
        mesh.Placement = leg.Placement
        meshes.append(mesh)
    doc.recompute()
    obj = sar.make_resizable([top] + meshes)
    obj.Width = 1800.0
    doc.recompute()
    assert obj.Status.startswith("OK"), obj.Status
    assert local(obj.Shape).BoundBox.XLength == pytest.approx(1800.0, abs=1e-9)  # the exact top
    assert obj.ResultMesh.BoundBox.XMax == pytest.approx(1800.0 - 70.0 + 25.0, abs=1e-3)
    reports = export.export_parts(obj, tmp_path / "table.step")
    assert [r["format"] for r in reports] == ["STEP"] + ["STL"] * 4  # a mesh has no exact solid
    assert all(r["is_watertight"] for r in reports)
    with pytest.raises(sar.ResizeError, match="holds a mesh"):
        export.export_result(obj, tmp_path / "all.step")
    assert export.export_result(obj, tmp_path / "all.stl")["is_watertight"]


def test_export_one_file_per_part_for_manufacturing(doc, tmp_path):
    container = doc.addObject("App::Part", "Table")
    pieces = documents.part_table(doc, container=container)
    obj = sar.make_resizable(container)
    obj.Width, obj.Depth = 1700.0, 900.0
    doc.recompute()
    reports = export.export_parts(obj, tmp_path / "table.step")
    assert [r["part"] for r in reports] == [p.Label for p in pieces]
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == sorted([f"table-{p.Label}.step" for p in pieces] + ["table-cutlist.csv"])
    assert {r["cutlist"] for r in reports} == {str(tmp_path / "table-cutlist.csv")}
    top = Part.read(str(tmp_path / "table-Top.step"))
    assert (top.BoundBox.XLength, top.BoundBox.YLength) == pytest.approx((1700.0, 900.0), abs=1e-6)
    assert top.Volume == pytest.approx(1700.0 * 900.0 * 40.0, rel=1e-9)
    leg = Part.read(str(tmp_path / "table-Leg4.step"))  # the far corner, moved
    assert (leg.BoundBox.XMin, leg.BoundBox.YMin) == pytest.approx((1700 - 95.0, 900 - 95.0), abs=1e-6)
    assert leg.Volume == pytest.approx(pieces[4].Shape.Volume, rel=1e-9)
    one = export.export_result(obj, tmp_path / "whole.step")
    assert one["is_watertight"] and len(Part.read(one["path"]).Solids) == 5


def _cabinet_rows(path):
    return {row["name"]: row for row in read_cutlist(path.read_text(encoding="utf-8"))}


def test_the_manufacturing_export_writes_the_cut_list_of_a_resized_cabinet(doc, tmp_path):
    """A cabinet of Part boxes and feet in an App::Part, resized to two widths and exported for
    manufacturing: the boards' thicknesses and depths stay, the boards across the width grow by
    exactly the stretch, the sides and feet keep their size, identical parts are counted; the
    rows are those ``sar parts`` measures on the same solids written as one STEP file."""
    c = documents.CABINET
    container = doc.addObject("App::Part", "Cabinet")
    boards = documents.part_cabinet(doc, container=container)
    obj = sar.make_resizable(container)
    t, depth = c["board"], c["depth"] - c["back"]
    for width in (600.0, 1250.0):
        obj.Width = width
        doc.recompute()
        assert obj.Status.startswith("OK"), obj.Status
        stretch = width - c["width"]
        out = tmp_path / f"{width:.0f}"
        out.mkdir()
        reports = export.export_parts(obj, out / "cabinet.step")
        assert len(reports) == len(boards) == 11
        rows = _cabinet_rows(out / "cabinet-cutlist.csv")
        inner = c["width"] - 2 * t + stretch
        expected = {  # name: quantity, sorted dimensions, material, board
            "Side": (2, (c["height"], depth, t), "birch plywood 18", True),
            "Bottom / Top": (2, (inner, depth, t), "birch plywood 18", True),
            "Shelf": (2, (inner, depth - c["shelf_setback"], t), "birch plywood 18", True),
            "Back": (1, (width, c["height"], c["back"]), "hardboard 6", True),
            "Foot": (4, (2 * c["foot_radius"], 2 * c["foot_radius"], c["foot"]), "", False),
        }
        assert sorted(rows) == sorted(expected)
        for name, (quantity, dimensions, material, is_board) in expected.items():
            row = rows[name]
            assert row["quantity"] == quantity, name
            # a board's dimensions to the csv's 0.01 mm; a round foot's box from its tessellation
            tol = 0.011 if is_board else 0.1
            assert row["dimensions_mm"] == pytest.approx(sorted(dimensions, reverse=True), abs=tol), name
            assert (row["material"], row["is_board"]) == (material, is_board), name
            assert len(row["files"]) == quantity and all((out / f).is_file() for f in row["files"])
        shelf = Part.read(str(out / rows["Shelf"]["files"][0]))
        assert shelf.isValid() and shelf.Volume == pytest.approx(inner * (depth - 20.0) * t, rel=VOLUME_RTOL)
        assert rows["Shelf"]["volume_mm3"] == pytest.approx(shelf.Volume, abs=0.5)
        # the same rows from ``sar parts`` reading the same solids back from one STEP file
        whole = export.export_result(obj, out / "whole.step")["path"]
        run = subprocess.run([sys.executable, "-m", "SARWorkbench", "parts", whole, "-o", str(out / "sar")],
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        theirs = read_cutlist((out / "sar" / "cutlist.csv").read_text(encoding="utf-8"))
        ours = list(rows.values())
        key = lambda r: (r["quantity"], r["dimensions_mm"], r["volume_mm3"], r["is_board"])  # noqa: E731
        assert sorted(map(key, theirs)) == sorted(map(key, ours))


def test_variants_of_furniture_of_parts(doc, tmp_path):
    pieces = documents.part_table(doc)
    obj = sar.make_resizable(pieces)
    sets = {"small": (1000.0, None, None), "large": (2200.0, 1000.0, None)}
    made = variants.make_variants(obj, sets)
    assert [list(v.Sources) for v in made] == [pieces, pieces]
    assert [local(v.Shape).BoundBox.XLength for v in made] == pytest.approx([1000.0, 2200.0], abs=1e-6)
    assert all(len(v.Shape.Solids) == 5 and v.Status.startswith("OK") for v in made)
    reports = variants.export_variants(obj, sets, tmp_path, "3mf")
    assert all(r["is_watertight"] for r in reports)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["large.3mf", "small.3mf"]


def test_the_face_structure_is_kept_so_references_keep_working(doc):
    """The chair's posts and legs are flush with its seat: PartDesign keeps their faces apart
    (41 + 8 faces); a refine would merge them (28). A sketch attached to a face of the result
    stays on that face through resizes."""
    chair = documents.partdesign_chair(doc)
    assert len(chair.Shape.removeSplitter().Faces) < len(chair.Shape.Faces)
    obj = sar.make_resizable(chair)
    assert len(obj.Shape.Faces) == len(chair.Shape.Faces)
    seat_top = documents.CHAIR["seat_z"] + documents.CHAIR["seat"]
    index = next(k for k, f in enumerate(obj.Shape.Faces)
                 if isinstance(f.Surface, Part.Plane) and abs(f.Surface.Axis.z) > 0.999
                 and abs(f.CenterOfMass.z - seat_top) < 1e-6 and f.Area > 1e4)
    sketch = doc.addObject("Sketcher::SketchObject", "OnTheSeat")
    sketch.Support = (obj, [f"Face{index + 1}"])
    sketch.MapMode = "FlatFace"
    doc.recompute()
    area = obj.Shape.Faces[index].Area
    for width in (600.0, 380.0):
        obj.Width = width
        doc.recompute()
        face = obj.Shape.Faces[index]
        assert len(obj.Shape.Faces) == len(chair.Shape.Faces)
        assert abs(face.Surface.Axis.z) > 0.999 and face.CenterOfMass.z == pytest.approx(seat_top)
        assert face.Area != pytest.approx(area)  # the seat's top grew or shrank with the width
        assert "Invalid" not in sketch.State
        assert sketch.Placement.Base.z == pytest.approx(seat_top, abs=1e-6)


def test_up_follows_the_placement_or_the_up_property(doc):
    """A part drawn with y up (a Y-up OBJ's numbers) stood up by its Placement: Height is its
    own y extent; Up = Z measures along its own z as before."""
    src = doc.addObject("Part::Feature", "StandingUp")
    block = Part.makeBox(1200.0, 750.0, 600.0)
    src.Shape = block.makeFillet(10.0, block.Edges)
    src.Placement = FreeCAD.Placement(V(0, 0, 0), FreeCAD.Rotation(V(1, 0, 0), 90.0))
    doc.recompute()
    obj = sar.make_resizable(src)
    assert obj.Up == "Auto"
    assert (obj.Width.Value, obj.Depth.Value, obj.Height.Value) == pytest.approx((1200.0, 600.0, 750.0))
    obj.Height = 900.0
    doc.recompute()
    assert obj.Status.startswith("OK"), obj.Status
    assert local(obj.Shape).BoundBox.YLength == pytest.approx(900.0, abs=1e-9)  # its own y
    assert obj.Shape.BoundBox.ZLength == pytest.approx(900.0, abs=1e-9)  # up in the document
    obj.Up = "Z"  # the sizes the user never set follow; the Height set stays the target
    doc.recompute()
    assert (obj.Width.Value, obj.Depth.Value, obj.Height.Value) == pytest.approx((1200.0, 750.0, 900.0))
    assert local(obj.Shape).BoundBox.ZLength == pytest.approx(900.0, abs=1e-9)


def test_a_mesh_in_cm_reads_in_mm_with_its_unit(doc, data):
    couch = doc.addObject("Mesh::Feature", "Couch")
    couch.Mesh = Mesh.Mesh(str(data / "corpus" / "couch2" / "couch2.obj"))
    couch.Placement = FreeCAD.Placement(V(0, 0, 0), FreeCAD.Rotation(V(1, 0, 0), 90.0))  # stood up
    doc.recompute()
    box = couch.Mesh.copy()
    box.Placement = FreeCAD.Placement()
    x, y, z = box.BoundBox.XLength, box.BoundBox.YLength, box.BoundBox.ZLength
    obj = sar.make_resizable(couch, unit="cm")
    assert (obj.Width.Value, obj.Depth.Value, obj.Height.Value) == pytest.approx((10 * x, 10 * z, 10 * y), rel=1e-6)
    assert any("SourceUnit" in note for note in obj.Notes)
    obj.Width = 2800.0
    doc.recompute()
    assert obj.Status.startswith("OK"), obj.Status
    assert obj.Mesh.BoundBox.XLength == pytest.approx(2800.0, abs=1e-2)
    assert obj.Mesh.BoundBox.ZLength == pytest.approx(10 * y, rel=1e-5)  # standing: its height is up


def test_preferences_give_the_defaults(doc):
    from SARWorkbench.freecad import preferences

    params = preferences.parameters()
    params.SetFloat("Epsilon", 0.035)
    params.SetFloat("ShortRun", 0.3)
    try:
        box = doc.addObject("Part::Box", "Box")
        doc.recompute()
        obj = sar.make_resizable(box)
        assert (obj.Epsilon, obj.ShortRun) == pytest.approx((0.035, 0.3))
    finally:
        params.RemFloat("Epsilon")
        params.RemFloat("ShortRun")
    assert (preferences.epsilon(), preferences.short_run()) == (0.02, 0.2)
