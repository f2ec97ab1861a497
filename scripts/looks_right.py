"""Does a resize look right? The flags of :mod:`scripts.resize_flags` on the furniture people
resize, measured on the real corpus: width x1.3 and x0.8 of every table, desk, sofa, bed,
cabinet, shelf and bench, ours against naive scaling and a baseline's rows.

    python -m scripts.looks_right [--corpus DIR] [--jobs N] [--sheet PNG] [--json OUT]
"""

import argparse
import csv
import json
import multiprocessing
import re
import sys
import time
from pathlib import Path

import numpy as np

from scripts.resize_flags import FLAGS, flags_for, is_mirror_symmetric, part_labels, structure_of

ROOT = Path(__file__).resolve().parent.parent

#: The kinds of furniture people resize, from the catalogue name (first match wins).
KINDS = (("sofa", r"\b(sofa|couch)\b"), ("bench", r"\bbench\b"), ("desk", r"\bdesk\b"),
         ("table", r"\btables?\b"), ("bed", r"\bbed\b"),
         ("cabinet", r"\b(cabinet|cupboard|wardrobe|shelves|bookcase)\b"))

#: The growths tried, along the width (x of the catalogue frame).
SCALES = (1.3, 0.8)


def kind_of(name):
    """The resizable kind of a catalogue name ("sofa", "bed", ...), or None."""
    text = name.lower()
    return next((kind for kind, pattern in KINDS if re.search(pattern, text)), None)


def corpus_models(corpus):
    """(path, name, kind) of the resizable models in the corpus' index.csv."""
    out = []
    for row in csv.DictReader(open(Path(corpus) / "index.csv", newline="")):
        kind = kind_of(row["name"])
        if kind:
            out.append((Path(corpus) / row["model"], row["name"], kind))
    return out


def catalogue_rotations(corpus):
    """model path (as index.csv writes it) -> (3, 3) rotation from the file into the catalogue's
    frame (Sweet Home 3D's ``modelRotation``); models without one are absent."""
    props = Path(corpus) / "PluginFurnitureCatalog.properties"
    if not props.exists():
        return {}
    models, rotations = {}, {}
    for line in props.read_text(errors="replace").splitlines():
        match = re.match(r"^(model|modelRotation)#(\d+)=(.*)$", line.strip())
        if match:
            (models if match.group(1) == "model" else rotations)[match.group(2)] = match.group(3)
    out = {}
    for key, text in rotations.items():
        if key in models:
            out[models[key].lstrip("/")] = np.array(text.split(), dtype=np.float64).reshape(3, 3)
    return out


# ---------------------------------------------------------------------------------------------
# the measures


def load_catalogue_frame(path, rotation=None):
    """The model's mesh in its catalogue frame (x width, y height, z depth) and the asset."""
    from SARWorkbench import io

    asset = io.load(path)
    mesh = asset.mesh
    if rotation is not None:
        mesh = mesh.replace(vertices=mesh.vertices @ np.asarray(rotation).T)
    return asset, mesh


def naive(mesh, axis, target):
    lo, hi = mesh.bounds
    scale = np.ones(3)
    scale[axis] = target / (hi - lo)[axis]
    return mesh.replace(vertices=lo + (mesh.vertices - lo) * scale)


def evaluate(job):
    """Rows for one model: per scale, the flags of ours and of naive scaling."""
    path, name, kind, rotation, options = job
    from SARWorkbench.core import ResizeError, analyze, resize

    started = time.perf_counter()
    try:
        asset, mesh = load_catalogue_frame(path, rotation)
    except Exception as error:  # a load failure is a finding, not a crash of the survey
        return [{"model": str(path), "name": name, "kind": kind, "error": f"{type(error).__name__}: {error}"}]
    axis = 0
    labels, count = part_labels(mesh)
    symmetric = is_mirror_symmetric(mesh, axis)
    an = analyze(mesh, groups=asset.part_masks(), up="y", **options)  # the file's objects are parts, as in `sar`
    structure = structure_of(mesh, an)
    extent = an.axes[axis].extent
    rows = []
    for scale in SCALES:
        target = extent * scale
        size = [None] * 3
        size[axis] = target
        row = {"model": str(path), "name": name, "kind": kind, "scale": scale, "symmetric": symmetric,
               "strategy": an.axes[axis].strategy, "num_parts": count,
               "num_accessories": structure["num_accessories"],
               "num_kept_uv_vertices": 0 if structure["kept_uv"] is None else int(structure["kept_uv"][0].sum())}
        try:
            out = resize(mesh, an, size)
        except ResizeError as error:
            row.update(flags=["refused"], reason=str(error))
        else:
            row["flags"], row["figures"] = flags_for(mesh, out, axis, target, labels, count, symmetric, structure)
        row["naive_flags"], _ = flags_for(mesh, naive(mesh, axis, target), axis, target, labels, count,
                                          symmetric, structure)
        rows.append(row)
    for row in rows:
        row["seconds"] = time.perf_counter() - started
    return rows


