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
from tests.freecad_scripts.gui_support import edit, report_text, settle, shoot  # noqa: E402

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


def table_in_app_part(document, prefix):
    """A new document with the five-part table in an App::Part "Table", made resizable:
    (document, container, Resizable)."""
    import FreeCAD as App

    doc = App.newDocument(document)
    container = doc.addObject("App::Part", "Table")
    documents.part_table(doc, prefix, container)
    return doc, container, make_resizable(container)[0]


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

    from SARWorkbench.ops.cutlist import read_cutlist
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


# -- 3: a bookcase whose shelves stand at computed heights changes height ---------------------

def bookcase():
    import FreeCAD as App

    doc = App.newDocument("Bookcase")
    case = documents.bookcase(doc)
    for obj in case.Group:
        obj.ViewObject.ShapeColor = (0.85, 0.75, 0.6) if obj.Label != "Back" else (0.6, 0.5, 0.4)
    shelves = {o.Label: o.Placement.Base.z for o in case.Group if o.Label.startswith("Shelf")}
    driver = make_resizable(case)[0]
    before = shoot(session.path("freecad-bookcase-before.png"))
    driver.Height = 2200.0
    doc.recompute()
    settle()
    after = shoot(session.path("freecad-bookcase-after.png"))
    resized = {c.Label[:-len("_resized")]: global_box(c) for c in driver.PartsContainer.Group}
    session.step("bookcase", shelves=shelves, status=driver.Status, slabs=list(driver.SlabsZ),
                 boxes=resized, height=driver.Height.Value, screenshots={"before": before, "after": after})


# -- 4: a side panel with blind shelf-pin holes changes thickness ----------------------------

def hole_panel():
    import FreeCAD as App

    doc = App.newDocument("HolePanel")
    panel = documents.hole_panel(doc)
    driver = make_resizable(panel)[0]
    driver.ViewObject.ShowSlabs = "Z"
    seen = len(report_text())
    thicknesses = []
    for thickness in (25.0, 15.0, 19.0):
        driver.Height = thickness
        doc.recompute()
        settle()
        shape = driver.Shape
        thicknesses.append({"asked": thickness, "got": shape.BoundBox.ZLength, "valid": shape.isValid(),
                            "faces": len(shape.Faces), "status": driver.Status, "state": list(driver.State)})
    shot = shoot(session.path("freecad-hole-panel.png"))
    session.step("hole_panel", thicknesses=thicknesses, source_faces=len(panel.Shape.Faces),
                 report=report_text()[seen:], screenshot=shot)


# -- 5: a document saved by a FreeCAD without the workbench, opened again with it ---------------

def round_trip():
    import shutil
    import subprocess
    import tempfile

    import FreeCAD as App

    doc, _, driver = table_in_app_part("RoundTrip", "Trip")
    name = driver.Name
    first = session.path("round-trip.FCStd")
    doc.saveAs(first)
    App.closeDocument(doc.Name)
    plain = session.path("round-trip-plain.FCStd")
    script = session.path("plain_freecad.py")
    with open(script, "w", encoding="utf-8") as stream:
        stream.write(f"import FreeCAD\ndoc = FreeCAD.openDocument({first!r})\n"
                     f"proxy = doc.getObject({name!r}).Proxy\ndoc.recompute()\ndoc.saveAs({plain!r})\n"
                     f"open({plain + '.proxy'!r}, 'w').write(repr(proxy))\n")
    home = tempfile.mkdtemp(prefix="plain-home-")  # no Mod folder: FreeCAD without the workbench
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["HOME"] = home
    subprocess.run([shutil.which("freecadcmd"), script], env=env, capture_output=True, timeout=120,
                   stdin=subprocess.DEVNULL)
    plain_proxy = open(plain + ".proxy", encoding="utf-8").read()
    doc = App.openDocument(plain)
    settle(0.5)
    driver = doc.getObject(name)
    driver.Width = 1900.0
    doc.recompute()
    settle()
    shot = shoot(session.path("freecad-round-trip.png"))
    parts = driver.PartsContainer.Group
    session.step("round_trip", plain_proxy=plain_proxy, proxy=type(driver.Proxy).__name__,
                 view_proxy=type(driver.ViewObject.Proxy).__name__,
                 part_proxies=[type(p.Proxy).__name__ for p in parts],
                 part_views=[type(p.ViewObject.Proxy).__name__ for p in parts],
                 width=driver.Shape.BoundBox.XLength, status=driver.Status,
                 top=global_box(parts[0]), screenshot=shot)


# -- 6: Draft arrays of slats, plain and of links, in the cut list -----------------------------

