"""A textured example: box-mapped furniture, a generated test texture, before/after pictures.

Four simple furniture pieces are built with cadquery (mm, Z up, minimum corner at the origin),
tessellated and given box-mapped UVs (:func:`SARWorkbench.core.uv.box_uvs`), as a texture artist
would map a wooden or upholstered piece. The pictures compare, for one width change:

* naive scaling (every vertex times the factor, UVs kept): rounded edges and knobs distort and
  the texture smears;
* structure-aware resizing with ``--uv off``: the shape is right but the texture still smears
  over the stretched slabs;
* the paper's UV rule and ours (``gradient``): the texture repeats at its density.

    python -m scripts.texture_example [--out docs/images] [--size 640x480]
"""

import argparse
import functools
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

#: World length of one texture repeat on the example furniture, mm. The checker has 8 squares
#: a repeat, so one square is 50 mm: big enough to see, small enough to count.
TEXEL_MM = 400.0

#: Tessellation of the examples: 0.5 mm chord error keeps the pieces at a few thousand
#: triangles while fillets still get several facets.
LINEAR_DEFLECTION_MM = 0.5
ANGULAR_DEFLECTION_RAD = 0.3


def _mesh(solid):
    from SARWorkbench.core import Mesh
    from SARWorkbench.io.step import tessellate

    vertices, faces = tessellate(solid.val().wrapped if hasattr(solid, "val") else solid.wrapped,
                                 LINEAR_DEFLECTION_MM, ANGULAR_DEFLECTION_RAD)
    return Mesh(vertices, faces)


def sideboard(width=1200.0, depth=450.0, height=800.0):
    """A sideboard: rounded carcass, recessed plinth, two doors with a groove, two knobs."""
    import cadquery as cq

    plinth = 70.0
    body = (cq.Workplane().box(width, depth, height - plinth, centered=(False, False, False))
            .translate((0, 0, plinth)).edges("|Z").fillet(12))
    base = cq.Workplane().box(width - 80, depth - 60, plinth + 1, centered=(False, False, False)) \
        .translate((40, 30, 0))
    solid = body.union(base)
    # the gap between the doors and the groove above them, cut 4 mm into the front (y = 0)
    gap = cq.Workplane().box(6, 4, height - plinth - 80, centered=(True, False, False)) \
        .translate((width / 2, 0, plinth + 40))
    groove = cq.Workplane().box(width - 80, 4, 6, centered=(False, False, True)) \
        .translate((40, 0, height - 60))
    solid = solid.cut(gap).cut(groove)
    for x in (width / 2 - 60, width / 2 + 60):
        knob = cq.Workplane("XZ").circle(14).extrude(22).translate((x, 0, plinth + (height - plinth) * 0.62))
        solid = solid.union(knob)
    return _mesh(solid)


def table(width=1600.0, depth=800.0, height=740.0):
    """A table: a top with rounded edges on four square legs joined by aprons."""
    import cadquery as cq

    top_t = 32.0
    top = cq.Workplane().box(width, depth, top_t, centered=(False, False, False)) \
        .translate((0, 0, height - top_t)).edges().fillet(6)
    solid = top
    inset, leg = 60.0, 60.0
    for x in (inset, width - inset - leg):
        for y in (inset, depth - inset - leg):
            post = cq.Workplane().box(leg, leg, height - top_t + 1, centered=(False, False, False)) \
                .translate((x, y, 0)).edges("|Z").fillet(5)
            solid = solid.union(post)
    for y in (inset + 10, depth - inset - 30):
        apron = cq.Workplane().box(width - 2 * inset - 2 * leg + 2, 20, 90, centered=(False, False, False)) \
            .translate((inset + leg - 1, y, height - top_t - 90))
        solid = solid.union(apron)
    return _mesh(solid)