def survey(corpus, jobs=2, options=None, progress=None):
    """Evaluate every resizable model of the corpus at each scale."""
    rotations = catalogue_rotations(corpus)
    models = corpus_models(corpus)
    work = [(path, name, kind, rotations.get(str(path.relative_to(corpus))), options or {})
            for path, name, kind in models]
    rows = []
    with multiprocessing.get_context("spawn").Pool(jobs) as pool:
        for k, result in enumerate(pool.imap_unordered(evaluate, work)):
            rows.extend(result)
            if progress:
                progress(k + 1, len(work))
    rows.sort(key=lambda r: (r["kind"], r["model"], -r.get("scale", 0)))
    return rows


def summarise(rows):
    """Looks-right shares per scale, overall and for sofas and beds, and counts per flag."""
    good = [r for r in rows if "error" not in r]
    out = {"models": len({r["model"] for r in rows}), "errors": [r for r in rows if "error" in r],
           "scales": {}}
    for scale in SCALES:
        at = [r for r in good if r["scale"] == scale]
        soft = [r for r in at if r["kind"] in ("sofa", "bed")]
        out["scales"][str(scale)] = {
            "resizes": len(at),
            "looks_right": float(np.mean([not r["flags"] for r in at])) if at else 0.0,
            "sofas_and_beds": float(np.mean([not r["flags"] for r in soft])) if soft else 0.0,
            "naive_looks_right": float(np.mean([not r["naive_flags"] for r in at])) if at else 0.0,
            "flags": {f: sum(f in r["flags"] for r in at) for f in FLAGS},
        }
    return out


def compare(rows, baseline_rows):
    """Resizes that looked right under the baseline and are flagged now: (model, scale, flags)."""
    before = {(Path(r["model"]).name, r["scale"]): r["flags"] for r in baseline_rows if "flags" in r}
    worse = []
    for row in rows:
        key = (Path(row["model"]).name, row.get("scale"))
        if key in before and not before[key] and row.get("flags"):
            worse.append({"model": key[0], "scale": key[1], "flags": row["flags"]})
    return worse


def markdown(summary, worse=None, baseline=None):
    lines = ["| width | resizes | looks right | sofas and beds | naive scaling | flags (count) |",
             "|---|---:|---:|---:|---:|---|"]
    for scale, s in summary["scales"].items():
        counts = ", ".join(f"{f} {n}" for f, n in s["flags"].items() if n) or "none"
        lines.append(f"| x{scale} | {s['resizes']} | {s['looks_right']:.1%} | {s['sofas_and_beds']:.1%} | "
                     f"{s['naive_looks_right']:.1%} | {counts} |")
    if baseline is not None:
        lines.append("")
        lines.append("Previous engine (" + baseline.get("engine", "baseline") + "): " + ", ".join(
            f"x{scale} {s['looks_right']:.1%} (sofas and beds {s['sofas_and_beds']:.1%})"
            for scale, s in baseline["summary"]["scales"].items()) + ".")
    if worse is not None:
        lines.append("")
        lines.append(f"Resizes that looked right in the baseline and are flagged now: {len(worse)}"
                     + ("" if not worse else " (" + "; ".join(
                         f"{w['model']} x{w['scale']}: {', '.join(w['flags'])}" for w in worse) + ")") + ".")
    return "\n".join(lines)


#: The flags of what a maker keeps whole: a contact sheet of their own shows where they fire.
STRUCTURE_FLAGS = ("accessory", "uv-region")


