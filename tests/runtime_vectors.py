"""Shared test vectors for the run time: Python's engine writes them, Node's test runner checks
``web/sar-runtime.js`` against them (``web/test/vectors.test.mjs``).

For each model: ``NAME.glb`` (written by :func:`SARWorkbench.io.runtime.export_runtime`),
``NAME.json`` (the cases) and ``NAME.bin`` (float64 expected arrays the cases point into). A case
is a size, an anchor and, for models whose recipe carries named dimensions, sometimes ``dims``
(new lengths by name); it either expects an error naming a minimum (or maximum), or, per
primitive, the positions and glTF-convention UVs that ``SARWorkbench.core.resize`` gives.

``python -m tests.runtime_vectors OUT`` writes them into a folder by hand.
"""

import json
import sys
from pathlib import Path

import numpy as np

from SARWorkbench import io
from SARWorkbench.core import ResizeError, analyze, resize
from SARWorkbench.io.glb import read_glb
from SARWorkbench.io.runtime import export_runtime

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests" / "data" / "corpus"
CORPUS_MODELS = ("bedsideTable2", "chair2", "couch2", "table", "upperShelves", "wardrobeWithSlidingDoors")


def synthetic_models(folder):
    """Parametric models written as files: (name, path, up, analysis options)."""
    import trimesh
    from PIL import Image

    from . import shapes

    folder = Path(folder)
    models = []

    # a filleted box with a checker texture, UVs projected on the faces' dominant plane
    box = shapes.rounded_box(800.0, 400.0, 600.0, 30.0, 0.5)
    mesh = trimesh.Trimesh(box.vertices, box.faces, process=False)
    normals = mesh.vertex_normals
    v = np.asarray(box.vertices)
    dominant = np.argmax(np.abs(normals), axis=1)
    uv = np.where((dominant == 0)[:, None], v[:, [1, 2]], np.where((dominant == 1)[:, None], v[:, [0, 2]], v[:, [0, 1]]))
    uv = uv / 250.0 + 0.5
    checker = (np.indices((64, 64)).sum(axis=0) // 8 % 2 * 155 + 100).astype(np.uint8)
    image = Image.fromarray(np.dstack([checker, checker, np.full_like(checker, 200)]))
    material = trimesh.visual.material.SimpleMaterial(image=image)
    mesh.visual = trimesh.visual.TextureVisuals(uv=uv, material=material)
    path = folder / "src" / "fillet_box.glb"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(trimesh.Scene({"fillet_box": mesh}).export(file_type="glb"))
    models.append(("fillet_box", path, "z", {}))

    # a bench: filleted seat on square legs, fused
    bench = shapes.bench()
    path = folder / "src" / "bench.stl"
    path.write_bytes(trimesh.Trimesh(bench.vertices, bench.faces, process=False).export(file_type="stl"))
    models.append(("bench", path, "z", {}))

    # the box turned 4 degrees in its file, analysed in its natural frame
    turned = shapes.rotated(shapes.rounded_box(800.0, 400.0, 600.0, 30.0, 0.5), 4.0)
    path = folder / "src" / "turned_box.stl"
    path.write_bytes(trimesh.Trimesh(turned.vertices, turned.faces, process=False).export(file_type="stl"))
    models.append(("turned_box", path, "z", {"frame": "natural"}))

    # a box with a separate knob, with the paper's rule (every slab stretches)
    knob = shapes.box_with_knob()
    path = folder / "src" / "box_knob.obj"
    path.write_text(trimesh.Trimesh(knob.vertices, knob.faces, process=False).export(file_type="obj"))
    models.append(("box_knob", path, "z", {"short_run": 0.0}))
    return models


def corpus_models():
    models = [(name, CORPUS / name / f"{name}.obj", "y", {}) for name in CORPUS_MODELS]
    # the paper's texture rule too, on a textured model
    models.append(("couch2_paper_uv", CORPUS / "couch2" / "couch2.obj", "y", {}, "paper"))
    return models


def cases_for(an):
    """Sizes and anchors to test: growing and shrinking each axis, all at once, refusals."""
    extents = an.extents
    cases = []
    for i, axis in enumerate(an.axes):
        if not axis.can_resize:
            size = [None] * 3
            size[i] = extents[i] * 1.2
            cases.append((size, "min"))
            continue
        for factor, anchor in ((1.5, "min"), (2.25, "center")):
            size = [None] * 3
            size[i] = extents[i] * factor
            if size[i] < axis.max_extent:
                cases.append((size, anchor))
        size = [None] * 3
        size[i] = 0.5 * (axis.min_extent + axis.extent)
        cases.append((size, "max"))
        if axis.deep_from is not None:  # a shrink in its first stage, and one into the second
            for target in (axis.extent + 0.5 * axis.deep_from,
                           0.5 * (axis.min_extent + axis.extent + axis.deep_from)):
                size = [None] * 3
                size[i] = target
                cases.append((size, "center"))
        for value in (axis.min_extent, 0.9 * axis.min_extent):  # refused: at and below the minimum
            if value > 0:
                size = [None] * 3
                size[i] = value
                cases.append((size, "min"))
        if np.isfinite(axis.max_extent):
            size = [None] * 3
            size[i] = axis.max_extent
            cases.append((size, "min"))
    together = [a.extent * 1.3 if a.can_resize and a.extent * 1.3 < a.max_extent else None for a in an.axes]
    if any(v is not None for v in together):
        cases.append((together, ["min", "center", "max"]))
    cases.append(([None, None, None], "min"))
    return cases


def dimension_cases(an, recipe):
    """Named dimensions to test (those the recipe carries): each grown and shrunk alone, one
    with a size on its axis, one refused below its minimum."""
    cases = []
    for entry in recipe.get("dimensions", []):
        name, length, low = entry["name"], entry["length"], entry["min_length"]
        high = entry.get("max_length", np.inf)
        i = "xyz".index(entry["axis"])
        for value in (length * 1.25, 0.5 * (low + length)):
            if low < value < high:
                cases.append(([None, None, None], "min", {name: value}))
        size = [None, None, None]
        size[i] = an.extents[i] * 1.2
        cases.append((size, "center", {name: min(length * 1.1, 0.5 * (length + high))}))
        cases.append(([None, None, None], "min", {name: 0.9 * low if low > 0 else -1.0}))
    return [c for c in cases if all(v > 0 for v in c[2].values())]


def write_model(folder, name, path, up, options, uv="gradient"):
    """Export one model and write its cases; returns a summary dict."""
    folder = Path(folder)
    asset = io.load(path)
    an = analyze(asset.mesh, groups=asset.part_masks(), **options)
    data, layout = export_runtime(asset, an, up=up, uv=uv)
    (folder / f"{name}.glb").write_bytes(data)
    blob = []
    offset = 0

    def put(array):
        nonlocal offset
        array = np.ascontiguousarray(array, dtype="<f8").ravel()
        blob.append(array.tobytes())
        start, offset = offset, offset + len(array)
        return [start, len(array)]

    cases = []
    recipe = read_glb(data)[0]["scenes"][0]["extras"]["sar"]
    for size, anchor, dims in [(*c, None) for c in cases_for(an)] + dimension_cases(an, recipe):
        case = {"size": [None if v is None else float(v) for v in size], "anchor": anchor}
        if dims:
            case["dims"] = {k: float(v) for k, v in dims.items()}
        try:
            out = resize(asset.mesh, an, size, anchor=anchor, uv=uv, dims=dims)
        except ResizeError as error:
            if not error.unreachable:
                raise
            case["error"] = {"axis": error.axis, "minimum": error.minimum, "maximum": error.maximum,
                             "message": str(error)}
            cases.append(case)
            continue
        primitives = []
        for entry in layout:
            rows = entry["vertices"]
            item = {"mesh": entry["mesh"], "primitive": entry["primitive"], "name": entry["name"],
                    "positions": put(out.vertices[rows])}
            if entry["textured"] and out.uvs is not None:
                uvs = np.array(out.uvs[rows])
                uvs[:, 1] = 1.0 - uvs[:, 1]  # glTF's v runs down the image
                item["uvs"] = put(uvs)
            primitives.append(item)
        case["extents"] = out.extents.tolist()
        case["primitives"] = primitives
        cases.append(case)
    (folder / f"{name}.bin").write_bytes(b"".join(blob))
    uv_max = float(np.abs(asset.mesh.uvs).max()) if asset.mesh.uvs is not None else 0.0
    summary = {"name": name, "glb": f"{name}.glb", "bin": f"{name}.bin", "up": up,
               "options": options, "uv": uv, "extents": an.extents.tolist(), "uv_max_abs": uv_max,
               "num_vertices": asset.mesh.num_vertices, "num_parts": len(layout),
               "textured": any(e["textured"] for e in layout) and asset.mesh.uvs is not None,
               "rigid": any(a.rigid_vertices is not None and len(a.rigid_vertices) for a in an.axes),
               "frame": an.frame is not None, "dimensions": sum("dims" in c for c in cases), "cases": cases}
    (folder / f"{name}.json").write_text(json.dumps(summary, indent=1, allow_nan=False))
    return summary


def write_vectors(folder, models=None):
    """Write every model's vectors into folder plus an index.json; returns the index."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    models = models if models is not None else synthetic_models(folder) + corpus_models()
    index = [write_model(folder, *model) for model in models]
    (folder / "index.json").write_text(json.dumps([m["name"] for m in index]))
    return index


if __name__ == "__main__":
    for model in write_vectors(sys.argv[1] if len(sys.argv) > 1 else "out/runtime-vectors"):
        print(model["name"], len(model["cases"]), "cases")
