"""The workbench's commands, declarative: name, icon, menu text and tooltip per class.

What a command does goes through ``Gui.doCommandGui``, so it shows in the Python console and
in recorded macros, and it is a plain function call a script can make headless
(:func:`SARWorkbench.freecad.make_resizable`, :func:`~SARWorkbench.freecad.export.export_result`,
:mod:`SARWorkbench.freecad.variants`). Dialogs only ask for paths.
"""

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtGui

try:
    from PySide import QtWidgets
except ImportError:  # FreeCAD 0.20's PySide shim keeps the widgets in QtGui
    QtWidgets = QtGui

from ..resizable import is_mesh_source, is_shape_source
from . import icon_path
from .view_providers import next_slab_mode


def _main_window():
    return Gui.getMainWindow()


def is_resizable(obj):
    return hasattr(obj, "SlabBoxes") and hasattr(obj, "Source")


def _get(name):
    return f"App.ActiveDocument.getObject({name!r})"


class BaseCommand:
    """A command: class attributes say what it is; ``commands()`` gives the lines it runs."""

    NAME = ""
    ICON = ""
    MENU_TEXT = ""
    TOOLTIP = ""
    #: Whether the command changes the document (then it is one undoable transaction).
    CHANGES_DOCUMENT = True

    def GetResources(self):
        return {"Pixmap": icon_path(self.ICON or self.NAME), "MenuText": self.MENU_TEXT,
                "ToolTip": self.TOOLTIP}

    def IsActive(self):
        return App.ActiveDocument is not None and bool(self.targets())

    def targets(self):
        return Gui.Selection.getSelection()

    def Activated(self):
        self.run(self.commands())

    def commands(self):
        return []

    def run(self, lines, transaction=None):
        """Run lines through the console (recorded in macros), as one undoable transaction
        when the command changes the document. Returns whether they ran without an error."""
        if not lines:
            return False
        doc = App.ActiveDocument
        transaction = self.CHANGES_DOCUMENT if transaction is None else transaction
        if transaction:
            doc.openTransaction(self.MENU_TEXT)
        try:
            for line in lines:
                Gui.doCommandGui(line)
        except Exception as error:  # the GUI's last line of defence: tell the user, keep FreeCAD up
            if transaction:
                doc.abortTransaction()
            QtWidgets.QMessageBox.warning(_main_window(), self.MENU_TEXT, str(error).splitlines()[-1])
            return False
        if transaction:
            doc.commitTransaction()
        return True


class MakeResizableCommand(BaseCommand):
    NAME = "SAR_MakeResizable"
    MENU_TEXT = "Make resizable"
    TOOLTIP = ("Make the selected solids or meshes resizable: a new object whose Width, Depth and "
               "Height stretch only the straight runs (slabs), keeping rounded edges, legs and "
               "knobs as they are. The source is kept and hidden")

    def targets(self):
        return [o for o in Gui.Selection.getSelection()
                if is_mesh_source(o) or (is_shape_source(o) and o.Shape.Solids)]

    def commands(self):
        return (["import SARWorkbench.freecad"]
                + [f"SARWorkbench.freecad.make_resizable({_get(o.Name)})" for o in self.targets()])


class ToggleSlabsCommand(BaseCommand):
    NAME = "SAR_ToggleSlabs"
    MENU_TEXT = "Show slabs"
    TOOLTIP = ("Show the slabs of the selected Resizable as translucent yellow boxes, axis by "
               "axis: each click goes to the next of none, x, y, z and all")
    CHANGES_DOCUMENT = False  # view properties only

    def targets(self):
        return [o for o in Gui.Selection.getSelection() if is_resizable(o) and o.ViewObject]

    def commands(self):
        targets = self.targets()
        if not targets:
            return []
        mode = next_slab_mode(targets[0].ViewObject.ShowSlabs)
        return [f"Gui.ActiveDocument.getObject({o.Name!r}).ShowSlabs = {mode!r}" for o in targets]


