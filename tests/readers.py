"""The independent readers the tests hold our files against: trimesh's default load, FreeCAD's
Mesh and Part.read, lib3mf in strict mode, the Khronos glTF validator."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
import trimesh

from .freecad_scripts.support import require_freecad, require_program

ROOT = Path(__file__).resolve().parent.parent


def trimesh_verdict(path):
    """trimesh's default load (process=True: vertices merged), all geometry in one mesh."""
    loaded = trimesh.load(str(path))
    mesh = loaded.to_mesh() if isinstance(loaded, trimesh.Scene) else loaded
    return {"is_watertight": bool(mesh.is_watertight), "winding": bool(mesh.is_winding_consistent),
            "degenerate": int((~mesh.nondegenerate_faces()).sum()), "extents": mesh.extents}


def freecad_verdict(path):
    """FreeCAD's Mesh (0.20.2 reads STL, OBJ, PLY, OFF; not 3MF or GLB)."""
    require_freecad()
    import Mesh as FreeCADMesh

    mesh = FreeCADMesh.Mesh(str(path))
    return {"isSolid": bool(mesh.isSolid()), "hasNonManifolds": bool(mesh.hasNonManifolds()),
            "facets": int(mesh.CountFacets)}


def lib3mf_strict(path):
    """lib3mf, the 3MF Consortium's reader, in strict mode: raises what it refuses."""
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    reader = model.QueryReader("3mf")
    reader.SetStrictModeActive(True)
    reader.ReadFromFile(str(path))
    objects = []
    iterator = model.GetMeshObjects()
    while iterator.MoveNext():
        mesh = iterator.GetCurrentMeshObject()
        points = np.array([list(p.Coordinates) for p in mesh.GetVertices()])
        resource, index, has = mesh.GetObjectLevelProperty()
        color = None
        if has:
            c = model.GetBaseMaterialGroupByID(resource).GetDisplayColor(index)
            color = (c.Red, c.Green, c.Blue, c.Alpha)
        objects.append({"name": mesh.GetName(), "points": points, "color": color,
                        "triangles": mesh.GetTriangleCount(),
                        "manifold": bool(mesh.IsManifoldAndOriented())})
    return {"unit": model.GetUnit(), "MilliMeter": lib3mf.ModelUnit.MilliMeter,
            "warnings": reader.GetWarningCount(), "objects": objects}


def gltf_validator(paths):
    """The Khronos glTF validator (web/node_modules) on GLBs: the errors and warnings of each."""
    node = require_program("node")
    if not (ROOT / "web" / "node_modules" / "gltf-validator").is_dir():
        pytest.fail("gltf-validator is missing from web/node_modules (make setup installs it)")
    script = """
const validator = (await import('gltf-validator')).default;
const fs = await import('node:fs');
const out = {};
for (const path of JSON.parse(process.argv[1])) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(path)), { maxIssues: 20 });
  out[path] = { errors: report.issues.numErrors, warnings: report.issues.numWarnings,
                messages: report.issues.messages.filter((m) => m.severity <= 1).slice(0, 3),
                vertices: report.info ? report.info.totalVertexCount : 0,
                generator: report.info ? report.info.generator : null };
}
console.log(JSON.stringify(out));
"""
    run = subprocess.run([node, "--input-type=module", "-e", script, json.dumps([str(p) for p in paths])],
                         cwd=ROOT / "web", capture_output=True, encoding="utf-8", timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    return json.loads(run.stdout)
