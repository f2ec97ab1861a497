"""The "function" table: how far a seat, a sleeping surface or a table top moves when the
height changes, measured on the real corpus' seating, beds and tables.

For every model the catalogue calls a sofa, couch, chair, armchair, stool, bench, bed, table or
desk (the catalogue's name picks what is measured; the engine never reads it), the height (Y,
catalogue frame) is resized to x1.15 and x0.9 by

- ``ours``: the product's defaults (seating and beds keep their seat, arm and sleeping height);
- ``plain``: the same engine told ``kind="other"`` (the rule before functional surfaces);
- ``naive``: scaling.

The surface is the one the analysis finds (seat, sleeping surface or top; "-" where it finds
none). How far it moves is read off the meshes: the median displacement along the height of the
vertices of upward-facing triangles at its level, as a share of the height change (0: it kept
its height, 1: it moved as much as the top). ``below`` is the share of the change that went
below the highest kept surface (seat, arms, sleeping surface), read the same way at that level.
Seating and beds should move at most 10%; a table's top moves with the height (100%).

    python -m scripts.function_table [--corpus DIR] [--jobs N] [--sheet PNG] [--json OUT]
"""

import argparse
import csv
import json
import multiprocessing
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

#: What the catalogue calls the models measured, and the group each belongs to.
GROUPS = (("bed", r"\bbed\b"), ("seating", r"\b(sofa|couch|chair|armchair|stool|bench)\b"),
          ("table", r"\b(table|desk)\b"))

SCALES = (1.15, 0.9)

#: A seat or sleeping surface keeps its height when it moves by at most this share of the change.
KEPT_SHARE = 0.1
#: A top moves with the height when it moves by at least this share of the change.
MOVED_SHARE = 0.9
#: Vertices within this share of the height of a level are on it.
ON_LEVEL = 0.01
#: Upward-facing triangles: normal's up component above this (as the analysis reads them).
UP_FACING = 0.9


def group_of(name):
    text = name.lower()
    return next((group for group, pattern in GROUPS if re.search(pattern, text)), None)


def models(corpus):
    out = []
    for row in csv.DictReader(open(Path(corpus) / "index.csv", newline="")):
        group = group_of(row["name"])
        if group:
            out.append((row["model"], row["name"], group))
    return out


def level_share(before, after, level, height, delta):
    """Median displacement along y of the vertices of upward triangles at a level, over delta."""
    v = before.vertices
    corners = v[before.faces]
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normal, axis=1)
    up = normal[:, 1] > UP_FACING * np.where(length > 0, length, np.inf)
    index = np.unique(before.faces[up].ravel())
    near = index[np.abs(v[index, 1] - level) <= ON_LEVEL * height]
    if not len(near):
        near = np.flatnonzero(np.abs(v[:, 1] - level) <= ON_LEVEL * height)
    if not len(near):
        return None
    lo0, lo1 = v[:, 1].min(), after.vertices[:, 1].min()
    return float(np.median((after.vertices[near, 1] - lo1) - (v[near, 1] - lo0)) / delta)


def evaluate(job):
    path, name, group, rotation = job
    from SARWorkbench.core import ResizeError, analyze, resize
    from scripts.looks_right import load_catalogue_frame, naive

    asset, mesh = load_catalogue_frame(path, rotation)
    ours = analyze(mesh, groups=asset.part_masks(), up="y")
    plain = analyze(mesh, groups=asset.part_masks(), up="y", kind="other")
    fn = ours.function
    surface = next((s for s in fn.surfaces if s.name in ("seat", "sleeping", "top")), None)
    height = ours.axes[1].extent
    rows = []
    for scale in SCALES:
        target = scale * height
        delta = target - height
        row = {"model": Path(path).stem, "name": name, "group": group, "kind": fn.kind, "scale": scale,
               "surface": surface.name if surface else None, "keep": fn.keep}
        for method, an in (("ours", ours), ("plain", plain), ("naive", None)):
            try:
                out = naive(mesh, 1, target) if an is None else resize(mesh, an, (None, target, None))
            except ResizeError as error:
                row[method] = None
                row[f"{method}_refused"] = str(error)
                continue
            row[method] = None if surface is None else level_share(mesh, out, surface.level, height, delta)
            if fn.keep is not None:
                row[f"{method}_below"] = level_share(mesh, out, fn.keep, height, delta)
        rows.append(row)
    return rows


def survey(corpus, jobs=2):
    from scripts.looks_right import catalogue_rotations

    rotations = catalogue_rotations(corpus)
    work = [(Path(corpus) / m, name, group, rotations.get(m)) for m, name, group in models(corpus)]
    with multiprocessing.get_context("spawn").Pool(jobs) as pool:
        rows = [r for result in pool.imap(evaluate, work) for r in result]
    return rows


