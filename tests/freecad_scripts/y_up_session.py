"""A Y-up OBJ imported as a designer does (the Mesh importer, as File > Import runs it) and made
resizable with Up = Auto, in a real FreeCAD window (run as ``freecad y_up_session.py`` under
Xvfb): the sizes it reads, a Height edit, the explicit Up values, a screenshot.

Writes the JSON to $SAR_RESULT and the screenshot to $SAR_OUT. Ends with os._exit.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
from tests.freecad_scripts import gui_support  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COUCH = os.path.join(ROOT, "tests", "data", "corpus", "couch2", "couch2.obj")
session = gui_support.Session()
ASKED = []


def answer_unit():
    """The unit question Make resizable asks of a mesh: answered cm (the corpus is in cm), as a
    designer picks it; any other box is closed and noted."""
    from PySide import QtGui

    box = QtGui.QApplication.activeModalWidget()
    if isinstance(box, QtGui.QInputDialog):
        ASKED.append(box.labelText())
        box.setTextValue("cm")
        box.accept()
    elif box is not None:
        session.close_dialogs()


def box_of(mesh):
    """(lows, highs) of a mesh in its own coordinates (its placement taken off)."""
    import FreeCAD as App

    own = mesh.copy()
    own.Placement = App.Placement()
    b = own.BoundBox
    return [b.XMin, b.YMin, b.ZMin], [b.XMax, b.YMax, b.ZMax]


def sizes(obj):
    return [obj.Width.Value, obj.Depth.Value, obj.Height.Value]


def run():
    import FreeCAD as App
    import FreeCADGui as Gui
    import Mesh
    from PySide import QtCore

    timer = QtCore.QTimer()
    timer.setInterval(100)
    timer.timeout.connect(answer_unit)
    timer.start()
    doc = App.newDocument("YUp")
    Mesh.insert(COUCH, doc.Name)  # what File > Import runs for an OBJ with the Mesh importer
    (couch,) = [o for o in doc.Objects if o.isDerivedFrom("Mesh::Feature")]
    lows, highs = box_of(couch.Mesh)
    session.step("imported", label=couch.Label, placement=str(couch.Placement), lows=lows, highs=highs)
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(couch)
    Gui.runCommand("SAR_MakeResizable")
    gui_support.settle(0.5)
    Gui.Selection.clearSelection()
    made = [o for o in doc.Objects if getattr(o, "Source", None) == couch]
    obj = made[0]
    session.step("made", made=len(made), asked=list(ASKED), up=obj.Up, unit=obj.SourceUnit, sizes=sizes(obj),
                 notes=list(obj.Notes), status=obj.Status)
    before = box_of(obj.Mesh)
    height = obj.Height.Value
    gui_support.edit(obj, "Height", 1.25 * height)
    gui_support.settle(0.3)
    after = box_of(obj.Mesh)
    shot = gui_support.shoot(session.path("y-up-couch-taller.png"), fit=obj)
    session.step("taller", target=1.25 * height, status=obj.Status, sizes=sizes(obj), before=before, after=after,
                 screenshot=shot)
    explicit = {}
    for up in ("Z", "Y", "Auto"):
        gui_support.edit(obj, "Up", up)
        explicit[up] = {"sizes": sizes(obj), "status": obj.Status}
    session.step("explicit", **explicit)
    session.result["dialogs"] = session.dialogs
    timer.stop()


try:  # no closer of the session's own: answer_unit answers the unit question, closes the rest
    gui_support.prepare_window()
    run()
    session.result["ok"] = True
except Exception:
    session.fail()
session.write()
os._exit(0)
