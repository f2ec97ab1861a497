"""The workbench as FreeCAD itself loads it: the checkout symlinked into a temporary HOME's Mod
folder, FreeCAD's own Python (Debian's, numpy 1.24), ``freecadcmd script.py``."""

import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from SARWorkbench.ops.cutlist import read_cutlist
from tests.freecad_scripts import support

pytestmark = pytest.mark.freecad
AREA = 60.0 * 40.0 - (4.0 - math.pi) * 25.0


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    home = support.install_workbench(tmp_path_factory.mktemp("home"))
    result = home / "result.json"
    run = support.run_freecad([str(support.SCRIPTS / "installed_workbench.py")], home, timeout=300,
                              env={"SAR_RESULT": str(result)})
    assert result.exists(), f"freecadcmd wrote no result: {run.stdout[-2000:]} {run.stderr[-2000:]}"
    data = json.loads(result.read_text(encoding="utf-8"))
    data["output"] = run.stdout + run.stderr
    return data, home


def test_freecad_loads_the_installed_workbench(installed):
    data, home = installed
    assert data["ok"], data.get("error")
    assert data["mod_paths"], "FreeCAD did not put the Mod folder on sys.path"
    assert data["package"].startswith(str(support.ROOT))
    assert data["numpy"].startswith("1."), "FreeCAD's own Python is Debian's, with numpy 1.24"


def test_resizables_work_in_freecads_own_python(installed):
    data, _ = installed
    solid, mesh = data["solid"], data["mesh"]
    assert solid["type"] == "Part::FeaturePython" and mesh["type"] == "Mesh::FeaturePython"
    assert solid["extents"] == pytest.approx([180.0, 60.0, 40.0], abs=1e-9)
    assert solid["volume"] == pytest.approx(solid["source_volume"] + 80.0 * AREA, rel=1e-9)
    assert mesh["height"] == pytest.approx(90.0, abs=1e-4) and mesh["watertight"]
    # a refused size is no error of the document: one line in the Report view, the last good
    # result kept, the Status says why; no traceback and no "Recompute failed"
    refused = data["refused"]
    assert "Invalid" not in refused["state"] and refused["status"].startswith("Refused")
    assert "MinHeight" in refused["status"]
    assert "Traceback" not in data["output"] and "Recompute failed" not in data["output"]
    warnings = [line for line in data["output"].splitlines() if "must stay above" in line]
    assert len(warnings) == 1 and warnings[0].startswith(refused["label"]), warnings
    assert data["refused"]["height_kept"] == pytest.approx(90.0, abs=1e-4)
    assert "Invalid" not in data["recovered"]["state"]
    assert data["recovered"]["height"] == pytest.approx(70.0, abs=1e-4)
    # no manifold3d in FreeCAD's Python: the export falls back to FreeCAD's own mesh check
    assert data["export"]["checker"] == "FreeCAD mesh check" and data["export"]["is_watertight"]


def test_the_cut_list_is_written_in_freecads_own_python(installed):
    """Export for manufacturing in freecadcmd (Debian's Python and numpy 1.24): the cabinet's
    part files and its cut list, the boards across the width 200 mm longer."""
    data, _ = installed
    made = data["cutlist"]
    assert made["status"].startswith("OK") and "cabinet-cutlist.csv" in made["files"]
    assert len([f for f in made["files"] if f.endswith(".step")]) == 11
    rows = {row["name"]: row for row in read_cutlist(made["text"])}
    assert [rows[n]["quantity"] for n in ("Side", "Bottom / Top", "Shelf", "Back", "Foot")] == [2, 2, 2, 1, 4]
    assert rows["Back"]["dimensions_mm"] == pytest.approx((1000.0, 900.0, 6.0), abs=0.01)
    assert rows["Shelf"]["dimensions_mm"] == pytest.approx((964.0, 374.0, 18.0), abs=0.01)
    assert rows["Side"]["dimensions_mm"] == pytest.approx((900.0, 394.0, 18.0), abs=0.01)


def test_reopened_document_recomputes(installed):
    data, _ = installed
    again = data["reopened"]
    assert again["proxy"] == "Resizable"
    assert again["width"] == pytest.approx(240.0, abs=1e-9)
    assert again["volume"] == pytest.approx(data["solid"]["source_volume"] + 140.0 * AREA, rel=1e-9)
    assert again["height"] == pytest.approx(100.0, abs=1e-4)
    assert all("Invalid" not in state for state in again["states"])


def test_package_xml_names_the_workbench():
    root = ET.parse(support.ROOT / "package.xml").getroot()
    ns = {"p": "https://wiki.freecad.org/Package_Metadata"}
    assert root.find("p:name", ns).text == "SARWorkbench"
    workbench = root.find("p:content/p:workbench", ns)
    assert workbench.find("p:classname", ns).text == "SARWorkbench"
    assert workbench.find("p:freecadmin", ns).text.startswith("0.20")
    icon = workbench.find("p:icon", ns).text
    assert (support.ROOT / icon).exists()
    # the Addon Manager installs from the repository URL and branch; the license names its file
    repository = root.find("p:url[@type='repository']", ns)
    assert repository is not None and repository.get("branch") == "main"
    assert repository.text.startswith("https://") and repository.text.rstrip("/").endswith("SARWorkbench")
    # no public repository is known: the address is a placeholder that cannot resolve, and the
    # file says so, rather than an invented one that might belong to someone else
    assert ".invalid/" in repository.text and "No public repository" in (support.ROOT / "package.xml").read_text("utf-8")
    assert root.find("p:url[@type='bugtracker']", ns) is None
    license_ = root.find("p:license", ns)
    assert license_.text == "LGPL-2.1-or-later" and license_.get("file") == "LICENSE"
    text = (support.ROOT / license_.get("file")).read_text(encoding="utf-8")
    assert "GNU LESSER GENERAL PUBLIC LICENSE" in text and "Version 2.1" in text
    debian = Path("/usr/share/common-licenses/LGPL-2.1")  # the FSF's text, as Debian ships it
    if debian.exists():
        assert text == debian.read_text(encoding="utf-8")
    assert 'license = "LGPL-2.1-or-later"' in (support.ROOT / "pyproject.toml").read_text(encoding="utf-8")


def test_freecads_test_framework_runs_the_workbench_tests(tmp_path):
    """`freecadcmd -t SARWorkbench`, as FreeCAD users run a workbench's tests; Init.py registers
    them with FreeCAD's test framework too."""
    home = support.install_workbench(tmp_path / "home")
    run = support.run_freecad(["-t", "SARWorkbench"], home, timeout=300)
    output = run.stdout + run.stderr
    assert run.returncode == 0, output[-3000:]
    assert re.search(r"^Ran 4 tests", output, re.M) and re.search(r"^OK\s*$", output, re.M), output[-3000:]
    assert "FAILED" not in output and "Error" not in output
    init = (support.ROOT / "Init.py").read_text(encoding="utf-8")
    assert 'FreeCAD.__unit_test__ += ["SARWorkbench"]' in init
