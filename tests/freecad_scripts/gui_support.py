"""What the scripts run in a real FreeCAD window share: letting Qt draw, screenshots, the Report
view's text, closing (and noting) modal boxes, and the JSON result the pytest side reads.

Imported by scripts FreeCAD runs itself (``freecad script.py`` under Xvfb), after FreeCADGui is up.
"""

import json
import os
import time
import traceback


class Session:
    """The record of one GUI session: ``step(name, **data)`` notes what happened; ``write()``
    puts it in ``$SAR_RESULT`` as JSON. Screenshots go to ``$SAR_OUT``."""

    def __init__(self):
        self.out = os.environ.get("SAR_OUT", "/tmp")
        self.result = {"ok": False, "steps": []}
        self.dialogs = []

    def step(self, name, **data):
        self.result["steps"].append(name)
        self.result[name] = data

    def path(self, name):
        return os.path.join(self.out, name)

    def fail(self):
        self.result["error"] = traceback.format_exc()

    def succeed(self):
        """The session ran to its end: what the Report view and the boxes closed said, and ok."""
        self.result["report"] = report_text()
        self.result["dialogs"] = self.dialogs
        self.result["ok"] = True

    def write(self):
        target = os.environ.get("SAR_RESULT", os.path.join(self.out, "gui-result.json"))
        with open(target, "w", encoding="utf-8") as stream:
            json.dump(self.result, stream, indent=1, default=str)

    #: While True, a question box is answered Yes (as a designer confirms a deletion) instead
    #: of being closed.
    answer_yes = False

    def close_dialogs(self):
        """Note a modal box's text and close it (or answer it Yes, see ``answer_yes``): no box
        may stall the session."""
        from PySide import QtGui

        box = QtGui.QApplication.activeModalWidget()
        if box is None:
            return
        self.dialogs.append(box.text() if hasattr(box, "text") else box.windowTitle())
        yes = box.button(QtGui.QMessageBox.Yes) if isinstance(box, QtGui.QMessageBox) else None
        if self.answer_yes and yes is not None:
            yes.click()
            return
        box.close()

    def start_closing_dialogs(self):
        from PySide import QtCore

        self.closer = QtCore.QTimer()
        self.closer.setInterval(200)
        self.closer.timeout.connect(self.close_dialogs)
        self.closer.start()


def settle(seconds=0.2):
    """Let Qt draw and run pending timers."""
    from PySide import QtGui

    end = time.monotonic() + seconds
    while time.monotonic() < end:
        QtGui.QApplication.processEvents()
        time.sleep(0.01)


def edit(obj, prop, value):
    """Set a property as the property editor does: one transaction, then a recompute."""
    doc = obj.Document
    doc.openTransaction(f"Edit {prop}")
    setattr(obj, prop, value)
    doc.commitTransaction()
    doc.recompute()
    settle(0.3)


def shoot(path, width=1200, height=800, fit=None):
    """A screenshot of the 3D view, isometric, fitted to everything or to one object."""
    import FreeCADGui as Gui

    view = Gui.ActiveDocument.ActiveView
    view.viewIsometric()
    if fit is None:
        view.fitAll()
    else:
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(fit)
        Gui.SendMsgToActiveView("ViewSelection")
        Gui.Selection.clearSelection()
    settle()
    view.saveImage(path, width, height, "White")
    return path


def report_text():
    """What the Report view shows (messages, warnings and errors of the whole session)."""
    import FreeCADGui as Gui
    from PySide import QtGui

    view = Gui.getMainWindow().findChild(QtGui.QTextEdit, "Report view")
    return view.toPlainText() if view is not None else ""


def scene_box(node):
    """The bounding box of a coin node as Fit All sees it: None when it draws nothing."""
    import FreeCADGui as Gui
    from pivy import coin

    viewer = Gui.ActiveDocument.ActiveView.getViewer()
    action = coin.SoGetBoundingBoxAction(viewer.getSoRenderManager().getViewportRegion())
    action.apply(node)
    box = action.getBoundingBox()
    if box.isEmpty():
        return None
    lo, hi = box.getMin().getValue(), box.getMax().getValue()
    return [list(lo), list(hi)]


def grab_window(path):
    """The main window as a picture, with the 3D view painted in (a widget grab leaves OpenGL
    views blank)."""
    import FreeCADGui as Gui
    from PySide import QtCore, QtGui

    window = Gui.getMainWindow()
    picture = window.grab()
    mdi = window.findChild(QtGui.QMdiArea)
    view_widget = mdi.activeSubWindow().widget()
    corner = view_widget.mapTo(window, QtCore.QPoint(0, 0))
    scene = path + ".view.png"
    Gui.ActiveDocument.ActiveView.saveImage(scene, view_widget.width(), view_widget.height(), "White")
    painter = QtGui.QPainter(picture)
    painter.drawImage(corner, QtGui.QImage(scene))
    painter.end()
    os.unlink(scene)
    picture.save(path)
    return path


def prepare_window():
    """The window as the sessions use it: 1500 x 950, room for the task panel, the workbench
    active, the product's default preferences whatever a reused HOME holds."""
    import FreeCAD as App
    import FreeCADGui as Gui
    from PySide import QtCore, QtGui

    for name in ("Epsilon", "ShortRun"):
        App.ParamGet("User parameter:BaseApp/Preferences/Mod/SARWorkbench").RemFloat(name)
    Gui.getMainWindow().resize(1500, 950)
    combo = Gui.getMainWindow().findChild(QtGui.QDockWidget, "Combo View")
    if combo is not None:  # room for the task panel's sliders
        Gui.getMainWindow().resizeDocks([combo], [420], QtCore.Qt.Horizontal)
    Gui.activateWorkbench("SARWorkbench")


def property_rows(group):
    """The property editor's rows of one group, as it shows them: [(name, text)] (its tree is
    the one whose top rows are the property groups)."""
    import FreeCADGui as Gui
    from PySide import QtGui

    for view in Gui.getMainWindow().findChildren(QtGui.QTreeView):
        model = view.model()
        if model is None:
            continue
        for r in range(model.rowCount()):
            parent = model.index(r, 0)
            if model.data(parent) != group:
                continue
            return [(str(model.data(model.index(k, 0, parent))), str(model.data(model.index(k, 1, parent))))
                    for k in range(model.rowCount(parent))]
    return []


def show_properties(obj):
    """Select the object so that the property editor shows it, without the selection's colour
    over the model (so the picture shows its shape)."""
    import FreeCADGui as Gui

    obj.ViewObject.Selectable = False
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(obj)
    settle(0.5)
