"""Up = Auto on a mesh imported as it is: a Y-up OBJ (the corpus couch, standing on y = 0) reads
its own y as Height, in the real FreeCAD window (tests/freecad_scripts/y_up_session.py) and in
FreeCAD's App; a model standing on z = 0, or turned by its placement, keeps what it had."""

import numpy as np
import pytest

from tests.freecad_scripts import support
from tests.freecad_scripts.support import pixels, share_not_white, require_freecad

pytestmark = pytest.mark.freecad

COUCH = ("corpus", "couch2", "couch2.obj")


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    return support.gui_session("y_up_session.py", tmp_path_factory, "y-up", timeout=600)


def step(session, name):
    data, _ = session
    assert name in data, f"the session did not reach {name}: {data['steps']}"
    return data[name]


@pytest.mark.gui
def test_an_imported_y_up_obj_reads_its_own_height_as_height(session):
    imported = step(session, "imported")
    made = step(session, "made")
    assert "Rotation" not in imported["placement"] and "(0,0,0)" in imported["placement"]  # as imported
    assert made["made"] == 1 and made["up"] == "Auto" and made["unit"] == "cm" and len(made["asked"]) == 1
    extents = 10.0 * (np.array(imported["highs"]) - np.array(imported["lows"]))  # cm in the file
    width, depth, height = extents[0], extents[2], extents[1]  # a Y-up file: its y is up
    assert made["sizes"] == pytest.approx([width, depth, height], rel=1e-6)
    assert height < depth  # the couch is deeper than high: Z would have taken its depth for height
    assert "stands on y = 0" in made["notes"][0]


@pytest.mark.gui
def test_a_height_edit_makes_the_y_up_couch_taller_not_deeper(session):
    taller = step(session, "taller")
    assert taller["status"].startswith("OK"), taller["status"]
    (lo0, hi0), (lo1, hi1) = (np.array(b) for b in taller["before"]), (np.array(b) for b in taller["after"])
    grown = (hi1 - lo1) - (hi0 - lo0)
    assert hi1[1] - lo1[1] == pytest.approx(taller["target"], rel=1e-6)  # its own y: up
    assert abs(grown[0]) < 1e-3 and abs(grown[2]) < 1e-3  # as wide and as deep as before
    assert share_not_white(pixels(taller["screenshot"])) > 0.05


@pytest.mark.gui
def test_the_explicit_up_values_still_choose(session):
    explicit = step(session, "explicit")
    imported = step(session, "imported")
    extents = 10.0 * (np.array(imported["highs"]) - np.array(imported["lows"]))
    taller = step(session, "taller")["target"]
    for up in ("Z", "Y", "Auto"):
        assert explicit[up]["status"].startswith("OK"), explicit[up]["status"]
    # Z: Height along its own z (the Height set stays the target), Depth follows its y
    assert explicit["Z"]["sizes"] == pytest.approx([extents[0], extents[1], taller], rel=1e-6)
    assert explicit["Y"]["sizes"] == pytest.approx([extents[0], extents[2], taller], rel=1e-6)
    assert explicit["Auto"]["sizes"] == explicit["Y"]["sizes"]


def test_the_floor_says_which_axis_is_up():
    require_freecad()
    from SARWorkbench.freecad.keys import floor_up

    assert floor_up([-115.0, 0.0, -1.47], [115.0, 86.6, 158.3]) == 1  # on y = 0 alone: Y up
    assert floor_up([0.0, 0.0, 0.0], [1200.0, 750.0, 600.0]) == 2  # on both (CAD's origin): z
    assert floor_up([-600.0, -375.0, 0.0], [600.0, 375.0, 740.0]) == 2  # on z = 0 alone
    assert floor_up([-60.0, 12.8, -3.9], [60.0, 127.1, 224.3]) == 2  # on neither: z, as before
    assert floor_up([-115.0, 0.5, -80.0], [115.0, 86.6, 80.0]) == 2  # 0.2 % above y = 0: not on it


@pytest.fixture
def doc():
    FreeCAD = require_freecad()
    document = FreeCAD.newDocument("SARUp")
    yield document
    FreeCAD.closeDocument(document.Name)


def _couch(doc, data):
    import Mesh

    Mesh.insert(str(data.joinpath(*COUCH)), doc.Name)
    (couch,) = [o for o in doc.Objects if o.isDerivedFrom("Mesh::Feature")]
    return couch


def _own_box(mesh):
    import FreeCAD

    own = mesh.copy()
    own.Placement = FreeCAD.Placement()
    b = own.BoundBox
    return np.array([b.XLength, b.YLength, b.ZLength])


def test_a_mesh_standing_on_z_keeps_z_as_height(doc, data):
    """The couch's points turned Z-up (y -> z, z -> -y, standing on z = 0) in the file itself:
    Auto measures Height along z, as FreeCAD always did."""
    import FreeCAD
    import Mesh

    import SARWorkbench.freecad as sar

    couch = _couch(doc, data)
    turned = couch.Mesh.copy()
    turned.transform(FreeCAD.Placement(FreeCAD.Vector(), FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 90)).toMatrix())
    z_up = doc.addObject("Mesh::Feature", "CouchZUp")
    z_up.Mesh = Mesh.Mesh(turned)
    doc.recompute()
    extents = _own_box(z_up.Mesh)
    obj = sar.make_resizable(z_up, unit="cm")
    assert obj.Up == "Auto"
    assert [obj.Width.Value, obj.Depth.Value, obj.Height.Value] == pytest.approx(10 * extents, rel=1e-6)
    assert not any("stands on y = 0" in note for note in obj.Notes)


def test_a_y_up_mesh_stood_up_by_its_placement_follows_the_placement(doc, data):
    """The placement says which way is up: the floor is not asked (Height along its own y, as
    the placement stands it up; the same sizes as the floor gives, read from the rotation)."""
    import FreeCAD

    import SARWorkbench.freecad as sar

    couch = _couch(doc, data)
    couch.Placement = FreeCAD.Placement(FreeCAD.Vector(0, 0, 0), FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 90))
    doc.recompute()
    x, y, z = _own_box(couch.Mesh)
    obj = sar.make_resizable(couch, unit="cm")
    assert [obj.Width.Value, obj.Depth.Value, obj.Height.Value] == pytest.approx([10 * x, 10 * z, 10 * y], rel=1e-6)
    assert not any("stands on y = 0" in note for note in obj.Notes)
    obj.Up = "Z"
    doc.recompute()
    assert [obj.Width.Value, obj.Depth.Value, obj.Height.Value] == pytest.approx([10 * x, 10 * y, 10 * z], rel=1e-6)
