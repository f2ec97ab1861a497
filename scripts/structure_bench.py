"""What a furniture maker keeps at another size: hardware, setbacks and loose accessories.

Three ground-truth families, each built with cadquery as separate solids (a handle is not fused
to its drawer front, a pillow not to its seat) and rebuilt at another size by the rule a maker
follows:

- ``drawer_front``: a front 500 x 20 x 200 mm with a bar handle on 128 mm centres, centred on
  it; at another width the handle is the same, centred (the front takes the change);
- ``cabinet_side``: a side 18 x 400 x 700 mm with three rows of 5 mm shelf-pin holes on the
  32 mm system, 37 mm from the front and the back edge and in the middle; at another depth the
  outer rows keep their 37 mm setback and the middle row stays in the middle;
- ``pillow_sofa``: a sofa 2000 mm wide with three seat and three back cushions between its arms
  and two throw pillows lying loose on the outer seat cushions; at another width the cushions
  widen alike and the pillows keep their size, centred on the cushions under them.

Each base build is resized to each target by SAR (the product's defaults), the paper's rule and
naive scaling, and compared with the family rebuilt at the target by the symmetric Hausdorff
distance (``pipeline.truth.hausdorff``); SAR must match within 0.5% of the size change. The
figure a maker would measure is given too: the handle's centres, the rows' setback, the pillows'
width.

    python -m scripts.structure_bench [--json out/evaluation/structure.json]
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

#: SAR must match the rebuild within this share of the size change.
SHARE = 0.005
#: Tessellation of the builds (mm, rad): fine enough that the rounded parts' facets agree.
DEFLECTION = (0.05, 0.1)


def _mesh(solids):
    """One core Mesh of several separate solids (each tessellated on its own: separate parts)."""
    from SARWorkbench.core import Mesh
    from SARWorkbench.io.step import tessellate

    vertices, faces, start = [], [], 0
    for solid in solids:
        v, f = tessellate(getattr(solid, "wrapped", solid), *DEFLECTION)
        vertices.append(v)
        faces.append(f + start)
        start += len(v)
    return Mesh(np.vstack(vertices), np.vstack(faces))


def _rounded(lo, hi, radius):
    import cadquery as cq

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return (cq.Workplane().box(*(hi - lo)).edges().fillet(radius).translate(tuple((lo + hi) / 2)).val())


#: The bar handle: centres, post and bar diameters, how far it stands out (mm).
HANDLE_CENTRES, POST, BAR, PROUD = 128.0, 10.0, 12.0, 30.0


def drawer_front(width=500.0, height=200.0, thickness=20.0):
    """A drawer front (x width, y thickness, z height) with a bar handle standing out of its
    front face (y < 0), centred."""
    import cadquery as cq

    front = _rounded((0, 0, 0), (width, thickness, height), 2.0)
    x, z = width / 2, height / 2
    handle = None
    for side in (-1, 1):
        post = cq.Solid.makeCylinder(POST / 2, PROUD, cq.Vector(x + side * HANDLE_CENTRES / 2, 0, z),
                                     cq.Vector(0, -1, 0))
        handle = post if handle is None else handle.fuse(post)
    length = HANDLE_CENTRES + 2 * POST + 12.0
    bar = cq.Solid.makeCylinder(BAR / 2, length, cq.Vector(x - length / 2, -PROUD, z), cq.Vector(1, 0, 0))
    handle = handle.fuse(bar).clean()
    return _mesh([front, handle])


#: Shelf-pin holes: diameter, depth, setback from the edges, the system's pitch (mm).
PIN, PIN_DEPTH, SETBACK, PITCH = 5.0, 12.0, 37.0, 32.0


def cabinet_side(depth=400.0, height=700.0, thickness=18.0, rows=16):
    """A cabinet side (x thickness, y depth, z height) with three rows of blind shelf-pin holes
    in its inner face (x = thickness): SETBACK from the front and the back edge, and midway."""
    import cadquery as cq

    side = cq.Workplane().box(thickness, depth, height).translate((thickness / 2, depth / 2, height / 2)).val()
    for y in (SETBACK, depth / 2, depth - SETBACK):
        for k in range(rows):
            z = 100.0 + PITCH * k
            hole = cq.Solid.makeCylinder(PIN / 2, PIN_DEPTH, cq.Vector(thickness - PIN_DEPTH, y, z), cq.Vector(1, 0, 0))
            side = side.cut(hole)
    return _mesh([side.clean()])


#: The sofa's arms, cushion depth, pillow size (mm).
ARM, SEAT_DEPTH, BACK_DEPTH, PILLOW = 200.0, 750.0, 150.0, (420.0, 140.0, 420.0)


def pillow_sofa(width=2000.0, cushions=3):
    """A sofa (x width, y depth, z up): a base and arms, seat and back cushions side by side,
    two throw pillows lying on the outer seat cushions against the back cushions."""
    inner = width - 2 * ARM
    step = inner / cushions
    deck, seat_top = 350.0, 530.0
    solids = [_rounded((ARM, 0, 0), (width - ARM, BACK_DEPTH + SEAT_DEPTH, deck), 20.0),
              _rounded((0, 0, 0), (ARM, BACK_DEPTH + SEAT_DEPTH, 650.0), 40.0),
              _rounded((width - ARM, 0, 0), (width, BACK_DEPTH + SEAT_DEPTH, 650.0), 40.0)]
    for k in range(cushions):
        x0, x1 = ARM + k * step, ARM + (k + 1) * step
        solids.append(_rounded((x0, BACK_DEPTH, deck), (x1, BACK_DEPTH + SEAT_DEPTH, seat_top), 30.0))
        solids.append(_rounded((x0, 0, deck), (x1, BACK_DEPTH, 850.0), 30.0))
    w, d, h = PILLOW
    for centre in (ARM + step / 2, width - ARM - step / 2):
        solids.append(_rounded((centre - w / 2, BACK_DEPTH, seat_top), (centre + w / 2, BACK_DEPTH + d, seat_top + h),
                               50.0))
    return _mesh(solids)


#: name: (builder, axis, base size, targets)
FAMILIES = {
    "drawer_front": (drawer_front, 0, 500.0, (400.0, 800.0)),
    "cabinet_side": (cabinet_side, 1, 400.0, (300.0, 560.0)),
    "pillow_sofa": (pillow_sofa, 0, 2000.0, (1800.0, 2600.0)),
}


def kept_figure(name, mesh, resized):
    """The measure a maker reads: the handle's centres, the front rows' setback, the pillows'
    width (mm), on the resized mesh (parts by connectivity)."""
    from SARWorkbench.core.parts import find_parts

    parts = find_parts(mesh.vertices, mesh.faces)
    vertices = resized.vertices
    if name == "drawer_front":
        handle = parts.vertex_part == int(np.argmin(parts.extents[:, 2]))  # the handle is the lower part
        posts = vertices[handle & (mesh.vertices[:, 1] > -PROUD + BAR)]  # the posts, between face and bar
        middle = 0.5 * (posts[:, 0].min() + posts[:, 0].max())
        left, right = posts[posts[:, 0] < middle, 0], posts[posts[:, 0] >= middle, 0]
        return {"centres_mm": float(0.5 * (right.min() + right.max()) - 0.5 * (left.min() + left.max())),
                "off_centre_mm": float(middle - 0.5 * (vertices[:, 0].min() + vertices[:, 0].max()))}
    if name == "cabinet_side":
        # the holes' bottoms: the vertices at the holes' depth in the plate
        inside = np.abs(mesh.vertices[:, 0] - (18.0 - PIN_DEPTH)) < 1e-6
        y = vertices[inside, 1]
        front = y[y < 0.5 * (vertices[:, 1].max() + vertices[:, 1].min()) - 0.25 * np.ptp(vertices[:, 1])]
        middle = y[np.abs(y - 0.5 * (vertices[:, 1].max() + vertices[:, 1].min())) < 0.25 * np.ptp(vertices[:, 1])]
        return {"setback_mm": float(0.5 * (front.min() + front.max()) - vertices[:, 1].min()),
                "middle_off_centre_mm": float(0.5 * (middle.min() + middle.max())
                                              - 0.5 * (vertices[:, 1].max() + vertices[:, 1].min()))}
    pillows = np.argsort(parts.lo[:, 2])[-2:]  # the two parts that start highest
    widths = [float(np.ptp(vertices[parts.vertex_part == j, 0])) for j in pillows]
    return {"pillow_widths_mm": widths}


def measure(names=None, samples=20000):
    """Rows per family and target: Hausdorff distance to the rebuild by method, its share of the
    size change, and the maker's figure."""
    from SARWorkbench.core import analyze, resize
    from pipeline.truth import hausdorff, naive_resize

    rows = []
    for name in names or FAMILIES:
        build, axis, base_size, targets = FAMILIES[name]
        started = time.perf_counter()
        base = build(base_size)
        ours_an = analyze(base)
        paper_an = analyze(base, short_run=0.0, strategies=(), fold_check=False)
        for target in targets:
            truth = build(target)
            size = [None] * 3
            size[axis] = target
            row = {"family": name, "axis": "xyz"[axis], "base": base_size, "target": target,
                   "change_mm": target - base_size}
            for method, make in (("sar", lambda: resize(base, ours_an, size, anchor="min")),
                                 ("paper", lambda: resize(base, paper_an, size, anchor="min")),
                                 ("naive", lambda: naive_resize(base, size))):
                out = make()
                row[method] = hausdorff(out, truth, samples=samples)
                row[method + "_figure"] = kept_figure(name, base, out)
            row["share"] = row["sar"] / abs(row["change_mm"])
            row["holds"] = row["share"] <= SHARE
            row["truth_figure"] = kept_figure(name, truth, truth)
            rows.append(row)
        rows[-1]["seconds"] = round(time.perf_counter() - started, 1)
    return rows