def sofa(width=2000.0, depth=880.0, height=820.0):
    """A sofa: a rounded base, a back, two armrests, two seat cushions."""
    import cadquery as cq

    arm = 180.0
    base = cq.Workplane().box(width, depth, 300, centered=(False, False, False)) \
        .translate((0, 0, 100)).edges().fillet(25)
    back = cq.Workplane().box(width - 2 * arm, 220, height - 380, centered=(False, False, False)) \
        .translate((arm, depth - 220, 380)).edges().fillet(30)
    solid = base.union(back)
    for x in (0.0, width - arm):
        rest = cq.Workplane().box(arm, depth, 320, centered=(False, False, False)) \
            .translate((x, 0, 380)).edges().fillet(40)
        solid = solid.union(rest)
    seat_w = (width - 2 * arm) / 2
    for k in range(2):
        cushion = cq.Workplane().box(seat_w - 10, depth - 230, 120, centered=(False, False, False)) \
            .translate((arm + 5 + k * seat_w, 5, 390)).edges().fillet(35)
        solid = solid.union(cushion)
    for x in (60.0, width - 120.0):
        for y in (60.0, depth - 120.0):
            foot = cq.Workplane().box(60, 60, 101, centered=(False, False, False)).translate((x, y, 0))
            solid = solid.union(foot)
    return _mesh(solid)


def bookcase(width=900.0, depth=320.0, height=1800.0):
    """A bookcase: two sides, top and bottom boards, three shelves, chamfered front edges."""
    import cadquery as cq

    t = 22.0
    board = lambda w, d, h: cq.Workplane().box(w, d, h, centered=(False, False, False))  # noqa: E731
    solid = board(t, depth, height).edges("|Z and <Y").chamfer(3)
    solid = solid.union(board(t, depth, height).translate((width - t, 0, 0)).edges("|Z and <Y").chamfer(3))
    for z in (0.0, height - t):
        solid = solid.union(board(width - 2 * t + 2, depth, t).translate((t - 1, 0, z)))
    for k in range(1, 4):
        z = k * (height - t) / 4
        solid = solid.union(board(width - 2 * t + 2, depth - 20, t).translate((t - 1, 0, z)))
    solid = solid.union(board(width - 2 * t + 2, 8, height - 2 * t + 2).translate((t - 1, depth - 8, t - 1)))
    return _mesh(solid)


FURNITURE = {"sideboard": sideboard, "table": table, "sofa": sofa, "bookcase": bookcase}


@functools.lru_cache(maxsize=None)
def textured(name, texel=TEXEL_MM):
    """A furniture piece with box-mapped UVs (cached per process)."""
    from SARWorkbench.core.uv import box_uvs

    return box_uvs(FURNITURE[name](), texel)


def naive_scale(mesh, axis, factor):
    """Every vertex scaled about the minimum corner along one axis; UVs kept (the baseline)."""
    from SARWorkbench.core import Mesh

    vertices = mesh.vertices.copy()
    lo = vertices[:, axis].min()
    vertices[:, axis] = lo + (vertices[:, axis] - lo) * factor
    return Mesh(vertices, mesh.faces, mesh.uvs)


