"""The texture figures of issue 3: is the UV Jacobian of every triangle kept by a resize?

Per triangle, the UV Jacobian d(uv)/d(world) after the resize is compared with the one before,
along the resized surface (:func:`SARWorkbench.core.uv.jacobian_error`); a triangle keeps it
when the relative change is at most 1e-4. The figure is the kept share of the surface area.

* Box-mapped parametric furniture (cadquery builds from ``scripts.texture_example``, plus every
  family in ``pipeline`` that builds), width and depth resizes: target >= 99%.
* The textured models of the corpus, every axis that grows to 1.5x, triangles covering under 1%
  of the texture in both u and v left out (colour swatches in an atlas), and so are the islands
  that do not tile (atlas regions and placed prints, :mod:`SARWorkbench.core.islands`: their
  texture stretches on purpose; they are counted, and their UVs must stay in their own UV box):
  target >= 85% on average over the models that resize; every UV island continuous.
* Faces facing the axis (|n . axis| >= lambda) must never be distorted.

Three columns: ``gradient`` (ours, the default), ``paper`` (the paper's rule as written) and
``off`` (UVs kept as they are, what a resize without UV correction gives).

    python -m scripts.texture_figures [--corpus DIR] [--json out/evaluation/texture.json]

Markdown tables go to stdout, everything measured to the JSON file.
"""

import argparse
import csv
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
MODES = ("gradient", "paper", "off")
KEPT = 1e-4          # the relative tolerance on the Jacobian
SWATCH = 0.01        # triangles spanning less than this of the texture in u and in v
CORPUS_GROWTH = 1.5  # as the coverage figure of DESIGN.md
FURNITURE_FACTORS = (1.5, 0.8)  # grow and shrink (a shrink below the minimum is skipped)
UV_LAMBDA = 0.8


def default_corpus():
    return ROOT.parent / "shared" / "corpus" / "sh3d-cc0"


def measure(mesh, an, axis, factor, mask=None, kept=None):
    """Figures of one resize in every mode; ``kept`` (n,) bool are the vertices of islands
    that must keep their UVs (``uvs_moved`` counts those that moved).

    Returns
    -------
    dict or None
        None when the target is unreachable. Else per mode: ``kept`` (area share), ``strict``
        (the same with the full 2 x 3 Jacobian, faces that tilt included), ``continuous``,
        ``facing_kept`` (area share kept among faces with |n . axis| >= lambda).
    """
    from SARWorkbench.core import ResizeError, face_normals, resize
    from SARWorkbench.core.uv import jacobian_error, uv_islands

    size = [None] * 3
    size[axis] = an.axes[axis].extent * factor
    normals, areas = face_normals(mesh.vertices, mesh.faces)
    welded, _ = uv_islands(mesh)
    order = np.argsort(welded, kind="stable")
    same = welded[order][1:] == welded[order][:-1]
    facing = np.abs(normals[:, axis] if an.frame is None else (normals @ an.frame.T)[:, axis]) >= UV_LAMBDA
    out = {}
    for mode in MODES:
        try:
            result = resize(mesh, an, size, uv=mode)
        except ResizeError:
            return None
        error, valid = jacobian_error(mesh, result)
        strict, _ = jacobian_error(mesh, result, along_surface=False)
        use = valid if mask is None else valid & mask
        total = areas[use].sum()
        if total <= 0:
            return None
        uv = result.uvs[order]
        face_use = use & facing
        out[mode] = {
            "uvs_moved": 0 if kept is None else int(np.count_nonzero(np.any(result.uvs[kept] != mesh.uvs[kept], axis=1))),
            "kept": float(areas[use & (error <= KEPT)].sum() / total),
            "strict": float(areas[use & (strict <= KEPT)].sum() / total),
            "continuous": bool(np.all(uv[1:][same] == uv[:-1][same])),
            "facing_kept": float(areas[face_use & (error <= KEPT)].sum() / areas[face_use].sum())
            if face_use.any() else 1.0,
        }
    return out


