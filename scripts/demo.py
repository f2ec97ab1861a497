"""`make demo`: the main job on a built-in example; everything it writes goes under out/.

1. Builds the parametric sofa (cadquery) at its default size.
2. Makes catalogue variants at three widths by structure-aware resizing of that one build
   (STEP by the exact B-rep resize, STL and GLB from the mesh), each checked with manifold3d and
   measured against the sofa rebuilt at that width (the ground truth).
3. Makes the same widths by naive scaling, checked and measured the same way.
4. Renders before/after pictures with the slabs overlaid, writes out/report.html and prints a
   summary table.
"""

import html
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out"
DEMO = OUT / "demo"
FAMILY = "sofa"
WIDTHS_MM = (1800, 2600, 3000)


def main():
    from rich.console import Console
    from rich.table import Table

    from pipeline.build import build, export, tessellate
    from pipeline.catalogue import run_catalogue
    from pipeline.truth import deviation_from_truth, naive_resize
    from SARWorkbench import io
    from SARWorkbench.core import analyze, distortion_report
    from SARWorkbench.ops.render import compose_png, render_png, slab_boxes
    from SARWorkbench.ops.watertight import check_mesh

    console = Console()
    DEMO.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()

    with console.status(f"building the parametric {FAMILY} with cadquery"):
        solid = build(FAMILY)
        base = tessellate(solid)
        export(solid, DEMO / f"{FAMILY}-base.step")
        io.write_mesh(base, DEMO / f"{FAMILY}-base.stl")
        an = analyze(base)
    x = an.axis("x")
    size = " x ".join(f"{v:.0f}" for v in an.extents)
    console.print(f"[bold]{FAMILY}[/bold] {size} mm, {base.num_faces:,} triangles. Width: "
                  f"{len(x.active_slabs)} slab(s) stretch, the rest (arms, feet, rounded edges) "
                  f"keeps its size; min width {x.min_extent:.0f} mm")

    sets = {f"{FAMILY}-{w}": {"width": w} for w in WIDTHS_MM}
    catalogue_dir = DEMO / "catalogue"
    with console.status("catalogue: resizing, checking, measuring against the rebuilt truth"):
        # every width measured (a catalogue samples the check by default): the demo compares them
        manifest = run_catalogue(FAMILY, sets, catalogue_dir, formats=("step", "stl", "glb"), truth="all")
    rows = []
    for variant in manifest["variants"]:
        rows.append({"width": variant["parameters"]["width"], "method": "structure-aware",
                     "size": variant["size"], "watertight": variant["watertight"],
                     "deviation_mm": variant["deviation_mm"], "files": variant["files"],
                     "status": variant.get("status")})

    with console.status("naive scaling: the same widths, checked and measured the same way"):
        for width in WIDTHS_MM:
            naive = naive_resize(base, (width, None, None))
            stem = f"{FAMILY}-{width}-naive"
            io.write_mesh(naive, DEMO / f"{stem}.stl")
            io.write_mesh(naive, DEMO / f"{stem}.glb")
            rows.append({"width": width, "method": "naive scaling", "size": naive.extents.tolist(),
                         "watertight": check_mesh(naive)["is_watertight"],
                         "deviation_mm": deviation_from_truth(naive, FAMILY, {"width": width}),
                         "files": {"stl": f"../{stem}.stl", "glb": f"../{stem}.glb"},
                         "status": "ok", "normal_change_deg": distortion_report(base, naive)["normal_change_deg"]})

    with console.status("rendering before/after pictures with the slabs"):
        widest = max(WIDTHS_MM)
        ours = io.load(catalogue_dir / next(v["files"]["stl"] for v in manifest["variants"]
                                            if v["parameters"]["width"] == widest)).mesh
        naive = naive_resize(base, (widest, None, None))
        bounds = ours.bounds
        pictures = [
            render_png(base, boxes=slab_boxes(an, "x"), size=(900, 520), bounds=bounds),
            render_png(ours, boxes=slab_boxes(analyze(ours), "x"), size=(900, 520), bounds=bounds),
            render_png(naive, size=(900, 520), bounds=bounds),
        ]
        labels = [f"base build, {an.extents[0]:.0f} mm: the yellow slabs are what stretches",
                  f"structure-aware, {widest} mm: arms, feet and cushion edges as they were",
                  f"naive scaling, {widest} mm: arms and feet drawn out"]
        picture = DEMO / "sofa-before-after.png"
        compose_png(pictures, picture, labels=labels, columns=1)

    table = Table(title=f"{FAMILY} variants (mm); deviation = Hausdorff distance to the sofa rebuilt at that width")
    for column in ("width", "method", "size", "watertight", "deviation from truth"):
        table.add_column(column, justify="right" if column in ("width", "deviation from truth") else "left")
    for row in sorted(rows, key=lambda r: (r["width"], r["method"] != "structure-aware")):
        table.add_row(f"{row['width']:.0f}", row["method"], " x ".join(f"{v:.1f}" for v in row["size"]),
                      "yes" if row["watertight"] else "NO",
                      "-" if row["deviation_mm"] is None else f"{row['deviation_mm']:.3f} mm")
    console.print(table)

    report = OUT / "report.html"
    write_report(report, an, rows, picture, catalogue_dir, time.perf_counter() - started)
    (DEMO / "summary.json").write_text(json.dumps(rows, indent=1, default=float))
    console.print(f"wrote {report.relative_to(ROOT)} (open it in a browser), the catalogue in "
                  f"{catalogue_dir.relative_to(ROOT)}/index.html, files in {DEMO.relative_to(ROOT)}/ "
                  f"({time.perf_counter() - started:.0f} s)")
    failed = [r for r in rows if r["method"] == "structure-aware" and (r["status"] != "ok" or not r["watertight"])]
    return 1 if failed else 0


