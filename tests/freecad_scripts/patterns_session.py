"""Rows of repeated elements in a real FreeCAD window: a bench of Part boxes made resizable, its
row of slats set to keep its pitch in the Patterns group, made deeper and shallower, undone,
saved and reopened, exported for manufacturing; a Draft array's row at its pitch in the cut
list; a PartDesign panel's row of 32 mm holes at its pitch, widened (run as ``freecad
patterns_session.py`` under Xvfb, with the checkout installed in the HOME's Mod folder).

Environment: $SAR_OUT (screenshots, files), $SAR_RESULT (the JSON the pytest side checks).
Ends with os._exit.
"""

import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
from tests.freecad_scripts import documents, gui_support  # noqa: E402
from tests.freecad_scripts.gui_support import (edit, grab_window, property_rows, settle,  # noqa: E402
                                               shoot, show_properties)

session = gui_support.Session()

#: The bench: two 40 mm sides 400 deep and 450 high, eight 1200 x 40 x 20 slats on them at a
#: 50 mm pitch across the depth, starting 5 mm in.
SLATS, SLAT_PITCH, SLAT_WIDTH, SLAT_START = 8, 50.0, 40.0, 5.0


def make_resizable(obj):
    import FreeCADGui as Gui

    doc = obj.Document
    before = {o.Name for o in doc.Objects}
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(obj)
    Gui.runCommand("SAR_MakeResizable")
    settle(0.3)
    Gui.Selection.clearSelection()
    return next(o for o in doc.Objects if o.Name not in before and hasattr(o, "SlabBoxes"))


def box_bench(doc):
    import FreeCAD as App

    V = App.Vector
    members = []
    for name, x in (("SideL", 0.0), ("SideR", 1160.0)):
        side = doc.addObject("Part::Box", name)
        side.Length, side.Width, side.Height = 40.0, 400.0, 450.0
        side.Placement.Base = V(x, 0.0, 0.0)
        members.append(side)
    for k in range(SLATS):
        slat = doc.addObject("Part::Box", f"Slat{k + 1}")
        slat.Length, slat.Width, slat.Height = 1200.0, SLAT_WIDTH, 20.0
        slat.Placement.Base = V(0.0, SLAT_START + SLAT_PITCH * k, 450.0)
        members.append(slat)
    bench = doc.addObject("App::Part", "Bench")
    for obj in members:
        bench.addObject(obj)
    doc.recompute()
    return bench


def slats_of(shape):
    """[(y min, y length, x length, valid)] of the solids lying on the sides, by y."""
    rows = [(s.BoundBox.YMin, s.BoundBox.YLength, s.BoundBox.XLength, s.isValid())
            for s in shape.Solids if s.BoundBox.ZMin > 449.0]
    return sorted(rows)


def state(obj):
    return {"mode": obj.DepthRow1, "count": obj.DepthRow1Count, "pitch": obj.DepthRow1Pitch.Value,
            "depth": obj.Depth.Value, "status": obj.Status, "slats": slats_of(obj.Shape),
            "solids": len(obj.Shape.Solids), "valid": obj.Shape.isValid(),
            "parts": sum(len(o.Shape.Solids) for o in obj.PartsContainer.Group)}


def cutlist_rows(reports):
    from SARWorkbench.ops.cutlist import read_cutlist

    rows = read_cutlist(open(reports[0]["cutlist"], encoding="utf-8").read())
    return [[r["name"], r["quantity"], list(r["dimensions_mm"])] for r in rows]


