"""The workbench's commands, declarative: name, icon, menu text and tooltip per class.

What a command does goes through ``Gui.doCommandGui``, so it shows in the Python console and
in recorded macros, and it is a plain function call a script can make headless
(:func:`SARWorkbench.freecad.make_resizable`, :func:`~SARWorkbench.freecad.export.export_result`,
:mod:`SARWorkbench.freecad.variants`). Dialogs only ask for paths.
"""

from pathlib import Path

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtGui

try:
    from PySide import QtWidgets
except ImportError:  # FreeCAD 0.20's PySide shim keeps the widgets in QtGui
    QtWidgets = QtGui

from .. import preferences
from ..parts import has_geometry, is_mesh_leaf
from ..resizable import is_mesh_source
from ..translate import QT_TRANSLATE_NOOP, translate
from . import icon_path
from .view_providers import add_ghost_view_property, driver_of, next_slab_mode, show_status_line

#: A mesh whose largest extent is below this many of its file's units is small for furniture in
#: mm (a 230 cm couch read as mm is 230 mm wide): Make resizable then asks for the file's unit.
SMALL_MESH_UNITS = 500.0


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
        # FreeCAD translates MenuText and ToolTip in the command's context (QT_TRANSLATE_NOOP)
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
            doc.openTransaction(translate(self.NAME, self.MENU_TEXT))
        try:
            for line in lines:
                Gui.doCommandGui(line)
        except Exception as error:  # the GUI's last line of defence: tell the user, keep FreeCAD up
            if transaction:
                doc.abortTransaction()
            QtWidgets.QMessageBox.warning(_main_window(), translate(self.NAME, self.MENU_TEXT),
                                          str(error).splitlines()[-1])
            return False
        if transaction:
            doc.commitTransaction()
        return True


class MakeResizableCommand(BaseCommand):
    NAME = "SAR_MakeResizable"
    MENU_TEXT = QT_TRANSLATE_NOOP("SAR_MakeResizable", "Make resizable")
    TOOLTIP = QT_TRANSLATE_NOOP(
        "SAR_MakeResizable", "Make the selection resizable as one piece: a new object whose Width, "
        "Depth and Height stretch only the straight runs (slabs), keeping rounded edges, legs and "
        "knobs as they are. Select a solid, a mesh, an App::Part or group, or several parts at "
        "once (a table's top and legs); the source is kept and hidden")

    def targets(self):
        out, seen = [], set()
        for obj in Gui.Selection.getSelection():
            obj = body_of(obj) or obj  # a stage of a PartDesign body stands for the whole body
            if has_geometry(obj) and obj.Name not in seen:
                seen.add(obj.Name)
                out.append(obj)
        return out

    def Activated(self):
        doc = App.ActiveDocument
        before = {o.Name for o in doc.Objects}
        stages = [o for o in Gui.Selection.getSelection() if body_of(o) is not None]
        if not self.run(self.commands()):
            return
        for stage in stages:
            App.Console.PrintMessage(translate("SARWorkbench", "{stage} is a stage of the body {body}: "
                                                               "the whole body is made resizable").format(
                stage=stage.Label, body=body_of(stage).Label) + "\n")
        made = [o for o in doc.Objects if o.Name not in before and is_resizable(o)]
        for obj in made:
            line = made_line(obj)
            App.Console.PrintMessage(line + "\n")
            show_status_line(line)

    def commands(self):
        targets = self.targets()
        unit = self.mesh_unit(targets)
        if unit is False:
            return []
        extra = f", unit={unit!r}" if unit else ""
        if len(targets) == 1:
            source = _get(targets[0].Name)
        else:
            source = "[" + ", ".join(_get(o.Name) for o in targets) + "]"
        return ["import SARWorkbench.freecad", f"SARWorkbench.freecad.make_resizable({source}{extra})"]

    def mesh_unit(self, targets):
        """The unit of the meshes' numbers, asked when they look too small for furniture in mm
        (mesh files state no unit); None for mm, False when the user cancels."""
        meshes = [o for o in targets if is_mesh_leaf(o) and o.Mesh.CountFacets]
        if not meshes:
            return None  # nothing to ask about (an empty mesh is refused by make_resizable)
        largest = max(max(m.Mesh.BoundBox.XLength, m.Mesh.BoundBox.YLength, m.Mesh.BoundBox.ZLength)
                      for m in meshes)
        if largest >= SMALL_MESH_UNITS or largest <= 0:
            return None
        return ask_mesh_unit(meshes[0].Label, largest)


def body_of(obj):
    """The PartDesign body a feature of it belongs to (None for anything else, the body too)."""
    if obj is None or obj.isDerivedFrom("PartDesign::Body") or not obj.TypeId.startswith("PartDesign::"):
        return None
    body = obj.getParentGeoFeatureGroup()
    return body if body is not None and body.isDerivedFrom("PartDesign::Body") else None


