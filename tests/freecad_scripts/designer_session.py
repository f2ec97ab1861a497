"""Furniture built in a real FreeCAD window the way designers build it, made resizable with the
workbench's commands, edited, and photographed (run as ``freecad designer_session.py`` under
Xvfb, with the checkout installed in the HOME's Mod folder).

Each scenario is one function writing its step of the result; a scenario that raises writes its
traceback into its own step, and the others still run. Environment: $SAR_OUT (screenshots,
files), $SAR_RESULT (the JSON the pytest side checks). Ends with os._exit.
"""

import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
from tests.freecad_scripts import documents, gui_support  # noqa: E402
from tests.freecad_scripts.gui_support import report_text, settle, shoot  # noqa: E402

session = gui_support.Session()


def make_resizable(*selected):
    """Select these objects and run Make resizable, as the toolbar button does; returns the new
    Resizables."""
    import FreeCADGui as Gui

    doc = selected[0].Document
    before = {o.Name for o in doc.Objects}
    Gui.Selection.clearSelection()
    for obj in selected:
        Gui.Selection.addSelection(obj)
    Gui.runCommand("SAR_MakeResizable")
    settle(0.3)
    Gui.Selection.clearSelection()
    return [o for o in doc.Objects if o.Name not in before and hasattr(o, "SlabBoxes")]


def toggle_slabs(selected):
    import FreeCADGui as Gui

    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(selected)
    Gui.runCommand("SAR_ToggleSlabs")
    Gui.Selection.clearSelection()
    settle()


def global_box(obj):
    """[[xmin, ymin, zmin], [xmax, ymax, zmax]] of an object's shape where it stands."""
    import FreeCAD as App

    shape = obj.Shape.copy()
    shape.Placement = App.Placement(obj.getGlobalPlacement())
    box = shape.BoundBox
    return [[box.XMin, box.YMin, box.ZMin], [box.XMax, box.YMax, box.ZMax]]


def drawing(obj):
    """What the view shows of an object: its display mode, its visibility, whether its
    container and its own view provider draw it."""
    view = obj.ViewObject
    return {"mode": view.DisplayMode, "visible": bool(view.Visibility), "shown": bool(view.isVisible()),
            "proxy": type(view.Proxy).__name__ if view.Proxy is not None else None}


def scenario(function):
    """Run one scenario; its traceback, if any, goes into its own step."""
    try:
        function()
    except Exception:
        session.step(function.__name__, error=traceback.format_exc())


# -- 1: an App::Part of Part boxes: its resized parts are drawn, and its slabs ------------------

def app_part_table():
    import FreeCAD as App

    doc = App.newDocument("AppPartTable")
    container = doc.addObject("App::Part", "Table")
    pieces = documents.part_table(doc, container=container)
    for piece in pieces:
        piece.ViewObject.ShapeColor = (0.72, 0.52, 0.33) if piece.Name == "Top" else (0.28, 0.27, 0.3)
    made = make_resizable(container)
    driver = made[0]
    resized = driver.PartsContainer
    before = shoot(session.path("freecad-app-part-table-before.png"))
    driver.Width = 2000.0
    doc.recompute()
    settle()
    after = shoot(session.path("freecad-app-part-table-after.png"))
    toggle_slabs(resized)
    slabs = shoot(session.path("freecad-app-part-table-slabs.png"))
    session.step("app_part_table", made=len(made), parts=[drawing(c) for c in resized.Group],
                 driver_visible=driver.ViewObject.Visibility, container_visible=resized.ViewObject.Visibility,
                 show_slabs=driver.ViewObject.ShowSlabs, boxes=[global_box(c) for c in resized.Group],
                 labels=[c.Label for c in resized.Group], status=driver.Status,
                 screenshots={"before": before, "after": after, "slabs": slabs})


# -- 2: a bench of one leg and three App::Links to it, a rail and its Part Mirror -------------

def linked_bench():
    import FreeCAD as App

    from SARWorkbench.cutlist import read_cutlist
    from SARWorkbench.freecad.gui import commands

    doc = App.newDocument("LinkedBench")
    bench = documents.linked_bench(doc)
    for obj in bench.Group:
        obj.ViewObject.ShapeColor = (0.45, 0.3, 0.18) if obj.Label == "Seat" else (0.25, 0.25, 0.28)
    made = make_resizable(bench)
    driver = made[0]
    resized = driver.PartsContainer
    before = shoot(session.path("freecad-linked-bench-before.png"))
    driver.Width = 1800.0
    doc.recompute()
    settle()
    after = shoot(session.path("freecad-linked-bench-after.png"))
    App.ParamGet("User parameter:BaseApp/Preferences/Mod/SARWorkbench").SetBool("QuietExport", True)
    reports = commands.ExportCommand().export(driver, session.path("bench.step"), per_part=True)
    rows = read_cutlist(open(reports[0]["cutlist"], encoding="utf-8").read()) if reports else []
    session.step("linked_bench", part_names=list(driver.PartNames), labels=[c.Label for c in resized.Group],
                 parts=[drawing(c) for c in resized.Group], boxes=[global_box(c) for c in resized.Group],
                 files=[os.path.basename(r["path"]) for r in reports or []],
                 cutlist=[[r["name"], r["quantity"], list(r["dimensions_mm"])] for r in rows],
                 status=driver.Status, screenshots={"before": before, "after": after})


SCENARIOS = [app_part_table, linked_bench]

try:
    import FreeCADGui as Gui

    session.start_closing_dialogs()
    gui_support.prepare_window()
    for function in SCENARIOS:
        scenario(function)
    session.result["report"] = report_text()
    session.result["dialogs"] = session.dialogs
    session.result["ok"] = True
except Exception:
    session.fail()
session.write()
os._exit(0)
