"""A session in a real FreeCAD window (run as ``freecad gui_session.py`` under Xvfb, with the
checkout installed in the HOME's Mod folder): activate the workbench, run its commands on a
selection, drive the task panel's slider, take screenshots.

Environment: $SAR_OUT, the folder for screenshots and files; $SAR_RESULT, where the JSON of what
happened goes (the pytest side checks it). Ends with os._exit so no event loop is entered.
"""

import json
import os
import sys
import time
import traceback

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
from tests.freecad_scripts import gui_support  # noqa: E402
from tests.freecad_scripts.gui_support import grab_window, report_text, scene_box, settle  # noqa: E402

OUT = os.environ.get("SAR_OUT", "/tmp")
result = {"ok": False, "steps": []}


def step(name, **data):
    result["steps"].append(name)
    result[name] = data


def shoot(name, width=1200, height=800, fit=None):
    """A screenshot of the 3D view in $SAR_OUT (see :func:`gui_support.shoot`)."""
    return gui_support.shoot(os.path.join(OUT, name), width, height, fit)


DIALOGS = []
#: While set, an input dialog (the mesh unit question) gets this answer instead of being closed.
ANSWERS = {"item": None, "asked": []}


def close_dialogs():
    from PySide import QtGui

    box = QtGui.QApplication.activeModalWidget()
    if box is None:
        return
    if ANSWERS["item"] is not None and isinstance(box, QtGui.QInputDialog):
        ANSWERS["asked"].append({"label": box.labelText(), "items": box.comboBoxItems(),
                                 "default": box.textValue()})
        box.setTextValue(ANSWERS["item"])
        box.accept()
        return
    DIALOGS.append(box.text() if hasattr(box, "text") else box.windowTitle())
    box.close()