def furniture_figures():
    """Box-mapped parametric furniture: width (x) and depth (y), grown and shrunk."""
    from SARWorkbench.core import analyze
    from SARWorkbench.core.uv import box_uvs

    from scripts.texture_example import FURNITURE, textured

    pieces = {name: (lambda name=name: textured(name)) for name in FURNITURE}
    skipped = {}
    try:  # the pipeline's families, built at their defaults
        from pipeline.build import build, tessellate
        from pipeline.families import FAMILIES

        for family in FAMILIES:
            pieces[f"pipeline:{family}"] = (
                lambda family=family: box_uvs(tessellate(build(family)), 400.0))
    except Exception as error:  # the pipeline is optional here; say why it is missing
        skipped["pipeline"] = f"{type(error).__name__}: {error}"
    rows = []
    for name, make in pieces.items():
        try:
            mesh = make()
        except Exception as error:
            skipped[name] = f"{type(error).__name__}: {error}"
            continue
        an = analyze(mesh)
        for axis, what in ((0, "width"), (1, "depth")):
            for factor in FURNITURE_FACTORS:
                figures = measure(mesh, an, axis, factor)
                if figures is None:
                    continue
                rows.append({"model": name, "resize": what, "axis": "xyz"[axis], "factor": factor,
                             "triangles": int(mesh.num_faces), **figures})
    return rows, skipped


def corpus_figures(corpus):
    """The textured corpus models: each axis grown to 1.5x."""
    from SARWorkbench import io
    from SARWorkbench.core import analyze
    from SARWorkbench.core.uv import kept_islands

    index = corpus / "index.csv"
    rows, models, skipped = [], [], {}
    for entry in csv.DictReader(index.open()):
        path = corpus / entry["model"]
        name = path.stem
        try:
            asset = io.load(path)
        except Exception as error:
            skipped[name] = f"cannot load: {error}"
            continue
        mesh = asset.mesh
        if mesh.uvs is None:
            skipped[name] = "no UVs"
            continue
        corners = mesh.uvs[mesh.faces]
        span = corners.max(axis=1) - corners.min(axis=1)
        patterned = (span >= SWATCH).any(axis=1)
        # the file's parts (one per material) as `sar` gives them: islands are judged per texture
        an = analyze(mesh, groups=asset.part_masks() if asset.num_parts > 1 else None)
        found, islands = kept_islands(mesh, an)
        fixed = found.fixed[islands]
        per_axis = []
        for axis in range(3):
            if not an.axes[axis].can_resize:
                continue
            figures = measure(mesh, an, axis, CORPUS_GROWTH, patterned & ~fixed[mesh.faces[:, 0]], fixed)
            if figures is None:
                continue
            row = {"model": name, "axis": "xyz"[axis], "triangles": int(mesh.num_faces),
                   "warnings": asset.warnings, "kept_islands": int(found.fixed.sum()),
                   "atlas_islands": int(found.atlas.sum()), "print_islands": int(found.print.sum()), **figures}
            rows.append(row)
            per_axis.append(row)
        if not per_axis:
            skipped[name] = (f"no axis grows to {CORPUS_GROWTH:g}x" if any(a.can_resize for a in an.axes)
                             else "nothing resizes") + " (or no patterned triangle)"
            continue
        models.append({
            "model": name, "axes": [r["axis"] for r in per_axis],
            **{mode: float(np.mean([r[mode]["kept"] for r in per_axis])) for mode in MODES},
            "continuous": all(r["gradient"]["continuous"] for r in per_axis),
            "kept_islands": int(found.fixed.sum()),
            "facing_kept": min(r["gradient"]["facing_kept"] for r in per_axis),
        })
    return rows, models, skipped


def pct(value):
    return f"{100 * value:.1f}%"


