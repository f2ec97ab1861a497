"""The FreeCAD Width edit: how long a recompute takes after Width changes, on a 100 000-facet
mesh and, exactly, on furniture solids built in FreeCAD (PartDesign bodies, Part objects in an
App::Part), and the first edit after reopening a document against a later one.

Run from the venv (FreeCAD is imported through :mod:`SARWorkbench.brep.freecad_env`); ``make bench``
calls :func:`run`. An edit is timed end to end as a user sees it in the property editor:
set Width, ``doc.recompute()``, the Resizable's Mesh or Shape replaced (App side; the GUI's
redraw comes on top and is not timed here). Baselines, in the same process: for a mesh the plain
numpy work any resize needs at least (``vertices * scale``); for a solid OCC's naive scaling of
the same shape (``transformGeometry`` with a scale along x, which turns every face into a
B-spline: what exactness costs over not caring).

``python -m scripts.bench_freecad --profile`` shows where an exact edit's time goes
(:func:`profile_exact_edits`); ``--gui`` times only the edits in the FreeCAD window
(:func:`gui_rows`: with the redraw, as a designer sees them).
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
#: The limit for one exact Width edit on furniture solids of up to 200 faces, and for the first
#: edit after reopening a document, as a multiple of a later one.
EXACT_EDIT_LIMIT_MS = 300.0
FIRST_EDIT_LIMIT_RATIO = 2.0
EXACT_EDITS = 12
REOPENINGS = 5
#: The issue's limits in the FreeCAD window, with the redraw: a Width edit on the linked-leg bench
#: (an App::Part) and on a side panel with 76 blind holes, and Make resizable on that panel;
#: medians over GUI_EDITS edits.
GUI_EDIT_LIMIT_MS = 300.0
GUI_MAKE_LIMIT_MS = 2000.0
GUI_EDITS = 11


def sofa_mesh(min_facets=TARGET_FACETS):
    """A sofa (filleted boxes and legs, one solid) as a FreeCAD mesh of at least min_facets,
    tessellated by FreeCAD and split 1-to-4 (mid-edge) until big enough, which keeps its shape."""
    import Mesh
    import MeshPart

    sys.path.insert(0, str(ROOT))
    from SARWorkbench.brep.meshkernel import dump, fast_temp_dir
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


def _table_in_app_part(doc):
    from tests.freecad_scripts import documents

    container = doc.addObject("App::Part", "Table")
    documents.part_table(doc, container=container)
    return container


def furniture():
    """(label, builder) of the furniture the exact edits are timed on."""
    sys.path.insert(0, str(ROOT))
    from tests.freecad_scripts import documents

    return [("PartDesign table", documents.partdesign_table),
            ("PartDesign chair", documents.partdesign_chair),
            ("PartDesign slatted bench", documents.partdesign_bench),
            ("five Part objects in an App::Part", _table_in_app_part)]


def timed_edits(doc, obj, widths):
    times = []
    for width in widths:
        start = time.perf_counter()
        obj.Width = float(width)
        doc.recompute()
        times.append(time.perf_counter() - start)
        if not obj.Status.startswith("OK"):
            raise RuntimeError(f"the benchmark's edit was refused: {obj.Status}")
    return times


def _spread(times):
    """[min, max] in ms."""
    return [min(times) * 1e3, max(times) * 1e3]


def exact_rows(edits=EXACT_EDITS, reopenings=REOPENINGS):
    """Exact Width edits on each piece of furniture (median of ``edits - 1`` after the first, with
    min-max), and the first edit after reopening the saved document ``reopenings`` times against
    the later edits after each reopening (medians with min-max). Opening the document makes the
    resize ready (the analysis and plans it keeps): its time is in the row's description."""
    import tempfile

    import FreeCAD

    import SARWorkbench.freecad as sar

    rows = []
    for label, build in furniture():
        doc = FreeCAD.newDocument("SARBenchExact")
        folder = tempfile.mkdtemp(prefix="sar-bench-")
        path = str(Path(folder) / "bench.FCStd")
        try:
            obj = sar.make_resizable(build(doc))
            extent = float(obj.Width.Value)
            faces = len(obj.Shape.Faces)
            widths = extent * np.linspace(1.05, 1.45, edits)
            first = timed_edits(doc, obj, widths[:1])[0]  # cuts the pieces
            later = timed_edits(doc, obj, widths[1:])
            shape = obj.Shape.copy()
            scale = FreeCAD.Matrix()
            scale.scale(1.25, 1.0, 1.0)
            naive = []
            for _ in range(5):
                start = time.perf_counter()
                shape.transformGeometry(scale)
                naive.append(time.perf_counter() - start)
            t_edit, t_naive = statistics.median(later), statistics.median(naive)
            rows.append({"name": f"FreeCAD exact Width edit: {label}", "value": t_edit * 1e3, "unit": "ms",
                         "spread": _spread(later), "baseline": "OCC naive scale",
                         "baseline_value": t_naive * 1e3, "baseline_spread": _spread(naive),
                         "ratio": t_edit / t_naive, "target_value": EXACT_EDIT_LIMIT_MS,
                         "mesh": f"{faces} faces, {len(obj.Shape.Solids)} solid(s)", "first": first * 1e3})
            obj.Width = extent
            doc.recompute()
            name = obj.Name
            doc.saveAs(path)
            reopened, again, opening = [], [], []
            for _ in range(reopenings):
                FreeCAD.closeDocument(doc.Name)
                start = time.perf_counter()
                doc = FreeCAD.openDocument(path)  # which also makes the resize ready
                opening.append(time.perf_counter() - start)
                obj = doc.getObject(name)
                reopened.append(timed_edits(doc, obj, widths[:1])[0])
                if not obj.Proxy._cache.restored:
                    raise RuntimeError(f"{label}: reopening analysed the parts again")
                again.extend(timed_edits(doc, obj, widths[1:4]))
            t_first, t_again = statistics.median(reopened), statistics.median(again)
            rows.append({"name": f"FreeCAD first edit after reopening: {label}", "value": t_first * 1e3,
                         "unit": "ms", "spread": _spread(reopened), "baseline": "a later edit",
                         "baseline_value": t_again * 1e3, "baseline_spread": _spread(again),
                         "ratio": t_first / t_again, "target_ratio": FIRST_EDIT_LIMIT_RATIO,
                         "mesh": f"{faces} faces, {reopenings} reopenings, opening the document "
                                 f"{statistics.median(opening) * 1e3:.0f} ms"})
        finally:
            FreeCAD.closeDocument(doc.Name)
            Path(path).unlink(missing_ok=True)
            Path(folder).rmdir()
    return rows


