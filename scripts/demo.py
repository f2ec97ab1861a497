"""`make demo`: the main job on a built-in example, everything written under out/demo/.

Builds a parametric bench with cadquery, analyses it, resizes it to three widths with
structure-aware resizing and with naive scaling, checks every result with manifold3d, writes STL
and GLB, and prints a summary table.
"""

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "demo"
WIDTHS_MM = (900.0, 1500.0, 2400.0)


def build_bench():
    """A bench: rounded seat board on four rounded legs, one solid, tessellated (mm)."""
    sys.path.insert(0, str(ROOT))
    from tests.shapes import bench

    return bench(1200.0, 400.0, 450.0)


def main():
    from rich.console import Console
    from rich.table import Table

    from SARWorkbench import io
    from SARWorkbench.core import Mesh, analyze, distortion_report, resize
    from SARWorkbench.watertight import check_mesh

    console = Console()
    OUT.mkdir(parents=True, exist_ok=True)
    with console.status("building a parametric bench with cadquery"):
        base = build_bench()
        io.write_mesh(base, OUT / "bench-1200.stl")
    started = time.perf_counter()
    an = analyze(base)
    analysis_ms = (time.perf_counter() - started) * 1e3
    x = an.axis("x")
    console.print(f"bench 1200 x 400 x 450 mm, {base.num_faces:,} triangles; analysis {analysis_ms:.0f} ms")
    console.print(f"width: {len(x.active_slabs)} slab(s) stretch, min width {x.min_extent:.1f} mm, "
                  f"strategy {x.strategy}")

    table = Table(title="bench variants (mm)")
    for column in ("width", "method", "size", "watertight", "mean normal change", "leg section kept"):
        table.add_column(column)
    for width in WIDTHS_MM:
        ours = resize(base, an, (width, None, None), anchor="center")
        scale = np.array([width / an.extents[0], 1.0, 1.0])
        centre = base.bounds.mean(axis=0)
        naive = Mesh((base.vertices - centre) * scale + centre, base.faces)
        for method, mesh in (("structure-aware", ours), ("naive scaling", naive)):
            report = distortion_report(base, mesh)
            check = check_mesh(mesh)
            stem = f"bench-{width:.0f}-{'sar' if method.startswith('s') else 'naive'}"
            io.write_mesh(mesh, OUT / f"{stem}.stl")
            io.write_mesh(mesh, OUT / f"{stem}.glb")
            legs_kept = report["rigid_edge_error"]["x"] < 1e-9
            table.add_row(f"{width:.0f}", method, " x ".join(f"{v:.1f}" for v in report["extents_after"]),
                          "yes" if check["is_watertight"] else "NO",
                          f"{report['normal_change_deg']:.3f} deg", "yes" if legs_kept else "no")
    console.print(table)
    console.print(f"wrote {OUT.relative_to(ROOT)}/ (STL and GLB per variant)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