def markdown(rows):
    lines = ["| family | size change | SAR (ours) | share of the change | paper's rule | naive | the maker's figure: rebuild / SAR / naive |",
             "|---|---|---:|---:|---:|---:|---|"]
    for r in rows:
        figure = ", ".join(f"{k} {_fmt(r['truth_figure'][k])} / {_fmt(r['sar_figure'][k])} / {_fmt(r['naive_figure'][k])}"
                           for k in r["truth_figure"])
        lines.append(f"| {r['family']} | {r['axis']} {r['base']:g} -> {r['target']:g} mm | {r['sar']:.3f} mm | "
                     f"{r['share']:.3%} | {r['paper']:.3f} mm | {r['naive']:.3f} mm | {figure} |")
    held = sum(r["holds"] for r in rows)
    lines += ["", f"SAR within {SHARE:.1%} of the size change: {held} of {len(rows)}."]
    return "\n".join(lines)


def _fmt(value):
    if isinstance(value, list):
        return "[" + ", ".join(f"{v:.1f}" for v in value) + "]"
    return f"{value:.2f}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("families", nargs="*", help=f"families to measure: {', '.join(FAMILIES)} (all by default)")
    parser.add_argument("--json", type=Path, default=ROOT / "out" / "evaluation" / "structure.json")
    args = parser.parse_args(argv)
    unknown = sorted(set(args.families) - set(FAMILIES))
    if unknown:
        parser.error(f"unknown family {unknown[0]!r} (families: {', '.join(FAMILIES)})")
    rows = measure(args.families or None)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps({"share": SHARE, "rows": rows}, indent=1))
    print(markdown(rows))
    return 0 if all(r["holds"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
