"""OpenSCAD's own resize() against ours, on the parametric sofa widened from 2200 to 3000 mm.

OpenSCAD's ``resize([3000, 0, 0]) import("sofa.stl");`` scales the whole model along x, arms
and feet included; ``sar resize --width 3000`` stretches the cushions and keeps the arms and
the feet. Both are measured on the meshes (OpenSCAD's own STL export of its resize), next to
the sofa rebuilt at 3000 mm (the truth), and drawn by ``openscad`` itself into one picture.

    python -m scripts.openscad_resize [--picture docs/images/openscad-resize.png] [--out DIR]

Prints the Markdown table of docs/pipeline.md. Needs Debian's ``openscad`` (``make setup``)
and, for the picture, ``xvfb-run`` (OpenSCAD draws PNGs through OpenGL).
"""

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BASE_WIDTH, TARGET_WIDTH = 2200.0, 3000.0

#: Where the features are measured (mm, the sofa's frame: floor at z = 0, front at y = 0). The
#: arm 20 mm under its top (in its roll), along a line across the sofa half way back; the foot
#: half way up, along a line through the front feet's centres (the family's FOOT_OFFSET).
ARM_LINE = {"y": 450.0, "z": 580.0}
FOOT_LINE = {"y": 60.0, "z": 50.0}


def crossings(vertices, faces, y, z):
    """Sorted x of the points where the line (y, z) = const meets the surface.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    y, z : float
        The line; it should miss vertices and edges (the sofa's are at round numbers, the
        lines here a few thousandths off them would do as well).

    Returns
    -------
    (k,) float
    """
    tri = np.asarray(vertices, float)[np.asarray(faces)]
    a, b, c = (tri[:, i, 1:] for i in range(3))
    p = np.array([y, z])
    # barycentric coordinates of the line's point in each triangle's (y, z) projection
    v0, v1, v2 = b - a, c - a, p - a
    det = v0[:, 0] * v1[:, 1] - v0[:, 1] * v1[:, 0]
    ok = np.abs(det) > 1e-12
    det = np.where(ok, det, 1.0)
    s = (v2[:, 0] * v1[:, 1] - v2[:, 1] * v1[:, 0]) / det
    t = (v0[:, 0] * v2[:, 1] - v0[:, 1] * v2[:, 0]) / det
    hit = ok & (s >= 0) & (t >= 0) & (s + t <= 1)
    x = tri[hit, 0, 0] + s[hit] * (tri[hit, 1, 0] - tri[hit, 0, 0]) + t[hit] * (tri[hit, 2, 0] - tri[hit, 0, 0])
    x = np.sort(x)
    # a line through a shared edge meets both triangles: one crossing
    return x[np.concatenate([[True], np.diff(x) > 1e-6])] if len(x) else x


def features(vertices, faces):
    """The left arm's width and the left front foot's diameter (mm) where they are measured."""
    arm = crossings(vertices, faces, **ARM_LINE)
    foot = crossings(vertices, faces, **FOOT_LINE)
    return {"arm_mm": float(arm[1] - arm[0]), "foot_mm": float(foot[1] - foot[0]),
            "width_mm": float(np.ptp(np.asarray(vertices)[:, 0]))}


def openscad_binary():
    path = shutil.which("openscad")
    if path is None:
        raise SystemExit("openscad is not installed: make setup installs Debian's openscad")
    return path


