"""A dining chair's mesh made resizable in a real FreeCAD window, its seat height changed in its
Dimensions group, undone, its Kind switched, and photographed (run as ``freecad
dimensions_session.py`` under Xvfb, with the checkout installed in the HOME's Mod folder).

Environment: $SAR_CHAIR (an STL of the chair family), $SAR_OUT (screenshots), $SAR_RESULT (the
JSON the pytest side checks). Ends with os._exit.
"""

import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
from tests.freecad_scripts import gui_support  # noqa: E402
from tests.freecad_scripts.gui_support import (edit, grab_window, property_rows, report_text, settle,  # noqa: E402
                                               shoot, show_properties)

session = gui_support.Session()


def levels(obj):
    """The heights the chair's points lie at (mm, to 1e-3): its seat, rails and back are flat
    levels, so where each went says what moved."""
    import numpy as np

    points = np.array([tuple(p.Vector) for p in obj.Mesh.Points])
    return np.unique(np.round(points[:, 2], 3)).tolist()


def chair():
    import FreeCAD as App
    import FreeCADGui as Gui
    import Mesh

    doc = App.newDocument("Chair")
    source = doc.addObject("Mesh::Feature", "Chair")
    source.Mesh = Mesh.Mesh(os.environ["SAR_CHAIR"])
    doc.recompute()
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(source)
    Gui.runCommand("SAR_MakeResizable")
    settle(0.3)
    Gui.Selection.clearSelection()
    obj = next(o for o in doc.Objects if hasattr(o, "SlabBoxes"))
    obj.ViewObject.ShapeColor = (0.72, 0.52, 0.33)
    dims = {p: getattr(obj, p).Value for p in obj.PropertiesList if obj.getGroupOfProperty(p) == "Dimensions"}
    start = {"dims": dims, "height": obj.Height.Value, "levels": levels(obj), "status": obj.Status,
             "zlength": obj.Mesh.BoundBox.ZLength, "kind": obj.Kind}
    show_properties(obj)
    start["rows"] = property_rows("Dimensions")
    Gui.Selection.clearSelection()
    view_before = shoot(session.path("freecad-seat-height-view-before.png"))
    edit(obj, "SeatHeight", 560.0)
    raised = {"levels": levels(obj), "height": obj.Height.Value, "zlength": obj.Mesh.BoundBox.ZLength,
              "status": obj.Status, "state": list(obj.State), "seat_height": obj.SeatHeight.Value}
    view_after = shoot(session.path("freecad-seat-height-view-after.png"))
    # the window before and after, the same camera (fitted to the taller chair, with room)
    Gui.ActiveDocument.ActiveView.zoomOut()
    show_properties(obj)
    raised["rows"] = property_rows("Dimensions")
    after = grab_window(session.path("freecad-seat-height-after.png"))
    doc.undo()
    doc.recompute()
    settle(0.5)
    before = grab_window(session.path("freecad-seat-height-before.png"))
    Gui.Selection.clearSelection()
    undone = {"levels": levels(obj), "zlength": obj.Mesh.BoundBox.ZLength, "seat_height": obj.SeatHeight.Value,
              "height": obj.Height.Value}
    seen = len(report_text())
    edit(obj, "SeatHeight", 5.0)
    refused = {"status": obj.Status, "seat_height": obj.SeatHeight.Value, "report": report_text()[seen:],
               "zlength": obj.Mesh.BoundBox.ZLength, "state": list(obj.State)}
    edit(obj, "Kind", "Other")
    other = {"dims": [p for p in obj.PropertiesList if obj.getGroupOfProperty(p) == "Dimensions"],
             "status": obj.Status}
    session.step("chair", start=start, raised=raised, undone=undone, refused=refused, other=other,
                 screenshots={"before": before, "after": after, "view_before": view_before,
                              "view_after": view_after})


try:
    session.start_closing_dialogs()
    gui_support.prepare_window()
    try:
        chair()
    except Exception:
        session.step("chair", error=traceback.format_exc())
    session.succeed()
except Exception:
    session.fail()
session.write()
os._exit(0)
