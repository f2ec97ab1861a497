"""Timings in a real FreeCAD window (run as ``freecad gui_bench.py`` under Xvfb by
``scripts/bench_freecad.py``): a Width edit as a designer makes it in the property editor, with
the redraw (set Width, recompute, the view redrawn), on the linked-leg bench in an App::Part and
on a side panel with 76 blind holes, and Make resizable on that panel. Medians over $SAR_EDITS
edits (11 by default), each also listed.

Writes the JSON to $SAR_RESULT. Ends with os._exit.
"""

import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
from tests.freecad_scripts import documents, gui_support  # noqa: E402

session = gui_support.Session()
EDITS = int(os.environ.get("SAR_EDITS", "11"))


def redrawn():
    """Recompute and redraw as the GUI does after a property edit, and wait for the paint."""
    import FreeCADGui as Gui
    from PySide import QtGui

    Gui.ActiveDocument.ActiveView.redraw()
    QtGui.QApplication.processEvents()


def make(selected):
    """Make resizable through the command, as the toolbar button does; (Resizable, seconds)."""
    import FreeCADGui as Gui

    doc = selected.Document
    before = {o.Name for o in doc.Objects}
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(selected)
    start = time.perf_counter()
    Gui.runCommand("SAR_MakeResizable")
    redrawn()
    seconds = time.perf_counter() - start
    Gui.Selection.clearSelection()
    made = [o for o in doc.Objects if o.Name not in before and hasattr(o, "SlabBoxes")]
    return made[0], seconds


def width_edits(obj, factors):
    """Seconds of each Width edit (one transaction, recompute, redraw), as the property editor."""
    doc = obj.Document
    extent = obj.Width.Value
    times = []
    for factor in factors:
        start = time.perf_counter()
        doc.openTransaction("Edit Width")
        obj.Width = extent * factor
        doc.commitTransaction()
        doc.recompute()
        redrawn()
        times.append(time.perf_counter() - start)
        if not str(obj.Status).startswith("OK"):
            raise RuntimeError(f"the benchmark's edit was refused: {obj.Status}")
    return times


def row(name, times, extra=None):
    data = {"median_s": statistics.median(times), "times_s": times}
    data.update(extra or {})
    session.step(name, **data)


def bench():
    import FreeCAD as App

    factors = [1.05 + 0.4 * k / max(EDITS - 1, 1) for k in range(EDITS + 1)]
    doc = App.newDocument("BenchLinked")
    bench_part = documents.linked_bench(doc)
    obj, made_s = make(bench_part)
    width_edits(obj, factors[:1])  # the first edit cuts the pieces: timed apart
    row("linked_bench", width_edits(obj, factors[1:]),
        {"make_s": made_s, "parts": len(obj.PartNames), "faces": len(obj.Shape.Faces)})
    doc = App.newDocument("BenchPanel")
    panel = documents.hole_panel(doc, holes=19, rows=4)
    if os.environ.get("SAR_PROFILE"):
        import cProfile
        import io
        import pstats

        profiler = cProfile.Profile()
        profiler.enable()
        obj, made_s = make(panel)
        profiler.disable()
        text = io.StringIO()
        pstats.Stats(profiler, stream=text).sort_stats("tottime").print_stats(25)
        session.result["profile_make"] = text.getvalue()
    else:
        obj, made_s = make(panel)
    width_edits(obj, factors[:1])
    if os.environ.get("SAR_PROFILE"):  # where an edit's time goes, for ``--profile``
        import cProfile
        import io
        import pstats

        profiler = cProfile.Profile()
        profiler.enable()
        width_edits(obj, factors[1:4])
        profiler.disable()
        text = io.StringIO()
        pstats.Stats(profiler, stream=text).sort_stats("tottime").print_stats(25)
        session.result["profile"] = text.getvalue()
    times = width_edits(obj, factors[1:])
    row("hole_panel", times, {"make_s": made_s, "holes": 76, "faces": len(panel.Shape.Faces),
                              "shown_s": shown_times(doc, obj.Shape, EDITS)})


def shown_times(doc, shape, count):
    """The baseline: seconds FreeCAD takes to show the same shape, given to a plain
    Part::Feature (a copy without its triangulation each time), and redraw."""
    plain = doc.addObject("Part::Feature", "ShownAlone")
    times = []
    for _ in range(count):
        fresh = shape.copy()
        start = time.perf_counter()
        plain.Shape = fresh
        redrawn()
        times.append(time.perf_counter() - start)
    doc.removeObject(plain.Name)
    return times


try:
    session.start_closing_dialogs()
    gui_support.prepare_window()
    bench()
    session.result["ok"] = True
except Exception:
    session.fail()
session.write()
os._exit(0)