def summarise(rows):
    out = {}
    for scale in SCALES:
        at = [r for r in rows if r["scale"] == scale]
        entry = {}
        for group in ("seating", "bed", "table"):
            mine = [r for r in at if r["group"] == group]
            found = [r for r in mine if r["surface"] is not None]
            if group == "table":
                good = lambda r, m: r.get(m) is not None and r[m] >= MOVED_SHARE  # noqa: E731
            else:
                good = lambda r, m: r.get(m) is not None and abs(r[m]) <= KEPT_SHARE  # noqa: E731
            entry[group] = {"models": len(mine), "surface_found": len(found),
                            **{m: sum(good(r, m) for r in found) for m in ("ours", "plain", "naive")},
                            "ours_median": _median([r["ours"] for r in found]),
                            "plain_median": _median([r["plain"] for r in found]),
                            "naive_median": _median([r["naive"] for r in found])}
        out[str(scale)] = entry
    return out


def _median(values):
    values = [v for v in values if v is not None]
    return float(np.median(values)) if values else None


def markdown(rows, summary):
    lines = ["| height | group | models | surface found | kept / moving as it should: ours | plain rule | naive | "
             "median share the surface moves: ours | plain | naive |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for scale, entry in summary.items():
        for group, s in entry.items():
            fmt = lambda v: "-" if v is None else f"{v:.0%}"  # noqa: E731
            lines.append(f"| x{scale} | {group} | {s['models']} | {s['surface_found']} | {s['ours']} | {s['plain']} | "
                         f"{s['naive']} | {fmt(s['ours_median'])} | {fmt(s['plain_median'])} | "
                         f"{fmt(s['naive_median'])} |")
    lines += ["", "Seating and beds count when their seat or sleeping surface moves by at most "
              f"{KEPT_SHARE:.0%} of the height change; tables when their top moves by at least {MOVED_SHARE:.0%}.",
              "", "| model | kind found | x1.15: ours / plain / naive (below the kept surfaces) | "
              "x0.9: ours / plain / naive (below) |", "|---|---|---|---|"]
    by_model = {}
    for r in rows:
        by_model.setdefault((r["group"], r["model"]), {})[r["scale"]] = r

    def cell(r):
        def share(m):
            if r.get(f"{m}_refused"):
                return "refused"
            return "-" if r.get(m) is None else f"{r[m]:.0%}"
        below = r.get("ours_below")
        return (f"{share('ours')} / {share('plain')} / {share('naive')}"
                + ("" if below is None else f" ({below:.0%} below)"))

    for (group, model), at in sorted(by_model.items()):
        first = next(iter(at.values()))
        lines.append(f"| {model} ({group}) | {first['kind']} | {cell(at[1.15])} | {cell(at[0.9])} |")
    return "\n".join(lines)


def contact_sheet(corpus, path, size=(240, 180)):
    """Before / ours / naive of every sofa, chair and bed at x1.15 and x0.9, one row each."""
    from SARWorkbench.core import ResizeError, analyze, resize
    from SARWorkbench.ops.render import compose_png, render_png
    from scripts.looks_right import _union_bounds, catalogue_rotations, load_catalogue_frame, naive

    rotations = catalogue_rotations(corpus)
    images, labels = [], []
    for model, name, group in models(corpus):
        if group == "table":
            continue
        asset, mesh = load_catalogue_frame(Path(corpus) / model, rotations.get(model))
        an = analyze(mesh, groups=asset.part_masks(), up="y")
        height = an.axes[1].extent
        for scale in SCALES:
            target = scale * height
            scaled = naive(mesh, 1, target)
            try:
                ours = resize(mesh, an, (None, target, None))
            except ResizeError:
                ours = None
            bounds = _union_bounds([mesh, scaled] + ([ours] if ours is not None else []))
            for kind, m in (("before", mesh), ("ours", ours), ("naive", scaled)):
                if m is None:
                    images.append(render_png(mesh, size=size, bounds=bounds, up="y", color=(0.9, 0.6, 0.6)))
                    labels.append("ours: refused")
                    continue
                images.append(render_png(asset, size=size, mesh=m, bounds=bounds, up="y"))
                labels.append(f"{Path(model).stem} x{scale} ({an.kind})" if kind == "before" else kind)
    return compose_png(images, path, labels=labels, columns=6, font_px=14) if images else None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--corpus", type=Path, default=ROOT.parent / "shared" / "corpus" / "sh3d-cc0")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json", type=Path, default=ROOT / "out" / "evaluation" / "function.json")
    parser.add_argument("--sheet", type=Path, default=None,
                        help="contact sheet: before / ours / naive of every sofa, chair and bed (PNG)")
    args = parser.parse_args(argv)
    if not (args.corpus / "index.csv").exists():
        print(f"no corpus at {args.corpus} (index.csv missing); use --corpus DIR", file=sys.stderr)
        return 2
    rows = survey(args.corpus, args.jobs)
    summary = summarise(rows)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps({"summary": summary, "rows": rows}, indent=1))
    print(markdown(rows, summary))
    if args.sheet:
        contact_sheet(args.corpus, args.sheet)
        print(f"\nbefore / ours / naive of every sofa, chair and bed at x1.15 and x0.9: {args.sheet}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