def write_report(path, an, rows, picture, catalogue_dir, seconds):
    """out/report.html: what was made, the checks, the pictures; no server needed."""
    def cell(value):
        return f"<td>{html.escape(str(value))}</td>"

    lines = []
    for row in sorted(rows, key=lambda r: (r["width"], r["method"] != "structure-aware")):
        files = " ".join(f'<a href="{html.escape(_relative(catalogue_dir, f, path))}">{kind}</a>'
                         for kind, f in sorted(row["files"].items()))
        deviation = "-" if row["deviation_mm"] is None else f"{row['deviation_mm']:.3f} mm"
        lines.append("<tr>" + cell(f"{row['width']:.0f}") + cell(row["method"])
                     + cell(" x ".join(f"{v:.1f}" for v in row["size"]))
                     + cell("yes" if row["watertight"] else "NO") + cell(deviation)
                     + f"<td>{files}</td></tr>")
    x = an.axis("x")
    slabs = ", ".join(f"{s.lo:.0f}..{s.hi:.0f} mm" for s in x.active_slabs)
    path.write_text(f"""<!doctype html><meta charset="utf-8"><title>SARWorkbench demo</title>
<style>body{{font-family:system-ui,sans-serif;max-width:1000px;margin:2em auto;padding:0 1em}}
table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:4px 10px}}img{{max-width:100%}}</style>
<h1>SARWorkbench demo: a parametric sofa at three widths</h1>
<p>The sofa family built once with cadquery ({" x ".join(f"{v:.0f}" for v in an.extents)} mm), then resized to
each width by <b>structure-aware resizing</b> (only the slabs stretch: {html.escape(slabs)} along the width;
minimum width {x.min_extent:.0f} mm) and by <b>naive scaling</b>. Every result is checked with manifold3d and
compared with the sofa <i>rebuilt</i> by cadquery at that width (Hausdorff distance after aligning the minimum
corners): near zero means the resize is what the designer would have drawn.</p>
<table><tr><th>width</th><th>method</th><th>size (mm)</th><th>watertight</th><th>deviation from truth</th><th>files</th></tr>
{"".join(lines)}</table>
<p><img src="{html.escape(str(picture.relative_to(path.parent)))}" alt="before and after"></p>
<p>The catalogue page with a thumbnail per variant: <a href="{html.escape(str((catalogue_dir / 'index.html').relative_to(path.parent)))}">
catalogue/index.html</a>; its <code>manifest.json</code> lists files, sizes and checks. Made in {seconds:.0f} s.</p>
""")


def _relative(catalogue_dir, file, report):
    """A variant's file (relative to the catalogue folder) as a link from the report."""
    return str((catalogue_dir / file).resolve().relative_to(report.parent.resolve()))


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main())