def markdown(furniture, corpus_models, corpus_rows):
    lines = ["### Box-mapped parametric furniture", "",
             "Area share of triangles whose UV Jacobian is kept (relative 1e-4).", "",
             "| model | resize | gradient (ours) | paper's rule | UVs kept (off) | islands continuous | facing faces kept |",
             "|---|---|---:|---:|---:|:---:|---:|"]
    for r in furniture:
        lines.append(f"| {r['model']} | {r['resize']} x{r['factor']:g} | {pct(r['gradient']['kept'])} | "
                     f"{pct(r['paper']['kept'])} | {pct(r['off']['kept'])} | "
                     f"{'yes' if r['gradient']['continuous'] else 'NO'} | {pct(r['gradient']['facing_kept'])} |")
    if furniture:
        lines.append(f"| **all** | min | **{pct(min(r['gradient']['kept'] for r in furniture))}** | "
                     f"{pct(min(r['paper']['kept'] for r in furniture))} | "
                     f"{pct(min(r['off']['kept'] for r in furniture))} | | |")
    if corpus_models:
        mean = {m: float(np.mean([x[m] for x in corpus_models])) for m in MODES}
        pairs = {m: float(np.mean([x[m]["kept"] for x in corpus_rows])) for m in MODES}
        lines += ["", "### Textured corpus models, each axis grown to 1.5x", "",
                  "Triangles covering under 1% of the texture in both u and v left out.", "",
                  "| figure | gradient (ours) | paper's rule | UVs kept (off) |", "|---|---:|---:|---:|",
                  f"| mean over {len(corpus_models)} models that resize | **{pct(mean['gradient'])}** | "
                  f"{pct(mean['paper'])} | {pct(mean['off'])} |",
                  f"| mean over {len(corpus_rows)} (model, axis) pairs | {pct(pairs['gradient'])} | "
                  f"{pct(pairs['paper'])} | {pct(pairs['off'])} |",
                  f"| worst model | {pct(min(x['gradient'] for x in corpus_models))} | "
                  f"{pct(min(x['paper'] for x in corpus_models))} | {pct(min(x['off'] for x in corpus_models))} |",
                  f"| models with every island continuous | "
                  f"{sum(x['continuous'] for x in corpus_models)}/{len(corpus_models)} | "
                  f"{sum(all(r['paper']['continuous'] for r in corpus_rows if r['model'] == x['model']) for x in corpus_models)}"
                  f"/{len(corpus_models)} | |",
                  f"| islands that do not tile (kept UVs), in all models | "
                  f"{sum(x['kept_islands'] for x in corpus_models)} "
                  f"(UVs moved: {sum(r['gradient']['uvs_moved'] for r in corpus_rows)}) | | |",
                  f"| faces facing the axis kept (worst pair) | "
                  f"{pct(min(r['gradient']['facing_kept'] for r in corpus_rows))} | "
                  f"{pct(min(r['paper']['facing_kept'] for r in corpus_rows))} | "
                  f"{pct(min(r['off']['facing_kept'] for r in corpus_rows))} |"]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", type=Path, default=default_corpus())
    parser.add_argument("--json", type=Path, default=ROOT / "out" / "evaluation" / "texture.json")
    parser.add_argument("--per-model", action="store_true", help="also print the per-model table")
    args = parser.parse_args(argv)
    started = time.time()
    furniture, furniture_skipped = furniture_figures()
    corpus_rows, corpus_models, corpus_skipped = [], [], {}
    if (args.corpus / "index.csv").exists():
        corpus_rows, corpus_models, corpus_skipped = corpus_figures(args.corpus)
    else:
        print(f"corpus not found at {args.corpus}: corpus figures left out", file=sys.stderr)
    print(markdown(furniture, corpus_models, corpus_rows))
    if args.per_model and corpus_models:
        print("\n| corpus model | axes | gradient | paper | off |\n|---|---|---:|---:|---:|")
        for m in sorted(corpus_models, key=lambda m: m["gradient"]):
            print(f"| {m['model']} | {''.join(m['axes'])} | {pct(m['gradient'])} | {pct(m['paper'])} | {pct(m['off'])} |")
    summary = {}
    if furniture:
        summary["furniture_min"] = {m: min(r[m]["kept"] for r in furniture) for m in MODES}
    if corpus_models:
        summary["corpus_model_mean"] = {m: float(np.mean([x[m] for x in corpus_models])) for m in MODES}
        summary["corpus_pair_mean"] = {m: float(np.mean([x[m]["kept"] for x in corpus_rows])) for m in MODES}
        summary["corpus_models"] = len(corpus_models)
        summary["corpus_all_continuous"] = all(x["continuous"] for x in corpus_models)
        summary["corpus_facing_min"] = min(r["gradient"]["facing_kept"] for r in corpus_rows)
    data = {"tolerance": KEPT, "swatch": SWATCH, "corpus_growth": CORPUS_GROWTH, "uv_lambda": UV_LAMBDA,
            "summary": summary, "furniture": furniture, "furniture_skipped": furniture_skipped,
            "corpus": corpus_rows, "corpus_models": corpus_models, "corpus_skipped": corpus_skipped,
            "seconds": round(time.time() - started, 1)}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(data, indent=1))
    print(f"\nwritten {args.json} ({data['seconds']} s)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