def pictures(out_dir, size=(640, 480)):
    """Render the before/after pictures; returns the paths written."""
    from SARWorkbench.core import analyze, resize
    from SARWorkbench.ops.render import compose_png, render_png, slab_boxes
    from SARWorkbench.ops.textures import checker_image, wood_image

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    checker = checker_image(512, 4)
    wood = wood_image(512, rings=6)
    written = []

    def sheet(name, mesh, axis, factor, texture, modes, labels, boxes=False, columns=2):
        an = analyze(mesh)
        grown = [None] * 3
        grown[axis] = an.extents[axis] * factor
        results = []
        for mode in modes:
            if mode == "before":
                results.append(mesh)
            elif mode == "naive":
                results.append(naive_scale(mesh, axis, factor))
            else:
                results.append(resize(mesh, an, grown, uv=mode))
        # one camera for all: frame the largest result
        lo = np.min([m.vertices.min(axis=0) for m in results], axis=0)
        hi = np.max([m.vertices.max(axis=0) for m in results], axis=0)
        images = []
        for k, m in enumerate(results):
            extra = slab_boxes(an, axis) if boxes and k == 0 else None
            images.append(render_png(m, texture=texture, size=size, bounds=np.array([lo, hi]),
                                     boxes=extra, up="z"))
        path = out_dir / f"texture-{name}.png"
        compose_png(images, path, labels=labels, columns=columns)
        written.append(path)

    sheet("sofa-checker", textured("sofa", 800.0), 0, 1.6, checker, ["before", "naive", "off", "gradient"],
          ["original 2000 mm", "naive scale to 3200 mm", "SAR, UVs kept: smears", "SAR + UV correction: tiles"])
    sheet("sideboard-wood", textured("sideboard", 600.0), 0, 1.75, wood, ["before", "naive", "off", "gradient"],
          ["original 1200 mm", "naive scale to 2100 mm", "SAR, UVs kept: grain smears",
           "SAR + UV correction: grain repeats"])
    # the paper's rule needs u and v of equal density: a layout with v twice as dense breaks it
    from SARWorkbench.core.uv import box_uvs
    uneven = box_uvs(FURNITURE["table"](), 600.0, scale=(1.0, 2.0))
    sheet("table-paper-vs-gradient", uneven, 1, 1.8, checker, ["before", "paper", "gradient"],
          ["original, v twice as dense as u", "paper's rule: one sF for u and v",
           "gradient: u and v apart"], columns=3)
    return written


def corpus_pictures(out_dir, corpus=None, size=(640, 480), checker=False):
    """Before/after pictures of real textured models from the corpus (the tests' copies when the
    corpus is not beside the checkout); with ``checker`` the models' own UVs carry the test
    texture instead of their wood, which shows what the UVs do far more plainly."""
    from SARWorkbench import io
    from SARWorkbench.core import analyze, resize
    from SARWorkbench.ops.render import compose_png, render_png
    from SARWorkbench.ops.textures import checker_image

    texture = checker_image(512, 4) if checker else None

    corpus = Path(corpus) if corpus else ROOT.parent / "shared" / "corpus" / "sh3d-cc0"
    images, labels = [], []
    for name, factor, title in (("table", 1.6, "table"), ("bedsideTable2", 1.8, "bedside table")):
        source = corpus / "blendswap-cc-0" / name / f"{name}.obj"
        if not source.exists():
            source = ROOT / "tests" / "data" / "corpus" / name / f"{name}.obj"
        asset = io.load(source)
        an = analyze(asset.mesh)
        width = an.extents[0] * factor
        results = [asset.mesh, resize(asset.mesh, an, (width, None, None), uv="off"),
                   resize(asset.mesh, an, (width, None, None))]
        lo = np.min([m.vertices.min(axis=0) for m in results], axis=0)
        hi = np.max([m.vertices.max(axis=0) for m in results], axis=0)
        images += [render_png(asset, mesh=m, size=size, bounds=np.array([lo, hi]), up="y",
                              texture=texture) for m in results]
        what = "texture" if checker else "grain"
        labels += [f"{title}, {an.extents[0]:.0f} cm", f"{width:.0f} cm, UVs kept: {what} smears",
                   f"{width:.0f} cm, UV correction: {what} repeats"]
    path = Path(out_dir) / ("texture-corpus-checker.png" if checker else "texture-corpus.png")
    compose_png(images, path, labels=labels, columns=3)
    return [path]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "docs" / "images"))
    parser.add_argument("--size", default="640x480", help="one picture's size, WxH pixels")
    parser.add_argument("--corpus", default=None)
    args = parser.parse_args(argv)
    size = tuple(int(v) for v in args.size.lower().split("x"))
    paths = pictures(args.out, size) + corpus_pictures(args.out, args.corpus, size) \
        + corpus_pictures(args.out, args.corpus, size, checker=True)
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