def draft_arrays():
    import FreeCAD as App

    from SARWorkbench.ops.cutlist import read_cutlist
    from SARWorkbench.freecad.gui import commands

    App.ParamGet("User parameter:BaseApp/Preferences/Mod/SARWorkbench").SetBool("QuietExport", True)
    seen = {}
    for use_link in (False, True):
        kind = "linked" if use_link else "plain"
        doc = App.newDocument(f"Slats{kind.title()}")
        bench = documents.slat_bench(doc, use_link=use_link)
        driver = make_resizable(bench)[0]
        driver.Width = 1500.0
        doc.recompute()
        settle()
        shot = shoot(session.path(f"freecad-slats-{kind}.png"))
        reports = commands.ExportCommand().export(driver, session.path(f"slats-{kind}.step"), per_part=True)
        rows = read_cutlist(open(reports[0]["cutlist"], encoding="utf-8").read()) if reports else []
        seen[kind] = {"part_names": list(driver.PartNames), "status": driver.Status,
                      "files": [os.path.basename(r["path"]) for r in reports or []],
                      "cutlist": [[r["name"], r["quantity"], list(r["dimensions_mm"]), r["is_board"]] for r in rows],
                      "cutlist_files": [r["files"] for r in rows],
                      "screenshot": shot}
    session.step("draft_arrays", **seen)


# -- 7: refusals: the real size stays in the property, one line everywhere, a way out ----------

def status_bar_after(text, seconds=10.0):
    """The status bar's message once it holds ``text`` (FreeCAD's own flash comes first)."""
    import time

    import FreeCADGui as Gui

    bar = Gui.getMainWindow().statusBar()
    waited = time.monotonic() + seconds
    while text not in bar.currentMessage() and time.monotonic() < waited:
        settle(0.1)
    return bar.currentMessage()


def refusals():
    import FreeCAD as App

    from SARWorkbench.freecad import variants

    doc, _, driver = table_in_app_part("Refusals", "Desk")
    undo_before = doc.UndoCount
    seen = len(report_text())
    edit(driver, "Width", 100.0)
    narrow = {"width": driver.Width.Value, "status": driver.Status, "state": list(driver.State),
              "extent": driver.Shape.BoundBox.XLength, "report": report_text()[seen:],
              "status_bar": status_bar_after("cannot make the Width"),
              "parts_width": global_box(driver.PartsContainer.Group[0])}
    import FreeCADGui as Gui

    shoot(session.path("freecad-refusal-view.png"))  # fitted to the table
    Gui.Selection.addSelection(driver)  # the property editor shows its Width: the real one
    settle(0.3)
    shot = gui_support.grab_window(session.path("freecad-refusal.png"))
    Gui.Selection.clearSelection()
    edit(driver, "Depth", 900.0)  # another size after a refusal: done from the real width
    after = {"width": driver.Width.Value, "depth": driver.Depth.Value, "status": driver.Status,
             "extent": [driver.Shape.BoundBox.XLength, driver.Shape.BoundBox.YLength]}
    doc.undo()  # one step takes the depth edit back
    doc.recompute()
    undone = {"depth": driver.Depth.Value, "extent": driver.Shape.BoundBox.YLength, "width": driver.Width.Value}
    seen = len(report_text())
    edit(driver, "Width", 1.0e8)  # 100 km: a typo's extra zeros
    huge = {"width": driver.Width.Value, "status": driver.Status, "extent": driver.Shape.BoundBox.XLength,
            "report": report_text()[seen:]}
    App.Units.setSchema(3)  # Imperial decimal
    edit(driver, "Width", 100.0)
    imperial = {"status": driver.Status, "width": driver.Width.UserString}
    App.Units.setSchema(0)
    seen = len(report_text())
    made = variants.make_variants(driver, {"wide": (1800.0, None, None), "tiny": (50.0, None, None)})
    settle()
    varied = {"labels": [v.Label for v in made], "report": report_text()[seen:],
              "tiny": [o.Label for o in doc.Objects if o.Label.endswith("_tiny")]}
    session.step("refusals", narrow=narrow, after=after, undone=undone, huge=huge, imperial=imperial,
                 variants=varied, undo_steps=doc.UndoCount - undo_before, screenshot=shot)


# -- 8: rough edges --------------------------------------------------------------------------

