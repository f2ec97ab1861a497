"""Test shapes built with real cadquery and trimesh, cached per process."""

import functools

import numpy as np

from SARWorkbench.core import Mesh


@functools.lru_cache(maxsize=None)
def rounded_box(width=100.0, depth=50.0, height=30.0, radius=5.0, tolerance=0.05):
    """A box with every edge rounded, tessellated and welded: watertight, mm."""
    import cadquery as cq
    from SARWorkbench.io.step import tessellate

    solid = cq.Workplane().box(width, depth, height).edges().fillet(radius)
    vertices, faces = tessellate(solid.val().wrapped, tolerance, 0.2)
    return Mesh(vertices, faces)


@functools.lru_cache(maxsize=None)
def bench(width=1200.0, depth=400.0, height=450.0):
    """A bench: a rounded seat board on four square legs, fused into one solid."""
    import cadquery as cq
    from SARWorkbench.io.step import tessellate

    seat = cq.Workplane().box(width, depth, 40).edges().fillet(8).translate((0, 0, height - 20))
    leg = cq.Workplane().box(50, 50, height - 40).edges("|Z").fillet(6)
    solid = seat
    for sx in (-1, 1):
        for sy in (-1, 1):
            solid = solid.union(leg.translate((sx * (width / 2 - 80), sy * (depth / 2 - 60), (height - 40) / 2)))
    vertices, faces = tessellate(solid.val().wrapped, 0.1, 0.2)
    return Mesh(vertices, faces)


def box_with_knob():
    """A cabinet-like box with a small separate knob on its front (two components)."""
    import trimesh

    body = trimesh.creation.box(extents=(600, 400, 700))
    knob = trimesh.creation.icosphere(subdivisions=2, radius=15)
    knob.apply_translation((100, -200 - 12, 100))
    both = trimesh.util.concatenate([body, knob])
    return Mesh(both.vertices, both.faces)


def rotated(mesh, degrees, axis=(0, 0, 1)):
    """The mesh turned about an axis through the origin."""
    import trimesh

    matrix = trimesh.transformations.rotation_matrix(np.radians(degrees), axis)[:3, :3]
    return Mesh(mesh.vertices @ matrix.T, mesh.faces)


def stepped_bar():
    """A bar along x with a step: a long slab, a short slab, and chamfered transitions."""
    import trimesh

    # profile along x (x, half-height): flat 0..100, chamfer to 120, flat 120..135 (short), chamfer
    xs = np.array([0, 100, 110, 125, 135, 300.0])
    hs = np.array([10, 10, 14, 14, 10, 10.0])
    rings = []
    for x, h in zip(xs, hs):
        rings.append([(x, -h, -h), (x, h, -h), (x, h, h), (x, -h, h)])
    rings = np.array(rings).reshape(-1, 3)
    faces = []
    for k in range(len(xs) - 1):
        for j in range(4):
            a, b = 4 * k + j, 4 * k + (j + 1) % 4
            c, d = a + 4, b + 4
            faces += [(a, c, b), (b, c, d)]
    faces += [(0, 1, 2), (0, 2, 3)]
    n = 4 * (len(xs) - 1)
    faces += [(n, n + 2, n + 1), (n, n + 3, n + 2)]
    mesh = trimesh.Trimesh(rings, faces, process=False)
    trimesh.repair.fix_normals(mesh)
    return Mesh(mesh.vertices, mesh.faces)


def pillow(size, centre, p=3.0, subdivisions=4):
    """A soft cushion: the superellipsoid |x/a|^p + |y/b|^p + |z/c|^p = 1 (p = 2 an ellipsoid,
    larger p boxier), no face of it flat."""
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=subdivisions)
    direction = np.asarray(sphere.vertices)
    half = np.asarray(size, dtype=np.float64) / 2.0
    radius = (np.abs(direction / half) ** p).sum(axis=1) ** (-1.0 / p)
    return trimesh.Trimesh(direction * radius[:, None] + centre, sphere.faces, process=False)


@functools.lru_cache(maxsize=None)
def soft_sofa(width=2000.0, cushions=3):
    """A sofa as soft furniture is modelled: a rounded base and two rounded arms (cadquery),
    seat and back cushions that are soft all over, four turned feet; every piece a separate
    component, the cushions side by side touching. mm, z up, x the width.

    Returns
    -------
    mesh : Mesh
    pieces : dict of str to (k,) int
        Each piece's vertices ("base", "arm0", "arm1", "seat0".., "back0".., "foot0"..).
    """
    import cadquery as cq
    import trimesh
    from SARWorkbench.io.step import tessellate

    def rounded(size, centre, radius):
        solid = cq.Workplane().box(*size).edges().fillet(radius).translate(centre)
        vertices, faces = tessellate(solid.val().wrapped, 0.1, 0.2)
        return trimesh.Trimesh(vertices, faces, process=False)

    arm, depth = 200.0, 900.0
    inner = width - 2 * arm
    pieces = {"base": rounded((inner, depth, 250), (0, 0, 225), 30)}
    for k, side in enumerate((-1, 1)):
        pieces[f"arm{k}"] = rounded((arm, depth, 650), (side * (inner + arm) / 2, 0, 425), 60)
    step = inner / cushions
    for k in range(cushions):
        x = -inner / 2 + step * (k + 0.5)
        pieces[f"seat{k}"] = pillow((step, depth - 150, 180), (x, 60, 440))
        pieces[f"back{k}"] = pillow((step, 180, 450), (x, -depth / 2 + 110, 650))
    for k, (sx, sy) in enumerate(((-1, -1), (-1, 1), (1, -1), (1, 1))):
        foot = trimesh.creation.cylinder(radius=25, height=100, sections=24)
        foot.apply_translation((sx * (width / 2 - 80), sy * (depth / 2 - 80), 50))
        pieces[f"foot{k}"] = foot
    whole = trimesh.util.concatenate(list(pieces.values()))
    start, index = 0, {}
    for name, piece in pieces.items():
        index[name] = np.arange(start, start + len(piece.vertices))
        start += len(piece.vertices)
    return Mesh(whole.vertices, whole.faces), index


@functools.lru_cache(maxsize=None)
def sofa_with_pillows(width=2000.0):
    """:func:`soft_sofa` with two throw pillows lying loose on its seat cushions, leaning on
    the back cushions, each a separate component. mm, z up.

    Returns
    -------
    mesh : Mesh
    pieces : dict of str to (k,) int
        As :func:`soft_sofa`'s, with "pillow0" and "pillow1".
    """
    import trimesh

    sofa, pieces = soft_sofa(width)
    depth, inner = 900.0, width - 400.0
    seat_top, back_front = 440.0 + 90.0, -depth / 2 + 110 + 90.0
    extra = [pillow((420.0, 140.0, 420.0), (side * (inner / 2 - 300.0), back_front + 70.0, seat_top + 210.0))
             for side in (-1, 1)]
    whole = trimesh.util.concatenate([trimesh.Trimesh(sofa.vertices, sofa.faces, process=False), *extra])
    index = dict(pieces)
    start = sofa.num_vertices
    for k, piece in enumerate(extra):
        index[f"pillow{k}"] = np.arange(start, start + len(piece.vertices))
        start += len(piece.vertices)
    return Mesh(whole.vertices, whole.faces), index
