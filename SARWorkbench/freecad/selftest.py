"""The workbench's App tests in FreeCAD's test framework: ``freecadcmd -t SARWorkbench``.

They run in FreeCAD's own Python (numpy 1.24 on Debian), with objects built by FreeCAD's own
tools, and check what a user of the App side relies on: an exact resize of a filleted solid,
furniture of several parts resized as one, a refusal that keeps the last good result, save and
reopen. The full suite is pytest's (tests/); these are the ones FreeCAD users can run themselves.
"""

import os
import shutil
import tempfile
import unittest

import FreeCAD
import Part

V = FreeCAD.Vector


class ResizableTest(unittest.TestCase):
    def setUp(self):
        self.doc = FreeCAD.newDocument("SARSelfTest")
        self.folder = tempfile.mkdtemp(prefix="sar-selftest-")

    def tearDown(self):
        FreeCAD.closeDocument(self.doc.Name)
        shutil.rmtree(self.folder, ignore_errors=True)

    def rounded_box(self, name, x, y, z, radius, at=V(0, 0, 0)):
        box = Part.makeBox(x, y, z, at)
        obj = self.doc.addObject("Part::Feature", name)
        obj.Shape = box.makeFillet(radius, box.Edges)
        return obj

    def test_a_filleted_solid_grows_by_its_cross_section(self):
        import SARWorkbench.freecad as sar

        src = self.rounded_box("Box", 100.0, 60.0, 40.0, 5.0)
        self.doc.recompute()
        obj = sar.make_resizable(src)
        obj.Width = 175.0
        self.doc.recompute()
        area = 60.0 * 40.0 - (4.0 - 3.141592653589793) * 25.0
        self.assertTrue(obj.Status.startswith("OK"), obj.Status)
        self.assertAlmostEqual(obj.Shape.Volume, src.Shape.Volume + 75.0 * area, delta=1e-6)
        self.assertAlmostEqual(obj.Shape.BoundBox.XLength, 175.0, places=9)
        self.assertEqual(len(obj.Shape.Faces), len(src.Shape.Faces))
        self.assertTrue(obj.Shape.isValid())

    def test_parts_of_a_table_move_with_one_map(self):
        import SARWorkbench.freecad as sar

        container = self.doc.addObject("App::Part", "Table")
        top = self.doc.addObject("Part::Box", "Top")
        top.Length, top.Width, top.Height = 1400.0, 800.0, 40.0
        top.Placement.Base = V(0, 0, 710)
        container.addObject(top)
        for k, (x, y) in enumerate([(70, 70), (1330, 70), (70, 730), (1330, 730)]):
            leg = self.doc.addObject("Part::Cylinder", f"Leg{k + 1}")
            leg.Radius, leg.Height = 25.0, 710.0
            leg.Placement.Base = V(x, y, 0)
            container.addObject(leg)
        container.Placement.Base = V(0, 2000, 0)
        self.doc.recompute()
        obj = sar.make_resizable(container)
        obj.Width = 2000.0
        self.doc.recompute()
        self.assertTrue(obj.Status.startswith("OK"), obj.Status)
        self.assertEqual(len(obj.Shape.Solids), 5)
        far = sorted(s.BoundBox.XMin for s in obj.Shape.Solids[1:])[-1]
        self.assertAlmostEqual(far, 2000.0 - 70.0 - 25.0, places=6)
        self.assertAlmostEqual(obj.Shape.BoundBox.YMin, 2000.0, places=6)  # where the table stands

    def test_a_refused_size_keeps_the_last_good_result(self):
        import SARWorkbench.freecad as sar

        src = self.rounded_box("Box", 100.0, 60.0, 40.0, 5.0)
        self.doc.recompute()
        obj = sar.make_resizable(src)
        obj.Width = 5.0
        self.doc.recompute()
        self.assertTrue(obj.Status.startswith("Refused"), obj.Status)
        self.assertIn("MinWidth", obj.Status)
        self.assertNotIn("Invalid", obj.State)
        self.assertAlmostEqual(obj.Shape.BoundBox.XLength, 100.0, places=9)

    def test_save_and_reopen_keeps_working(self):
        import SARWorkbench.freecad as sar

        src = self.rounded_box("Box", 100.0, 60.0, 40.0, 5.0)
        self.doc.recompute()
        obj = sar.make_resizable(src)
        obj.Depth = 90.0
        self.doc.recompute()
        name = obj.Name
        path = os.path.join(self.folder, "reopen.FCStd")
        self.doc.saveAs(path)
        FreeCAD.closeDocument(self.doc.Name)
        self.doc = FreeCAD.openDocument(path)
        obj = self.doc.getObject(name)
        obj.Depth = 120.0
        self.doc.recompute()
        self.assertTrue(obj.Status.startswith("OK"), obj.Status)
        self.assertAlmostEqual(obj.Shape.BoundBox.YLength, 120.0, places=9)
        self.assertTrue(obj.Proxy._cache.restored)  # the analysis came from the file