def rough_edges():
    import FreeCAD as App
    import FreeCADGui as Gui

    from SARWorkbench.freecad import wording
    from SARWorkbench.freecad.gui import commands

    doc = App.newDocument("RoughEdges")
    container = doc.addObject("App::Part", "Table")
    documents.part_table(doc, "Edge", container)
    plain = doc.addObject("Part::Box", "PlainBox")
    plain.Placement.Base = App.Vector(0, 2000, 0)
    doc.recompute()
    seen = len(report_text())
    driver = make_resizable(container)[0]
    made = {"report": report_text()[seen:], "status_bar": Gui.getMainWindow().statusBar().currentMessage()}
    export = {}
    for name, obj in (("plain_box", plain), ("driver", driver), ("resized_part", driver.PartsContainer.Group[0])):
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(obj)
        export[name] = commands.ExportCommand().IsActive()
    Gui.Selection.clearSelection()
    extensions = [commands.with_extension("/tmp/table", "STEP (*.step *.stp)"),
                  commands.with_extension("/tmp/table", "3MF (*.3mf)"),
                  commands.with_extension("/tmp/table.stl", "STEP (*.step *.stp)")]
    # Delete in the tree: the Resizable goes with its container of resized parts
    count = len(doc.Objects)
    container_name = driver.PartsContainer.Name
    Gui.Selection.addSelection(driver)
    session.answer_yes = True  # FreeCAD asks whether the resized parts, which use it, may break
    asked = len(session.dialogs)
    Gui.runCommand("Std_Delete")
    settle(0.5)
    session.answer_yes = False
    deleted = {"removed": count - len(doc.Objects), "container_left": doc.getObject(container_name) is not None,
               "source_visible": container.ViewObject.Visibility,
               "left": sorted(o.Label for o in doc.Objects if o.Label.endswith("_resized")),
               "asked": session.dialogs[asked:],
               "origins": sum(o.TypeId == "App::Origin" for o in doc.Objects),
               "holders": sum(o.TypeId in ("App::Part", "PartDesign::Body") for o in doc.Objects),
               "objects": sorted(o.Name for o in doc.Objects if o.TypeId not in ("App::Origin", "App::Line", "App::Plane"))}
    # a stage of a PartDesign body selected (its legs pad, not its tip): the body is resized
    body = documents.partdesign_table(doc, "Desk")
    stage = doc.getObject("DeskLegs")
    seen = len(report_text())
    stage_made = make_resizable(stage)
    stage_result = {"source": stage_made[0].Source.Name if stage_made else None, "tip": body.Tip.Name,
                    "height": stage_made[0].Height.Value if stage_made else None,
                    "report": report_text()[seen:]}
    session.step("rough_edges", made=made, export=export, extensions=extensions, deleted=deleted,
                 stage=stage_result, noise=wording.number(-4.44089e-16, 1.0),
                 slab_lines=list(stage_made[0].SlabsX) if stage_made else [])


# -- the designer's controls: Stretch per part, keep a part's size, the source's ghost, the
# change report ---------------------------------------------------------------------------------

def designer_controls():
    import FreeCAD as App
    import FreeCADGui as Gui

    doc = App.newDocument("Controls")
    bench = documents.linked_bench(doc)
    driver = make_resizable(bench)[0]
    parts = {c.Label[:-len("_resized")]: c for c in driver.PartsContainer.Group}
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(parts["Rail"])  # the front rail, picked in the view
    Gui.runCommand("SAR_KeepSize")
    settle(0.3)
    Gui.Selection.clearSelection()
    kept_mode = parts["Rail"].Stretch
    seen = len(report_text())
    edit(driver, "Width", 1800.0)
    never = {"stretch": list(driver.PartStretch), "boxes": {k: global_box(c) for k, c in parts.items()},
             "changes": list(driver.Changes), "report": report_text()[seen:], "status": driver.Status}
    plain = shoot(session.path("freecad-controls-kept-rail.png"))
    toggle_ghost(driver.PartsContainer)
    ghost_nodes = driver.ViewObject.Proxy.ghost_root.getNumChildren()
    ghost = shoot(session.path("freecad-controls-ghost.png"))
    toggle_ghost(driver.PartsContainer)
    parts["Rail"].Stretch = "auto"
    parts["Seat"].Stretch = "only"  # only the seat stretches: legs and rails keep their size
    doc.recompute()
    settle()
    only = {"stretch": list(driver.PartStretch), "boxes": {k: global_box(c) for k, c in parts.items()},
            "modes": {k: c.Stretch for k, c in parts.items()}}
    session.step("designer_controls", kept_mode=kept_mode, never=never, only=only, ghost_nodes=ghost_nodes,
                 ghost_off=driver.ViewObject.Proxy.ghost_root.getNumChildren(),
                 screenshots={"plain": plain, "ghost": ghost})


def toggle_ghost(selected):
    import FreeCADGui as Gui

    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(selected)
    Gui.runCommand("SAR_ToggleGhost")
    Gui.Selection.clearSelection()
    settle()


SCENARIOS = [app_part_table, linked_bench, bookcase, hole_panel, round_trip, draft_arrays, refusals,
             rough_edges, designer_controls]

try:

    session.start_closing_dialogs()
    gui_support.prepare_window()
    for function in SCENARIOS:
        scenario(function)
    session.succeed()
except Exception:
    session.fail()
session.write()
os._exit(0)