try:
    import FreeCAD as App
    import FreeCADGui as Gui
    import Mesh
    from PySide import QtCore, QtGui

    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.dirname(os.path.dirname(here)))
    from tests.freecad_scripts import furniture

    closer = QtCore.QTimer()  # no modal box may stall the session: note its text and close it
    closer.setInterval(200)
    closer.timeout.connect(close_dialogs)
    closer.start()
    gui_support.prepare_window()
    from SARWorkbench.freecad.gui import commands

    toolbars = [t.objectName() for t in Gui.getMainWindow().findChildren(QtGui.QToolBar)]
    step("workbench", active=Gui.activeWorkbench().__class__.__name__, toolbars=toolbars,
         commands={name: Gui.Command.get(name).getInfo()["toolTip"] if hasattr(Gui, "Command") else ""
                   for name in commands.COMMANDS})

    doc = App.newDocument("Sofa")
    sofa = doc.addObject("Part::Feature", "Sofa")
    sofa.Shape = furniture.sofa()
    sofa.ViewObject.ShapeColor = (0.42, 0.55, 0.72)
    doc.recompute()
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(sofa)
    Gui.runCommand("SAR_MakeResizable")
    made = [o for o in doc.Objects if hasattr(o, "SlabBoxes")]
    obj = made[0]
    obj.ViewObject.ShapeColor = (0.42, 0.55, 0.72)
    step("make", names=[o.Name for o in made], source_visible=sofa.ViewObject.Visibility,
         width=obj.Width.Value, status=obj.Status)

    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(obj)
    Gui.runCommand("SAR_ToggleSlabs")
    Gui.Selection.clearSelection()
    before = shoot("freecad-sofa-before.png")
    step("toggle", mode=obj.ViewObject.ShowSlabs, screenshot=before)

    obj.Width = 2600.0
    doc.recompute()
    after = shoot("freecad-sofa-after.png")
    box = obj.Shape.BoundBox
    step("width", extents=[box.XLength, box.YLength, box.ZLength], valid=obj.Shape.isValid(),
         status=obj.Status, screenshot=after)

    for _ in range(2):  # X -> Y -> Z
        Gui.Selection.addSelection(obj)
        Gui.runCommand("SAR_ToggleSlabs")
    Gui.Selection.clearSelection()
    height = shoot("freecad-sofa-height-slabs.png")
    step("z", mode=obj.ViewObject.ShowSlabs, screenshot=height)
    Gui.Selection.addSelection(obj)
    Gui.runCommand("SAR_ToggleSlabs")  # Z -> All
    Gui.Selection.clearSelection()
    every = shoot("freecad-sofa-all-slabs.png")
    step("all", mode=obj.ViewObject.ShowSlabs, screenshot=every)

    # double-click opens the task panel; drag the width slider
    obj.ViewObject.ShowSlabs = "X"
    obj.ViewObject.Proxy.doubleClicked(obj.ViewObject)
    settle()
    Gui.ActiveDocument.ActiveView.viewIsometric()
    Gui.ActiveDocument.ActiveView.fitAll()
    panel = obj.ViewObject.Proxy.panel
    low, high = panel.slider_range("Width")
    target_step = 300
    slider = panel.sliders["Width"]
    width_before = obj.Shape.BoundBox.XLength
    slider.setSliderDown(True)  # a drag: the mouse holds the slider
    slider.setValue(target_step - 100)
    settle(0.3)
    slider.setValue(target_step)
    settle(0.3)
    expected = panel.slider_value("Width", target_step)
    unrounded = low + (high - low) * target_step / 1000
    preview_shot = shoot("freecad-sofa-dragging.png")
    during = {"width_property": obj.Width.Value, "shape_width": obj.Shape.BoundBox.XLength,
              "preview": getattr(obj.ViewObject.Proxy, "preview", None) is not None,
              "screenshot": preview_shot}
    slider.setSliderDown(False)  # let go: the exact solid is made
    settle(1.0)
    dragged = obj.Shape.BoundBox.XLength
    window = grab_window(os.path.join(OUT, "freecad-task-panel.png"))
    step("panel", open=bool(Gui.Control.activeDialog()), expected=expected, unrounded=unrounded, width=dragged,
         width_before=width_before, during=during, spin=float(panel.spins["Width"].property("rawValue")),
         status=panel.status.text(), screenshot=window)
    panel.accept()
    settle()
    doc.undo()
    doc.recompute()
    step("undo", width=obj.Width.Value, extent=obj.Shape.BoundBox.XLength)

    App.ParamGet("User parameter:BaseApp/Preferences/Mod/SARWorkbench").SetBool("QuietExport", True)
    Gui.Selection.addSelection(obj)
    report = commands.ExportCommand().export(obj, os.path.join(OUT, "sofa.step"))
    step("export", report=report)

    sets = os.path.join(OUT, "sofa-sets.json")
    with open(sets, "w", encoding="utf-8") as stream:
        json.dump({"fileFormatVersion": "1", "parameterSets": {
            "loveseat": {"width": "1400"}, "grand": {"width": "2800", "depth": "1000"}}}, stream)
    ok = commands.VariantsCommand().make(obj, f"SARWorkbench.freecad.variants.sets_from_openscad({sets!r})")
    step("variants", ok=ok, labels=sorted(o.Label for o in doc.Objects if o.Label.startswith(obj.Label + "_")),
         x_ranges=sorted([o.Shape.BoundBox.XMin, o.Shape.BoundBox.XMax] for o in doc.Objects
                         if hasattr(o, "SlabBoxes")))
    # the Delete command on a variant: the sofa stays hidden, the other Resizables still use it
    loveseat = doc.getObjectsByLabel(obj.Label + "_loveseat")[0]
    loveseat_name = loveseat.Name
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(loveseat)
    Gui.runCommand("Std_Delete")
    settle()
    step("delete_variant", deleted=doc.getObject(loveseat_name) is None,
         source_visible=sofa.ViewObject.Visibility)

    # a mesh source in the same window: Mesh::FeaturePython with the same view provider
    bench = doc.addObject("Mesh::Feature", "BenchMesh")
    bench.Mesh = Mesh.Mesh(furniture.bench().tessellate(0.5))
    bench.Placement.Base = App.Vector(0, 1500, 0)
    doc.recompute()
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(bench)
    Gui.runCommand("SAR_MakeResizable")
    mesh_obj = [o for o in doc.Objects if getattr(o, "Source", None) == bench][0]
    mesh_obj.Width = 1800.0
    mesh_obj.ViewObject.ShowSlabs = "X"
    doc.recompute()
    step("mesh", type=mesh_obj.TypeId, width=mesh_obj.Mesh.BoundBox.XLength, status=mesh_obj.Status,
         source_visible=bench.ViewObject.Visibility)
    # a script deletes the mesh's Resizable: the bench, used by no other, is shown again
    doc.removeObject(mesh_obj.Name)
    settle()
    step("delete_mesh", source_visible=bench.ViewObject.Visibility)
    # a command that fails (an empty mesh) tells the user in a message box and changes nothing
    empty = doc.addObject("Mesh::Feature", "EmptyMesh")
    doc.recompute()
    seen = len(DIALOGS)
    count, undo = len(doc.Objects), doc.UndoCount
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(empty)
    Gui.runCommand("SAR_MakeResizable")
    settle(0.5)
    step("failure", messages=DIALOGS[seen:], objects_added=len(doc.Objects) - count,
         undo_steps_added=doc.UndoCount - undo)
    path = os.path.join(OUT, "gui-session.FCStd")
    doc.saveAs(path)
    name = obj.Name
    App.closeDocument(doc.Name)
    doc = App.openDocument(path)
    obj = doc.getObject(name)
    obj.ViewObject.ShowSlabs = "X"
    obj.Width = 2200.0
    doc.recompute()
    settle()
    slabs = obj.ViewObject.Proxy.slab_root.getNumChildren()
    reopened = shoot("freecad-sofa-reopened.png", fit=obj)  # its neighbours: the variant, the bench
    step("reopened", view_provider=type(obj.ViewObject.Proxy).__name__, slab_nodes=slabs,
         width=obj.Shape.BoundBox.XLength, state=list(obj.State), screenshot=reopened)
    # a hidden Resizable draws no slab boxes, and Fit All does not see them
    shown_box = scene_box(obj.ViewObject.RootNode)
    obj.ViewObject.Visibility = False
    settle()
    step("hidden", shown_box=shown_box, hidden_box=scene_box(obj.ViewObject.RootNode),
         switch=obj.ViewObject.Proxy.slab_switch.whichChild.getValue(), report=report_text())
    obj.ViewObject.Visibility = True

    # furniture of five Part objects, selected together: one Resizable, each part in its colour
    from tests.freecad_scripts import documents

    doc = App.newDocument("Table")
    pieces = documents.part_table(doc)
    for piece in pieces:
        piece.ViewObject.ShapeColor = (0.72, 0.52, 0.33) if piece.Name == "Top" else (0.28, 0.27, 0.3)
    Gui.Selection.clearSelection()
    for piece in pieces:
        Gui.Selection.addSelection(piece)
    Gui.runCommand("SAR_MakeResizable")
    tables = [o for o in doc.Objects if hasattr(o, "SlabBoxes")]
    table = tables[0]
    table.ViewObject.ShowSlabs = "X"
    Gui.Selection.clearSelection()
    settle()
    before = shoot("freecad-table-before.png")
    colours = sorted({tuple(round(c, 2) for c in colour[:3]) for colour in table.ViewObject.DiffuseColor})
    table.Width = 2000.0
    doc.recompute()
    after = shoot("freecad-table-after.png")
    step("table", names=[o.Name for o in tables], parts=list(table.PartNames), colours=colours,
         legs=sorted([round(s.BoundBox.XMin, 6), round(s.BoundBox.XMax, 6)] for s in table.Shape.Solids[1:]),
         extents=[table.Shape.BoundBox.XLength, table.Shape.BoundBox.YLength, table.Shape.BoundBox.ZLength],
         sources_visible=[p.ViewObject.Visibility for p in pieces], status=table.Status,
         screenshots=[before, after])
    # the Export command, one file per part: the parts and the cut list beside them
    reports = commands.ExportCommand().export(table, os.path.join(OUT, "table.step"), per_part=True)
    settle()
    step("export_parts", files=[os.path.basename(r["path"]) for r in reports],
         cutlist=os.path.basename(reports[0]["cutlist"]), report=report_text())

    # the same table as an App::Part: its Resizable, hidden, drives a container of resized parts
    # in the parts' colours
    room = doc.addObject("App::Part", "Room")
    room.Placement.Base = App.Vector(0, 1500, 0)
    held = documents.part_table(doc, "Held", room)
    for piece in held:
        piece.ViewObject.ShapeColor = (0.2, 0.5, 0.3) if piece.Name == "HeldTop" else (0.5, 0.2, 0.2)
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(room)
    Gui.runCommand("SAR_MakeResizable")
    driver = [o for o in doc.Objects if getattr(o, "Source", None) == room][0]
    resized = driver.PartsContainer
    step("container", driver_visible=driver.ViewObject.Visibility, labels=[c.Label for c in resized.Group],
         colours=[[round(v, 2) for v in c.ViewObject.ShapeColor[:3]] for c in resized.Group],
         source_colours=[[round(v, 2) for v in p.ViewObject.ShapeColor[:3]] for p in held],
         room_visible=room.ViewObject.Visibility)

    # a refused size in the task panel: said at its top in red, with the allowed range
    table.ViewObject.Proxy.doubleClicked(table.ViewObject)
    settle()
    panel = table.ViewObject.Proxy.panel
    from SARWorkbench.freecad.gui import task_panel

    seen_report = len(report_text())
    task_panel.set_spin_value(panel.spins["Width"], 100.0)  # as typed: the spin box emits its value
    settle(1.0)
    # the status bar's line is posted after FreeCAD's own flash of the warning: on a busy
    # machine that takes a while
    waited = time.monotonic() + 10.0
    while "Refused" not in Gui.getMainWindow().statusBar().currentMessage() and time.monotonic() < waited:
        settle(0.1)
    window = grab_window(os.path.join(OUT, "freecad-task-panel-refusal.png"))
    new_report = report_text()[seen_report:]
    step("refusal", visible=panel.refusal.isVisible(), text=panel.refusal.text(),
         style=panel.refusal.styleSheet(), status=table.Status, width=table.Width.Value,
         spin=float(panel.spins["Width"].property("rawValue")),
         kept=table.Shape.BoundBox.XLength, state=list(table.State),
         status_bar=Gui.getMainWindow().statusBar().currentMessage(), report=new_report,
         screenshot=window)
    panel.reject()
    settle()

    # the task panel's spin boxes in the user's unit schema, as the property editor shows them
    App.Units.setSchema(3)  # Imperial decimal (in/lb)
    table.ViewObject.Proxy.doubleClicked(table.ViewObject)
    settle()
    panel = table.ViewObject.Proxy.panel
    step("imperial", spin=panel.spins["Width"].text(),
         property=App.Units.Quantity(table.Width.Value, App.Units.Length).UserString)
    panel.reject()
    settle()
    App.Units.setSchema(0)

    # Edit > Preferences > SAR Workbench: the defaults of new Resizables
    closer.stop()
    seen = {}

    def edit_preferences():
        dialog = QtGui.QApplication.activeModalWidget()
        try:
            epsilon = dialog.findChild(QtGui.QDoubleSpinBox, "Epsilon")
            short_run = dialog.findChild(QtGui.QDoubleSpinBox, "ShortRun")
            seen["found"] = [epsilon is not None, short_run is not None,
                             dialog.findChild(QtGui.QPushButton, "SlabColor") is not None,
                             dialog.findChild(QtGui.QCheckBox, "QuietExport") is not None]
            epsilon.setValue(0.03)
            short_run.setValue(0.25)
            settle(0.3)
            seen["screenshot"] = os.path.join(OUT, "freecad-preferences.png")
            dialog.grab().save(seen["screenshot"])
            buttons = dialog.findChild(QtGui.QDialogButtonBox)
            buttons.button(QtGui.QDialogButtonBox.Ok).click()
        except Exception:
            seen["error"] = traceback.format_exc()
            dialog.reject()

    QtCore.QTimer.singleShot(1500, edit_preferences)
    Gui.showPreferences("SAR Workbench", 0)
    closer.start()
    params = App.ParamGet("User parameter:BaseApp/Preferences/Mod/SARWorkbench")
    cube = doc.addObject("Part::Box", "PrefBox")
    doc.recompute()
    import SARWorkbench.freecad as sar

    with_defaults = sar.make_resizable(cube)
    step("preferences", seen=seen, epsilon=params.GetFloat("Epsilon", -1.0),
         short_run=params.GetFloat("ShortRun", -1.0), made_epsilon=with_defaults.Epsilon,
         made_short_run=with_defaults.ShortRun)
    params.RemFloat("Epsilon")
    params.RemFloat("ShortRun")
    App.saveParameter()  # the preferences dialog saved them to the HOME's user.cfg

    # a Y-up OBJ in cm, stood up with its Placement: asked for its unit, Height along its own y
    couch_file = os.path.join(os.path.dirname(os.path.dirname(here)), "tests", "data", "corpus",
                              "couch2", "couch2.obj")
    couch = doc.addObject("Mesh::Feature", "Couch")
    couch.Mesh = Mesh.Mesh(couch_file)
    couch.Placement = App.Placement(App.Vector(0, 3000, 0), App.Rotation(App.Vector(1, 0, 0), 90))
    doc.recompute()
    local = couch.Mesh.copy()
    local.Placement = App.Placement()
    file_extents = [local.BoundBox.XLength, local.BoundBox.YLength, local.BoundBox.ZLength]
    ANSWERS["item"] = "cm"
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(couch)
    Gui.runCommand("SAR_MakeResizable")
    settle(0.5)
    ANSWERS["item"] = None
    couches = [o for o in doc.Objects if getattr(o, "Source", None) == couch]
    step("couch", asked=ANSWERS["asked"], made=len(couches), file_extents=file_extents,
         sizes=[couches[0].Width.Value, couches[0].Depth.Value, couches[0].Height.Value] if couches else None,
         unit=couches[0].SourceUnit if couches else None, up=couches[0].Up if couches else None)

    result["report"] = report_text()
    result["dialogs"] = DIALOGS
    result["ok"] = True
except Exception:
    result["error"] = traceback.format_exc()
with open(os.environ.get("SAR_RESULT", os.path.join(OUT, "gui-result.json")), "w", encoding="utf-8") as stream:
    json.dump(result, stream, indent=1, default=str)
os._exit(0)