def gui_rows(edits=GUI_EDITS, timeout=900):
    """Width edits and Make resizable in a real FreeCAD window under Xvfb, with the redraw
    (tests/freecad_scripts/gui_bench.py, the checkout installed in a temporary HOME as a user
    installs it): rows as :func:`run` gives them; none when FreeCAD's GUI or Xvfb is missing."""
    import json
    import shutil
    import tempfile

    sys.path.insert(0, str(ROOT))
    from tests.freecad_scripts import support

    if not (shutil.which("freecad") and shutil.which("xvfb-run")):
        print("(skipped the FreeCAD window: freecad or xvfb-run is not installed)", file=sys.stderr)
        return []
    folder = Path(tempfile.mkdtemp(prefix="sar-bench-gui-"))
    try:
        home = support.install_workbench(folder / "home")
        result = folder / "result.json"
        run = support.run_freecad([str(support.SCRIPTS / "gui_bench.py")], home, timeout=timeout, gui=True,
                                  env={"SAR_OUT": str(folder), "SAR_RESULT": str(result), "SAR_EDITS": str(edits)})
        if not result.exists():
            raise RuntimeError(f"the FreeCAD window wrote no result: {run.stderr[-2000:]}")
        data = json.loads(result.read_text(encoding="utf-8"))
        if not data.get("ok"):
            raise RuntimeError(f"the FreeCAD window failed: {data.get('error')}")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    bench, panel = data["linked_bench"], data["hole_panel"]
    rows = []
    for label, timed, what in (("linked-leg bench in an App::Part", bench,
                                f"{bench['parts']} parts (a leg and 3 App::Links, a rail and its Part Mirror, a seat)"),
                               ("side panel with 76 blind holes", panel, f"PartDesign body, {panel['faces']} faces")):
        rows.append({"name": f"FreeCAD window Width edit with the redraw: {label}",
                     "value": timed["median_s"] * 1e3, "unit": "ms", "spread": _spread(timed["times_s"]),
                     "target_value": GUI_EDIT_LIMIT_MS, "mesh": f"{what}, median of {len(timed['times_s'])} edits"})
        if "shown_s" in timed:  # what FreeCAD itself takes to show that shape: the floor
            shown = statistics.median(timed["shown_s"])
            rows[-1].update({"baseline": "FreeCAD showing the result's shape", "baseline_value": shown * 1e3,
                             "baseline_spread": _spread(timed["shown_s"]), "ratio": timed["median_s"] / shown})
    rows.append({"name": "FreeCAD window Make resizable: side panel with 76 blind holes",
                 "value": panel["make_s"] * 1e3, "unit": "ms", "target_value": GUI_MAKE_LIMIT_MS,
                 "mesh": f"PartDesign body, {panel['faces']} faces, one run"})
    return rows


