"""The FreeCAD Width edit: how long a recompute takes after Width changes on a 100 000-facet mesh.

Run from the venv (FreeCAD is imported through :mod:`SARWorkbench.freecad_env`); ``make bench``
calls :func:`run`. The edit is timed end to end as a user sees it in the property editor:
set Width, ``doc.recompute()``, the Resizable's Mesh replaced (App side; the GUI's redraw of the
mesh comes on top and is not timed here). The baseline is the plain numpy work any resize needs
at least, ``vertices * scale`` on the same vertices.
"""

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from scripts.bench import best_time

ROOT = Path(__file__).resolve().parent.parent
#: The issue's limit for one Width edit on a 100 000-facet mesh.
WIDTH_EDIT_LIMIT_MS = 150.0
TARGET_FACETS = 100_000


def sofa_mesh(min_facets=TARGET_FACETS):
    """A sofa (filleted boxes and legs, one solid) as a FreeCAD mesh of at least min_facets,
    tessellated by FreeCAD and split 1-to-4 (mid-edge) until big enough, which keeps its shape."""
    import Mesh
    import MeshPart

    sys.path.insert(0, str(ROOT))
    from SARWorkbench.freecad.meshkernel import dump, fast_temp_dir
    from tests.freecad_scripts.furniture import sofa

    base = MeshPart.meshFromShape(Shape=sofa(), LinearDeflection=0.1,
                                  AngularDeflection=math.radians(4.0), Relative=False)
    template = dump(base)
    points, faces = template.points(), template.faces()
    while len(faces) < min_facets:
        points, faces = split_in_four(points, faces)
    path = Path(fast_temp_dir()) / "sar-bench-sofa.ply"
    write_ply(path, points, faces)
    try:
        return Mesh.Mesh(str(path))
    finally:
        path.unlink()


def split_in_four(points, faces):
    """Each triangle into four through its edge midpoints (shared midpoints, watertight kept)."""
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    middles = len(points) + inverse.reshape(3, -1).T  # (m, 3): midpoint of edges 01, 12, 20
    points = np.vstack([points, 0.5 * (points[unique[:, 0]] + points[unique[:, 1]])])
    a, b, c = faces.T
    ab, bc, ca = middles.T
    faces = np.concatenate([np.column_stack(t) for t in
                            ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return points, faces


def write_ply(path, points, faces):
    """Binary PLY, which FreeCAD reads without merging points."""
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(points)}\nproperty float x\nproperty float y\nproperty float z\n"
              f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
    records = np.empty(len(faces), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    records["n"] = 3
    records["i"] = faces
    with open(path, "wb") as stream:
        stream.write(header.encode())
        stream.write(np.asarray(points, "<f4").tobytes())
        stream.write(records.tobytes())


def run(edits=25):
    """Time Width edits; returns the benchmark rows make bench prints."""
    from SARWorkbench.freecad_env import import_freecad

    FreeCAD = import_freecad()
    import SARWorkbench.freecad as sar
    from SARWorkbench.freecad.meshkernel import dump

    mesh_object = sofa_mesh()
    doc = FreeCAD.newDocument("SARBench")
    try:
        source = doc.addObject("Mesh::Feature", "Sofa")
        source.Mesh = mesh_object
        doc.recompute()
        start = time.perf_counter()
        obj = sar.make_resizable(source)
        t_make = time.perf_counter() - start
        label = f"{mesh_object.CountFacets:,} facets, {mesh_object.CountPoints:,} points"
        widths = np.linspace(1900.0, 3000.0, edits)
        times = []
        for width in widths:
            start = time.perf_counter()
            obj.Width = float(width)
            doc.recompute()
            times.append(time.perf_counter() - start)
            if "Invalid" in obj.State:
                raise RuntimeError(f"the benchmark's edit was refused: {obj.Status}")
        vertices = dump(source.Mesh).points()
        scale = np.array([1.25, 1.0, 1.0])
        t_scale = best_time(lambda: vertices * scale)
        t_edit = statistics.median(times)
        return [
            {"name": "FreeCAD Width edit (mesh, App recompute)", "value": t_edit * 1e3, "unit": "ms",
             "baseline": "vertices * scale", "baseline_value": t_scale * 1e3,
             "ratio": t_edit / t_scale, "target_value": WIDTH_EDIT_LIMIT_MS, "mesh": label,
             "worst": max(times) * 1e3},
            {"name": "FreeCAD make resizable (mesh analysis)", "value": t_make * 1e3, "unit": "ms",
             "mesh": label},
        ]
    finally:
        FreeCAD.closeDocument(doc.Name)


if __name__ == "__main__":
    for row in run():
        extra = f" (worst {row['worst']:.1f} ms, {row['ratio']:.0f}x {row['baseline']})" if "worst" in row else ""
        print(f"{row['name']}: {row['value']:.1f} {row['unit']}{extra}  [{row['mesh']}]")
