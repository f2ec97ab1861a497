"""Run by FreeCAD's own Python (``freecadcmd installed_workbench.py``) with the checkout
installed in a temporary HOME's Mod folder: the workbench as FreeCAD loads it.

Writes what it saw as JSON to $SAR_RESULT; every check is made by the pytest side.
"""

import json
import os
import sys
import traceback

result = {"python": sys.version.split()[0]}
try:
    import FreeCAD
    import Mesh
    import numpy

    result["numpy"] = numpy.__version__
    result["freecad"] = ".".join(FreeCAD.Version()[:3])
    result["mod_paths"] = [p for p in sys.path if p.rstrip("/.").endswith("Mod/SARWorkbench")]
    import SARWorkbench
    import SARWorkbench.freecad as sar
    from SARWorkbench.freecad import export

    result["package"] = os.path.realpath(SARWorkbench.__file__)
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.dirname(os.path.dirname(here)))
    from tests.freecad_scripts import furniture

    doc = FreeCAD.newDocument("Installed")
    box = furniture.rounded_box(100.0, 60.0, 40.0, 5.0)
    src = doc.addObject("Part::Feature", "Box")
    src.Shape = box
    mesh_src = doc.addObject("Mesh::Feature", "BoxMesh")
    mesh_src.Mesh = Mesh.Mesh(box.tessellate(0.05))
    sheet = doc.addObject("Spreadsheet::Sheet", "Params")
    sheet.set("B1", "180")
    sheet.setAlias("B1", "CabWidth")
    doc.recompute()
    solid = sar.make_resizable(src)
    mesh = sar.make_resizable(mesh_src)
    solid.setExpression("Width", "Params.CabWidth")
    mesh.Height = 90.0
    doc.recompute()
    result["solid"] = {"type": solid.TypeId, "volume": solid.Shape.Volume, "source_volume": src.Shape.Volume,
                       "extents": [solid.Shape.BoundBox.XLength, solid.Shape.BoundBox.YLength,
                                   solid.Shape.BoundBox.ZLength], "status": solid.Status}
    result["mesh"] = {"type": mesh.TypeId, "height": mesh.Mesh.BoundBox.ZLength,
                      "watertight": mesh.Watertight, "status": mesh.Status}
    mesh.Height = 5.0
    doc.recompute()
    result["refused"] = {"state": list(mesh.State), "status": mesh.Status, "label": mesh.Label,
                         "height_kept": mesh.Mesh.BoundBox.ZLength}
    mesh.Height = 70.0
    doc.recompute()
    result["recovered"] = {"state": list(mesh.State), "height": mesh.Mesh.BoundBox.ZLength}
    out = os.environ["SAR_RESULT"]
    result["export"] = export.export_result(mesh, os.path.join(os.path.dirname(out), "mesh.stl"))
    # a cabinet of Part boxes in an App::Part, widened and exported for manufacturing
    from tests.freecad_scripts import documents

    cabinet = doc.addObject("App::Part", "Cabinet")
    documents.part_cabinet(doc, container=cabinet)
    resized = sar.make_resizable(cabinet)
    resized.Width = 1000.0
    doc.recompute()
    folder = os.path.join(os.path.dirname(out), "cabinet")
    os.makedirs(folder)
    reports = export.export_parts(resized, os.path.join(folder, "cabinet.step"))
    with open(reports[0]["cutlist"], encoding="utf-8") as stream:
        result["cutlist"] = {"text": stream.read(), "files": sorted(os.listdir(folder)), "status": resized.Status}
    path = os.path.join(os.path.dirname(out), "installed.FCStd")
    doc.saveAs(path)
    names = solid.Name, mesh.Name
    FreeCAD.closeDocument(doc.Name)
    doc = FreeCAD.openDocument(path)
    solid, mesh = (doc.getObject(n) for n in names)
    doc.getObject("Params").set("B1", "240")
    mesh.Height = 100.0
    doc.recompute()
    result["reopened"] = {"width": solid.Shape.BoundBox.XLength, "volume": solid.Shape.Volume,
                          "height": mesh.Mesh.BoundBox.ZLength, "proxy": type(solid.Proxy).__name__,
                          "states": [list(solid.State), list(mesh.State)]}
    result["ok"] = True
except Exception:
    result["ok"] = False
    result["error"] = traceback.format_exc()
with open(os.environ["SAR_RESULT"], "w") as stream:
    json.dump(result, stream, indent=1)