def compare(folder):
    """Build, resize both ways, measure. Returns the figures and writes the STLs to folder."""
    import trimesh

    from pipeline.build import build, tessellate
    from pipeline.families import FAMILIES
    from SARWorkbench.core import analyze, resize
    from SARWorkbench.io import write_mesh

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    sofa = FAMILIES["sofa"]
    base = tessellate(build(sofa, {"width": BASE_WIDTH}))
    write_mesh(base, folder / "sofa-2200.stl")
    ours = resize(base, analyze(base), (TARGET_WIDTH, None, None), anchor="min")
    write_mesh(ours, folder / "sofa-3000-sar.stl")
    truth = tessellate(build(sofa, {"width": TARGET_WIDTH}))

    scad = folder / "openscad-resize.scad"
    scad.write_text(f'resize([{TARGET_WIDTH:g}, 0, 0]) import("sofa-2200.stl");\n', encoding="utf-8")
    run = subprocess.run([openscad_binary(), "-o", "sofa-3000-openscad.stl", scad.name], cwd=folder,
                         capture_output=True, encoding="utf-8", timeout=600)
    if run.returncode:
        raise RuntimeError(f"openscad failed: {run.stderr.strip().splitlines()[-1:]}")
    theirs = trimesh.load(folder / "sofa-3000-openscad.stl", force="mesh")
    return {
        "base": features(base.vertices, base.faces),
        "truth": features(truth.vertices, truth.faces),
        "sar": features(ours.vertices, ours.faces),
        "openscad": features(theirs.vertices, theirs.faces),
    }


#: The picture, seen from the front: the base sofa on top, OpenSCAD's resize in the middle, ours
#: at the bottom, each in its colour (OpenSCAD's preview draws what color() says) and labelled.
PICTURE_SCAD = """\
// drawn by openscad itself: python -m scripts.openscad_resize --picture ...
module label(z, words) color([0.2, 0.2, 0.2])
    translate([0, -10, z]) rotate([90, 0, 0]) linear_extrude(1) text(words, size=75);
color([0.62, 0.62, 0.6]) translate([0, 0, 2300]) import("sofa-2200.stl");
label(3210, "the sofa: 2200 mm");
color([0.85, 0.45, 0.35]) translate([0, 0, 1150]) resize([{width:g}, 0, 0]) import("sofa-2200.stl");
label(2060, "OpenSCAD: resize([{width:g}, 0, 0]) import(\\"sofa.stl\\"): arms and feet widen too");
color([0.35, 0.55, 0.8]) import("sofa-3000-sar.stl");
label(910, "ours: sar resize sofa.stl --width {width:g}: the cushions widen, arms and feet keep their size");
"""


def picture(folder, png, size=(1600, 1100)):
    """A PNG of both resizes, drawn by openscad (under xvfb-run when there is no display)."""
    folder = Path(folder)
    (folder / "picture.scad").write_text(PICTURE_SCAD.format(width=TARGET_WIDTH), encoding="utf-8")
    command = [openscad_binary(), "-o", str(Path(png).resolve()), f"--imgsize={size[0]},{size[1]}",
               "--camera=1950,-10500,1700,1950,0,1700", "--projection=ortho",
               "--colorscheme=Tomorrow", "picture.scad"]
    if shutil.which("xvfb-run"):
        command = ["xvfb-run", "-a", "-s", "-screen 0 1920x1200x24"] + command
    run = subprocess.run(command, cwd=folder, capture_output=True, encoding="utf-8", timeout=600)
    if run.returncode or not Path(png).exists():
        raise RuntimeError(f"openscad could not draw the picture: {run.stderr.strip()[-500:]}")


ROWS = (("base", "the sofa at 2200 mm"), ("truth", "rebuilt at 3000 mm (the truth)"),
        ("sar", "ours: `sar resize --width 3000`"), ("openscad", "OpenSCAD: `resize([3000, 0, 0])`"))


def table(figures):
    lines = ["| sofa | width | arm, 20 mm under its top | foot, half way up |", "|---|---:|---:|---:|"]
    for key, title in ROWS:
        f = figures[key]
        lines.append(f"| {title} | {f['width_mm']:.1f} mm | {f['arm_mm']:.1f} mm | {f['foot_mm']:.1f} mm |")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m scripts.openscad_resize", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "out" / "openscad-resize"), help="folder for the STLs")
    parser.add_argument("--picture", metavar="PNG", help="also draw both resizes with openscad into PNG")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    figures = compare(args.out)
    if args.picture:
        picture(args.out, args.picture)
    print(json.dumps(figures, indent=1) if args.json else table(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
