"""A document saved by an earlier release opens and keeps working: its objects' proxies name
modules (SARWorkbench.freecad.resizable, .resized_parts) that must stay where they are.

tests/data/freecad/saved-by-0.1.0.FCStd was saved by the workbench as it was before its modules
were arranged in layers: a rounded box made 180 mm wide, its mesh made 75 mm deep, and a table of
five Part objects in an App::Part made 1600 mm wide.
"""

import shutil
from pathlib import Path

import pytest

from tests.freecad_scripts.support import require_freecad

FreeCAD = require_freecad()

import SARWorkbench.freecad as sar  # noqa: E402

pytestmark = pytest.mark.freecad
SAVED = Path(__file__).parent / "data" / "freecad" / "saved-by-0.1.0.FCStd"


def _resized_parts(doc):
    return [o for o in doc.Objects if type(getattr(o, "Proxy", None)).__name__ == "ResizedPart"]


@pytest.fixture
def reopened(tmp_path):
    copy = tmp_path / SAVED.name  # never the fixture itself: a recompute may save backups
    shutil.copy(SAVED, copy)
    doc = FreeCAD.openDocument(str(copy))
    yield doc
    FreeCAD.closeDocument(doc.Name)


def test_a_document_saved_before_the_layers_opens_with_live_objects(reopened):
    box, mesh, table = (reopened.getObject(n) for n in ("Resizable", "Resizable001", "Resizable002"))
    for obj in (box, mesh, table):
        assert type(obj.Proxy).__module__ == "SARWorkbench.freecad.resizable", obj.Name
        assert obj.Proxy.version == sar.VERSION and obj.Status.startswith("OK"), obj.Status
    assert box.Shape.BoundBox.XLength == pytest.approx(180.0, abs=1e-6)
    assert mesh.Mesh.BoundBox.YLength == pytest.approx(75.0, abs=1e-4)
    parts = _resized_parts(reopened)
    assert len(parts) == 5 and all(type(p.Proxy).__module__ == "SARWorkbench.freecad.resized_parts" for p in parts)


def test_a_reopened_old_document_resizes_again(reopened):
    box, mesh, table = (reopened.getObject(n) for n in ("Resizable", "Resizable001", "Resizable002"))
    volume = box.Shape.Volume
    box.Width, mesh.Depth, table.Width = 230.0, 90.0, 1900.0
    reopened.recompute()
    assert all(o.Status.startswith("OK") for o in (box, mesh, table)), [o.Status for o in (box, mesh, table)]
    assert box.Shape.BoundBox.XLength == pytest.approx(230.0, abs=1e-6) and box.Shape.Volume > volume
    assert mesh.Mesh.BoundBox.YLength == pytest.approx(90.0, abs=1e-4)
    boxes = [p.Shape.BoundBox for p in _resized_parts(reopened)]
    assert max(b.XMax for b in boxes) - min(b.XMin for b in boxes) == pytest.approx(1900.0, abs=1e-6)