def contact_sheet(rows, path, corpus, options=None, only_flagged=True, size=(360, 270), pick=None):
    """Before / ours / naive pictures of the flagged resizes (or of all the rows, or of those
    ``pick(row)`` chooses), one row each, captioned, in the catalogue frame the survey measured
    them in."""
    from SARWorkbench.core import ResizeError, analyze, resize
    from SARWorkbench.ops.render import compose_png, render_png

    rotations = catalogue_rotations(corpus)
    images, labels = [], []
    chosen = [r for r in rows if "flags" in r and (pick(r) if pick else (r["flags"] or not only_flagged))]
    for row in chosen:
        path_in = Path(row["model"])
        asset, mesh = load_catalogue_frame(path_in, rotations.get(str(path_in.relative_to(corpus))))
        an = analyze(mesh, groups=asset.part_masks(), up="y", **(options or {}))
        target = an.axes[0].extent * row["scale"]
        try:
            ours = resize(mesh, an, (target, None, None))
        except ResizeError:
            ours = None
        bounds = _union_bounds([mesh, naive(mesh, 0, target)])
        for kind, m in (("before", mesh), ("ours", ours), ("naive", naive(mesh, 0, target))):
            if m is None:
                images.append(render_png(mesh, size=size, bounds=bounds, up="y", color=(0.9, 0.6, 0.6)))
                labels.append("ours: refused")
                continue
            images.append(render_png(asset, size=size, mesh=m, bounds=bounds, up="y"))
            caption = f"{path_in.stem} x{row['scale']}" if kind == "before" else kind
            if kind == "ours" and row["flags"]:
                caption += ": " + ", ".join(row["flags"])
            if kind == "naive" and row["naive_flags"] and pick:
                caption += ": " + ", ".join(f for f in row["naive_flags"] if f in STRUCTURE_FLAGS)
            labels.append(caption)
    if not images:
        return None
    return compose_png(images, path, labels=labels, columns=3)


def _union_bounds(meshes):
    boxes = np.array([m.bounds for m in meshes])
    return np.array([boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--corpus", type=Path, default=ROOT.parent / "shared" / "corpus" / "sh3d-cc0")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json", type=Path, default=ROOT / "out" / "evaluation" / "looks_right.json")
    parser.add_argument("--baseline", type=Path, default=ROOT / "scripts" / "data" / "looks_right_baseline.json",
                        help="rows of a baseline run to compare with")
    parser.add_argument("--sheet", type=Path, default=None, help="contact sheet of the flagged resizes (PNG)")
    parser.add_argument("--structure-sheet", type=Path, default=None,
                        help="contact sheet of the resizes where an accessory or UV-region flag fires (ours or naive)")
    parser.add_argument("--gallery", type=Path, default=None,
                        help="contact sheet of every sofa and bed, flagged or not (PNG)")
    parser.add_argument("--patterns", choices=("regular", "stretch"), default="regular",
                        help="what the engine does to rows of congruent elements (stretch: as before they were found)")
    args = parser.parse_args(argv)
    options = {} if args.patterns == "regular" else {"patterns": args.patterns}
    if not (args.corpus / "index.csv").exists():
        print(f"no corpus at {args.corpus} (index.csv missing); use --corpus DIR", file=sys.stderr)
        return 2
    from rich.progress import Progress

    with Progress(transient=True) as bar:
        task = bar.add_task("models", total=None)
        rows = survey(args.corpus, args.jobs, options=options,
                      progress=lambda k, n: bar.update(task, completed=k, total=n))
    summary = summarise(rows)
    baseline = json.loads(args.baseline.read_text(encoding="utf-8")) if args.baseline.exists() else None
    worse = compare(rows, baseline["rows"]) if baseline else None
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps({"summary": summary, "worse": worse, "rows": rows}, indent=1))
    print(markdown(summary, worse, baseline))
    if args.sheet:
        made = contact_sheet(rows, args.sheet, args.corpus, options=options)
        print(f"\ncontact sheet of the flagged resizes: {args.sheet}" if made else "\nnothing flagged: no contact sheet")
    if args.structure_sheet:
        made = contact_sheet(rows, args.structure_sheet, args.corpus,
                             pick=lambda r: any(f in STRUCTURE_FLAGS for f in r["flags"] + r["naive_flags"]))
        print(f"accessories and texture islands, before / ours / naive: {args.structure_sheet}" if made
              else "no accessory or UV-region flag: no structure sheet")
    if args.gallery:
        contact_sheet([r for r in rows if r.get("kind") in ("sofa", "bed")], args.gallery, args.corpus,
                      only_flagged=False, size=(240, 180))
        print(f"sofas and beds, before / ours / naive: {args.gallery}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