def run(edits=25):
    """Time Width edits; returns the benchmark rows make bench prints."""
    from SARWorkbench.brep.freecad_env import import_freecad

    FreeCAD = import_freecad()
    import SARWorkbench.freecad as sar
    from SARWorkbench.brep.meshkernel import dump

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
             "spread": _spread(times)},
            {"name": "FreeCAD make resizable (mesh analysis)", "value": t_make * 1e3, "unit": "ms",
             "mesh": label},
        ] + exact_rows() + gui_rows()
    finally:
        if doc.Name in FreeCAD.listDocuments():
            FreeCAD.closeDocument(doc.Name)


def profile_exact_edits(label="PartDesign slatted bench", edits=8, top=25):
    """Where an exact Width edit's time goes: cProfile over ``edits`` edits of one piece of
    furniture (after the first, which makes the plans), the calls sorted by their own time.
    OCC's work shows as FreeCAD's methods: on the source's own faces (brep/stretch.py) mostly
    ``fix`` (the crossed cylinders' curves on their surface), ``replaceShape`` and ``isValid``
    of the rebuilt cylinder faces; where a solid takes the cut-and-glue way, ``sewShape`` and
    ``UnifySameDomain.build``."""
    import cProfile
    import io
    import pstats

    from SARWorkbench.brep.freecad_env import import_freecad

    FreeCAD = import_freecad()
    import SARWorkbench.freecad as sar

    build = dict(furniture())[label]
    doc = FreeCAD.newDocument("SARBenchProfile")
    try:
        obj = sar.make_resizable(build(doc))
        widths = float(obj.Width.Value) * np.linspace(1.05, 1.45, edits + 1)
        timed_edits(doc, obj, widths[:1])
        profiler = cProfile.Profile()
        profiler.enable()
        times = timed_edits(doc, obj, widths[1:])
        profiler.disable()
    finally:
        FreeCAD.closeDocument(doc.Name)
    text = io.StringIO()
    pstats.Stats(profiler, stream=text).sort_stats("tottime").print_stats(top)
    return (f"{label}: {edits} edits, median {statistics.median(times) * 1e3:.0f} ms under the profiler "
            f"({min(times) * 1e3:.0f}-{max(times) * 1e3:.0f})\n{text.getvalue()}")


if __name__ == "__main__":
    if "--profile" in sys.argv:
        print(profile_exact_edits())
        sys.exit(0)
    for row in (gui_rows() if "--gui" in sys.argv else run()):
        value = f"{row['value']:.1f} {row['unit']}"
        if row.get("spread"):
            value += " ({:.1f}-{:.1f})".format(*row["spread"])
        extra = ""
        if row.get("ratio") is not None:
            extra = f", {row['ratio']:.2f}x {row['baseline']} {row['baseline_value']:.1f} ms"
            if row.get("baseline_spread"):
                extra += " ({:.1f}-{:.1f})".format(*row["baseline_spread"])
        print(f"{row['name']}: {value}{extra}  [{row['mesh']}]")