def bench():
    import FreeCAD as App
    import FreeCADGui as Gui

    from SARWorkbench.freecad.gui import commands

    App.ParamGet("User parameter:BaseApp/Preferences/Mod/SARWorkbench").SetBool("QuietExport", True)
    doc = App.newDocument("PatternBench")
    source = box_bench(doc)
    obj = make_resizable(source)
    for part in obj.PartsContainer.Group:
        part.ViewObject.ShapeColor = (0.72, 0.52, 0.33)
    start = state(obj)
    start["group"] = [p for p in obj.PropertiesList if obj.getGroupOfProperty(p) == "Patterns"]
    start["modes"] = obj.getEnumerationsOfProperty("DepthRow1")
    view_before = shoot(session.path("freecad-row-view-before.png"))
    regular_undo = doc.UndoCount
    edit(obj, "Depth", 600.0)
    regular = state(obj)
    edit(obj, "DepthRow1", "Pitch")
    pitch = state(obj)
    view_after = shoot(session.path("freecad-row-view-after.png"))
    show_properties(obj)
    pitch["rows"] = property_rows("Patterns")
    window = grab_window(session.path("freecad-row-pitch.png"))
    Gui.Selection.clearSelection()
    edit(obj, "Depth", 330.0)
    shallow = state(obj)
    shallow["hidden"] = [o.Label for o in obj.PartsContainer.Group if not o.ViewObject.Visibility]
    doc.undo()
    doc.recompute()
    settle(0.3)
    undo_depth = state(obj)
    undo_depth["hidden"] = [o.Label for o in obj.PartsContainer.Group if not o.ViewObject.Visibility]
    doc.undo()
    doc.recompute()
    settle(0.3)
    undo_mode = state(obj)
    undo_mode["undo_steps"] = regular_undo
    doc.redo()
    doc.recompute()
    settle(0.3)
    redone = state(obj)
    reports = commands.ExportCommand().export(obj, session.path("bench.step"), per_part=True)
    exported = {"files": sorted(os.path.basename(r["path"]) for r in reports), "cutlist": cutlist_rows(reports)}
    path = session.path("bench.FCStd")
    name = obj.Name
    doc.saveAs(path)
    App.closeDocument(doc.Name)
    settle(0.3)
    doc = App.openDocument(path)
    settle(0.3)
    obj = doc.getObject(name)
    reopened = state(obj)
    edit(obj, "Depth", 700.0)
    deeper = state(obj)
    session.step("bench", start=start, regular=regular, pitch=pitch, shallow=shallow, undo_depth=undo_depth,
                 undo_mode=undo_mode, redone=redone, exported=exported, reopened=reopened, deeper=deeper,
                 screenshots={"view_before": view_before, "view_after": view_after, "window": window})
    App.closeDocument(doc.Name)


def draft_array():
    import FreeCAD as App

    from SARWorkbench.freecad.gui import commands

    doc = App.newDocument("PatternSlats")
    bench = documents.slat_bench(doc)
    obj = make_resizable(bench)
    rows = list(obj.PatternNames)
    name = next((n for n in rows if n.startswith("Depth")), None)
    seen = {"rows": rows, "status_before": obj.Status}
    if name is not None:
        edit(obj, name, "Pitch")
        edit(obj, "Depth", 1280.0)  # 10 slats over 980 mm: 13 over the 1280
        shot = shoot(session.path("freecad-row-draft-array.png"))
        reports = commands.ExportCommand().export(obj, session.path("slats.step"), per_part=True)
        seen.update(count=getattr(obj, f"{name}Count"), pitch=getattr(obj, f"{name}Pitch").Value,
                    status=obj.Status, cutlist=cutlist_rows(reports), valid=obj.Shape.isValid(),
                    screenshot=shot)
    session.step("draft_array", **seen)
    App.closeDocument(doc.Name)


def hole_panel():
    import FreeCAD as App

    doc = App.newDocument("PatternPanel")
    panel = documents.hole_panel(doc)
    obj = make_resizable(panel)
    rows = list(obj.PatternNames)
    seen = {"rows": rows}
    name = next((n for n in rows if n.startswith("Width")), None)
    if name is not None:
        edit(obj, name, "Pitch")
        edit(obj, "Width", 1000.0)
        shape = obj.Shape
        try:
            shape.check(True)  # FreeCAD's BOP check: raises on what it finds
            bop = "ok"
        except Exception as error:  # noqa: BLE001 -- what it found is the test's figure
            bop = str(error)
        centres = sorted({round(f.Surface.Center.x, 6) for f in shape.Faces
                          if type(f.Surface).__name__ == "Cylinder" and f.Surface.Center.y < 100.0})
        shot = shoot(session.path("freecad-row-holes.png"), fit=obj)
        # the panel rebuilt at that width with as many holes as fit at 32 mm inside its setbacks
        truth = documents.hole_panel(doc, name="Truth", width=1000.0, holes=len(centres)).Shape
        seen.update(count=getattr(obj, f"{name}Count"), pitch=getattr(obj, f"{name}Pitch").Value,
                    status=obj.Status, valid=shape.isValid(), bop=bop, state=list(obj.State),
                    centres=centres, volume_after=shape.Volume, truth_volume=truth.Volume,
                    difference=truth.cut(shape).Volume + shape.cut(truth).Volume,
                    screenshot=shot)
    session.step("hole_panel", **seen)
    App.closeDocument(doc.Name)


try:
    session.start_closing_dialogs()
    gui_support.prepare_window()
    for step in (bench, draft_array, hole_panel):
        try:
            step()
        except Exception:
            session.step(step.__name__, error=traceback.format_exc())
    session.succeed()
except Exception:
    session.fail()
session.write()
os._exit(0)