def made_line(obj):
    """What Make resizable says when it succeeds: the object, its sizes, what to do next."""
    from ..names import SIZE_NAMES
    from ..wording import length, user_unit

    sizes = [getattr(obj, n).Value for n in SIZE_NAMES]
    unit = user_unit(max(sizes))
    parts = len(getattr(obj, "PartNames", []) or [])
    return translate("SARWorkbench", "Made {label}: {sizes}{parts}. Change Width, Depth or Height in "
                                     "its properties, or double-click it to resize interactively").format(
        label=obj.Label, sizes=", ".join(f"{n} {length(v, unit)}" for n, v in zip(SIZE_NAMES, sizes)),
        parts=translate("SARWorkbench", ", {n} parts").format(n=parts) if parts > 1 else "")


def ask_mesh_unit(label, largest):
    """Ask which unit a mesh file's numbers are in; returns the unit name, None for mm, False
    when cancelled."""
    units = ["cm", "mm", "m", "in"]
    text = translate("SARWorkbench",
                     "{label} is {size:.4g} units across. Mesh files (OBJ, STL, PLY, OFF) state no "
                     "unit and FreeCAD reads them as mm, which makes it {size:.4g} mm. Which unit "
                     "was the file in?").format(label=label, size=largest)
    unit, ok = QtWidgets.QInputDialog.getItem(_main_window(), translate("SARWorkbench", "Mesh unit"),
                                              text, units, 0, False)
    if not ok:
        return False
    return None if unit == "mm" else unit


class ToggleSlabsCommand(BaseCommand):
    NAME = "SAR_ToggleSlabs"
    MENU_TEXT = QT_TRANSLATE_NOOP("SAR_ToggleSlabs", "Show slabs")
    TOOLTIP = QT_TRANSLATE_NOOP(
        "SAR_ToggleSlabs", "Show the slabs of the selected Resizable as translucent boxes coloured "
        "by how much they stretch, axis by axis: each click goes to the next of none, x, y, z and all "
        "(select the Resizable, or a container of resized parts or one of its parts)")
    CHANGES_DOCUMENT = False  # view properties only

    def targets(self):
        out, seen = [], set()
        for selected in Gui.Selection.getSelection():
            driver = driver_of(selected)
            if driver is not None and driver.ViewObject and driver.Name not in seen:
                seen.add(driver.Name)
                out.append(driver)
        return out

    def commands(self):
        targets = self.targets()
        if not targets:
            return []
        mode = next_slab_mode(targets[0].ViewObject.ShowSlabs)
        return [f"Gui.ActiveDocument.getObject({o.Name!r}).ShowSlabs = {mode!r}" for o in targets]


class KeepSizeCommand(BaseCommand):
    NAME = "SAR_KeepSize"
    MENU_TEXT = QT_TRANSLATE_NOOP("SAR_KeepSize", "Keep part's size")
    TOOLTIP = QT_TRANSLATE_NOOP(
        "SAR_KeepSize", "Mark the selected resized parts rigid: they keep their size and move with "
        "the furniture (their Stretch becomes never); on parts already rigid, give them back to the "
        "analysis (auto)")

    def targets(self):
        return [o for o in Gui.Selection.getSelection() if hasattr(o, "Stretch") and hasattr(o, "SourceKey")]

    def commands(self):
        targets = self.targets()
        if not targets:
            return []
        mode = "auto" if all(o.Stretch == "never" for o in targets) else "never"
        lines = [f"{_get(o.Name)}.Stretch = {mode!r}" for o in targets]
        return lines + ["App.ActiveDocument.recompute()"]


class GhostCommand(BaseCommand):
    NAME = "SAR_ToggleGhost"
    MENU_TEXT = QT_TRANSLATE_NOOP("SAR_ToggleGhost", "Show source")
    TOOLTIP = QT_TRANSLATE_NOOP(
        "SAR_ToggleGhost", "Show or hide the source of the selected result as a grey ghost where it "
        "stands, to compare the resized furniture with the original")
    CHANGES_DOCUMENT = False  # a view property

    def targets(self):
        drivers = [driver_of(o) for o in Gui.Selection.getSelection()]
        return [d for d in drivers if d is not None and d.ViewObject is not None]

    def commands(self):
        targets = self.targets()
        if not targets:
            return []
        for obj in targets:
            add_ghost_view_property(obj.ViewObject)
        shown = not targets[0].ViewObject.ShowSource
        return [f"Gui.ActiveDocument.getObject({o.Name!r}).ShowSource = {shown!r}" for o in targets]