class ExportCommand(BaseCommand):
    NAME = "SAR_Export"
    MENU_TEXT = "Export result..."
    TOOLTIP = ("Export the selected result as STEP (exact solid), STL, 3MF or OBJ, and report "
               "whether it is watertight (manifold3d where available, else FreeCAD's mesh check)")
    CHANGES_DOCUMENT = False
    FILTERS = "STEP (*.step *.stp);;STL (*.stl);;3MF (*.3mf);;OBJ (*.obj)"
    MESH_FILTERS = "STL (*.stl);;3MF (*.3mf);;OBJ (*.obj)"

    def targets(self):
        return [o for o in Gui.Selection.getSelection()
                if is_mesh_source(o) or is_shape_source(o)][:1]

    def Activated(self):
        obj = self.targets()[0]
        filters = self.MESH_FILTERS if is_mesh_source(obj) else self.FILTERS
        path, _ = QtWidgets.QFileDialog.getSaveFileName(_main_window(), self.MENU_TEXT,
                                                        f"{obj.Label}", filters)
        if path:
            self.export(obj, path)

    def export(self, obj, path):
        """Export and show the report; returns the report (None when it failed)."""
        lines = ["import SARWorkbench.freecad.export",
                 f"sar_report = SARWorkbench.freecad.export.export_result({_get(obj.Name)}, {path!r})"]
        if not self.run(lines):
            return None
        import __main__

        from ..export import describe_report

        report = __main__.sar_report
        App.Console.PrintMessage(describe_report(report) + "\n")
        if not App.ParamGet("User parameter:BaseApp/Preferences/Mod/SARWorkbench").GetBool("QuietExport", False):
            box = QtWidgets.QMessageBox.information if report["is_watertight"] else QtWidgets.QMessageBox.warning
            box(_main_window(), self.MENU_TEXT, describe_report(report))
        return report


class VariantsCommand(BaseCommand):
    NAME = "SAR_Variants"
    MENU_TEXT = "Variants..."
    TOOLTIP = ("Sizes from a table: select a Resizable (and a spreadsheet with the columns name, "
               "width, depth, height) or pick an OpenSCAD parameter-set file; makes one Resizable "
               "per row, named after it, or exports one file per row")

    def targets(self):
        return [o for o in Gui.Selection.getSelection() if is_resizable(o)][:1]

    def sheet(self):
        return next((o for o in Gui.Selection.getSelection()
                     if o.isDerivedFrom("Spreadsheet::Sheet")), None)

    def Activated(self):
        obj = self.targets()[0]
        sheet = self.sheet()
        if sheet is not None:
            sets = f"SARWorkbench.freecad.variants.sets_from_spreadsheet({_get(sheet.Name)})"
        else:
            path, _ = QtWidgets.QFileDialog.getOpenFileName(
                _main_window(), "OpenSCAD parameter sets", "", "Parameter sets (*.json)")
            if not path:
                return
            sets = f"SARWorkbench.freecad.variants.sets_from_openscad({path!r})"
        choice = QtWidgets.QMessageBox.question(
            _main_window(), self.MENU_TEXT, "Make one Resizable per set in this document?\n"
            "(No: export one file per set to a folder instead)",
            QtWidgets.QMessageBox.Yes | QtWidgets.QMessageBox.No | QtWidgets.QMessageBox.Cancel)
        if choice == QtWidgets.QMessageBox.Yes:
            self.make(obj, sets)
        elif choice == QtWidgets.QMessageBox.No:
            folder = QtWidgets.QFileDialog.getExistingDirectory(_main_window(), "Export variants to")
            if not folder:
                return
            kinds = ["stl", "3mf", "obj"] if is_mesh_source(obj) else ["step", "stl", "3mf", "obj"]
            kind, ok = QtWidgets.QInputDialog.getItem(_main_window(), self.MENU_TEXT, "Format", kinds, 0, False)
            if ok:
                self.export(obj, sets, folder, kind)

    def make(self, obj, sets):
        """Make one Resizable per set (``sets``: Python code giving the sets)."""
        return self.run(["import SARWorkbench.freecad.variants",
                         f"SARWorkbench.freecad.variants.make_variants({_get(obj.Name)}, {sets})"])

    def export(self, obj, sets, folder, kind):
        lines = ["import SARWorkbench.freecad.variants",
                 f"sar_reports = SARWorkbench.freecad.variants.export_variants({_get(obj.Name)}, "
                 f"{sets}, {folder!r}, {kind!r})"]
        if not self.run(lines, transaction=False):
            return None
        import __main__

        reports = __main__.sar_reports
        failed = [r for r in reports if "error" in r]
        App.Console.PrintMessage(f"{len(reports) - len(failed)} variant(s) written to {folder}, "
                                 f"{len(failed)} refused\n")
        return reports


COMMANDS = {cls.NAME: cls for cls in (MakeResizableCommand, ToggleSlabsCommand, ExportCommand,
                                      VariantsCommand)}


def register():
    """Add the commands to FreeCAD (once)."""
    for name, cls in COMMANDS.items():
        if name not in Gui.listCommands():
            Gui.addCommand(name, cls())
    return list(COMMANDS)