class ExportCommand(BaseCommand):
    NAME = "SAR_Export"
    MENU_TEXT = QT_TRANSLATE_NOOP("SAR_Export", "Export result...")
    TOOLTIP = QT_TRANSLATE_NOOP(
        "SAR_Export", "Export the selected result as STEP (exact solid), STL, 3MF or OBJ, as one file "
        "or one file per part for manufacturing, and report whether it is watertight (manifold3d "
        "where available, else FreeCAD's mesh check)")
    CHANGES_DOCUMENT = False
    FILTERS = "STEP (*.step *.stp);;STL (*.stl);;3MF (*.3mf);;OBJ (*.obj)"
    MESH_FILTERS = "STL (*.stl);;3MF (*.3mf);;OBJ (*.obj)"

    def targets(self):
        """A Resizable's result: the Resizable, or its container of resized parts or one of them
        (a plain solid has nothing resized to export: FreeCAD's own Export is for it)."""
        drivers = [driver_of(o) for o in Gui.Selection.getSelection()]
        return [d for d in drivers if d is not None][:1]

    def Activated(self):
        obj = self.targets()[0]
        filters = self.MESH_FILTERS if is_mesh_source(obj) else self.FILTERS
        path, chosen = QtWidgets.QFileDialog.getSaveFileName(_main_window(), translate(self.NAME, self.MENU_TEXT),
                                                             f"{obj.Label}", filters)
        if not path:
            return
        path = with_extension(path, chosen)
        per_part = False
        if len(getattr(obj, "PartNames", []) or []) > 1:
            choice = QtWidgets.QMessageBox.question(
                _main_window(), translate(self.NAME, self.MENU_TEXT),
                translate("SARWorkbench", "One file per part, for manufacturing?\n(No: one file "
                                          "for the whole piece)"),
                QtWidgets.QMessageBox.Yes | QtWidgets.QMessageBox.No)
            per_part = choice == QtWidgets.QMessageBox.Yes
        self.export(obj, path, per_part)

    def export(self, obj, path, per_part=False):
        """Export and show the report; returns the report, or the list of them per part (None
        when it failed)."""
        call = "export_parts" if per_part else "export_result"
        lines = ["import SARWorkbench.freecad.export",
                 f"sar_report = SARWorkbench.freecad.export.{call}({_get(obj.Name)}, {path!r})"]
        if not self.run(lines):
            return None
        import __main__

        from ..export import describe_report

        report = __main__.sar_report
        reports = report if isinstance(report, list) else [report]
        lines = [describe_report(r) for r in reports]
        if isinstance(report, list) and reports:
            lines.append(translate("SARWorkbench", "cut list: {}").format(Path(reports[0]["cutlist"]).name))
        text = "\n".join(lines)
        App.Console.PrintMessage(text + "\n")
        if not preferences.quiet_export():
            ok = all(r["is_watertight"] for r in reports)
            box = QtWidgets.QMessageBox.information if ok else QtWidgets.QMessageBox.warning
            box(_main_window(), translate(self.NAME, self.MENU_TEXT), text)
        return report


def with_extension(path, chosen_filter):
    """A typed file name without an extension gets the chosen filter's first ("table" with
    "STEP (*.step *.stp)" gives "table.step"); one with an extension keeps it."""
    if Path(path).suffix:
        return path
    patterns = chosen_filter[chosen_filter.find("(") + 1:chosen_filter.rfind(")")].split()
    extension = patterns[0].lstrip("*") if patterns else ".step"
    return path + extension


class VariantsCommand(BaseCommand):
    NAME = "SAR_Variants"
    MENU_TEXT = QT_TRANSLATE_NOOP("SAR_Variants", "Variants...")
    TOOLTIP = QT_TRANSLATE_NOOP(
        "SAR_Variants", "Sizes from a table: select a Resizable (and a spreadsheet with the columns "
        "name, width, depth, height) or pick an OpenSCAD parameter-set file; makes one Resizable per "
        "row, named after it, or exports one file per row")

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
                _main_window(), translate("SARWorkbench", "OpenSCAD parameter sets"), "",
                translate("SARWorkbench", "Parameter sets (*.json)"))
            if not path:
                return
            sets = f"SARWorkbench.freecad.variants.sets_from_openscad({path!r})"
        choice = QtWidgets.QMessageBox.question(
            _main_window(), translate(self.NAME, self.MENU_TEXT),
            translate("SARWorkbench", "Make one Resizable per set in this document?\n(No: export "
                                      "one file per set to a folder instead)"),
            QtWidgets.QMessageBox.Yes | QtWidgets.QMessageBox.No | QtWidgets.QMessageBox.Cancel)
        if choice == QtWidgets.QMessageBox.Yes:
            self.make(obj, sets)
        elif choice == QtWidgets.QMessageBox.No:
            folder = QtWidgets.QFileDialog.getExistingDirectory(
                _main_window(), translate("SARWorkbench", "Export variants to"))
            if not folder:
                return
            kinds = ["stl", "3mf", "obj"] if is_mesh_source(obj) else ["step", "stl", "3mf", "obj"]
            kind, ok = QtWidgets.QInputDialog.getItem(_main_window(), translate(self.NAME, self.MENU_TEXT),
                                                      translate("SARWorkbench", "Format"), kinds, 0, False)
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
        App.Console.PrintMessage(translate("SARWorkbench", "{written} variant(s) written to {folder}, "
                                                           "{refused} refused").format(
            written=len(reports) - len(failed), folder=folder, refused=len(failed)) + "\n")
        return reports


COMMANDS = {cls.NAME: cls for cls in (MakeResizableCommand, ToggleSlabsCommand, KeepSizeCommand,
                                      GhostCommand, ExportCommand, VariantsCommand)}


def register():
    """Add the commands to FreeCAD (once)."""
    for name, cls in COMMANDS.items():
        if name not in Gui.listCommands():
            Gui.addCommand(name, cls())
    return list(COMMANDS)
