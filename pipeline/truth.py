"""Ground truth: a family resized versus the family rebuilt at the target size.

A family rebuilt at new overall sizes is what a designer would have drawn; resizing its base
build should reproduce it. The error is the symmetric Hausdorff distance between the two
surfaces after aligning their bounding boxes' minimum corners (DESIGN.md). Three ways to resize
are compared: SAR with the product's defaults, the paper's rule (every slab stretches,
``short_run=0``) and naive scaling.
"""

import numpy as np

from . import tol

#: The resize methods compared, in table order.
METHODS = ("sar", "paper", "naive")


def sample_surface(vertices, faces, count, seed=0):
    """Every vertex of a triangle mesh plus ``count`` area-weighted random points on it.

    Returns
    -------
    (k, 3) float
    """
    return _sample_surface(vertices, faces, count, seed)[0]


def _sample_surface(vertices, faces, count, seed=0):
    """:func:`sample_surface`'s points and, for each, a triangle it lies on.

    Returns
    -------
    points : (k, 3) float
    on_face : (k,) int64
        Index into ``faces`` of a triangle holding each point (for a vertex, one that uses it).
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    corners = vertices[faces]
    area = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]), axis=1)
    rng = np.random.default_rng(seed)
    chosen = rng.choice(len(faces), size=count, p=area / area.sum())
    s, r2 = np.sqrt(rng.random(count)), rng.random(count)
    # uniform on a triangle: (1 - sqrt r1) a + sqrt r1 (1 - r2) b + sqrt r1 r2 c
    a, b, c = corners[chosen, 0], corners[chosen, 1], corners[chosen, 2]
    points = (1 - s)[:, None] * a + (s * (1 - r2))[:, None] * b + (s * r2)[:, None] * c
    used, first_use = np.unique(faces.ravel(), return_index=True)
    return np.vstack([vertices[used], points]), np.concatenate([first_use // 3, chosen])


def surface_distance(points, vertices, faces):
    """Exact distance (mm) of each point to a triangle mesh's surface.

    VTK's implicit poly-data distance (a cell locator and the closest point on each nearby
    triangle, in C++): 20-40 us a point on a sofa (its long fillet slivers fill many cells).

    Parameters
    ----------
    points : (n, 3) float
    vertices : (v, 3) float
    faces : (m, 3) int

    Returns
    -------
    (n,) float
    """
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk, vtk_to_numpy

    distance = vtk.vtkImplicitPolyDataDistance()
    distance.SetInput(_vtk_surface(vertices, faces))
    out = vtk.vtkDoubleArray()
    distance.FunctionValue(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True), out)
    return np.abs(vtk_to_numpy(out)).reshape(-1)


def _vtk_surface(vertices, faces):
    """A triangle mesh as VTK poly data."""
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray

    faces = np.asarray(faces, dtype=np.int64)
    vtk_points = vtk.vtkPoints()
    vtk_points.SetData(numpy_to_vtk(np.ascontiguousarray(vertices, dtype=np.float64), deep=True))
    cells = vtk.vtkCellArray()
    cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(faces) + 1, 3, dtype=np.int64), deep=True),
                  numpy_to_vtkIdTypeArray(faces.ravel().copy(), deep=True))
    surface = vtk.vtkPolyData()
    surface.SetPoints(vtk_points)
    surface.SetPolys(cells)
    return surface


def point_triangle_distance(points, triangles):
    """Exact distance (mm) of each point to the triangle on its row (Ericson's closest point,
    by Voronoi region of the triangle's corners and edges).

    Parameters
    ----------
    points : (n, 3) float
    triangles : (n, 3, 3) float
        Corners of one triangle per point.

    Returns
    -------
    (n,) float
        Never below the true distance where the triangle has no area: its corners and edges
        answer, and inf where the interior's formula is all that is left (a division by zero).
    """
    p = np.asarray(points, dtype=np.float64)
    a, b, c = (np.asarray(triangles, dtype=np.float64)[:, k] for k in range(3))
    ab, ac, ap, bp, cp = b - a, c - a, p - a, p - b, p - c
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        # interior first; each region test below overrides it where it holds (Ericson's order
        # reversed, so the first test that holds in his order wins)
        denominator = va + vb + vc
        closest = a + ab * (vb / denominator)[:, None] + ac * (vc / denominator)[:, None]
        on_bc = (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)
        closest[on_bc] = (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))[:, None])[on_bc]
        on_ac = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        closest[on_ac] = (a + ac * (d2 / (d2 - d6))[:, None])[on_ac]
        at_c = (d6 >= 0) & (d5 <= d6)
        closest[at_c] = c[at_c]
        on_ab = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        closest[on_ab] = (a + ab * (d1 / (d1 - d3))[:, None])[on_ab]
        at_b = (d3 >= 0) & (d4 <= d3)
        closest[at_b] = b[at_b]
        at_a = (d1 <= 0) & (d2 <= 0)
        closest[at_a] = a[at_a]
    out = np.linalg.norm(p - closest, axis=1)
    return np.where(np.isfinite(out), out, np.inf)


#: Nearest guides (points on the other surface, with the triangle each lies on) whose
#: triangles bound a probe's distance from above. A probe's closest triangle is usually among
#: them, and then the bound is its exact distance; more guides cost more than they save (on
#: the sofa variants: 0.7-1.0 s a check with one, 1.6-1.9 s with four).
NUM_GUIDES = 1

#: Relative slack on the bounds: numpy's and VTK's closest-point arithmetic differ in rounding
#: (about 1e-15 relative), and the slack keeps a probe whose bound rounds low in the search.
BOUND_SLACK = 1e-9


def max_surface_distance(points, vertices, faces, guides, guide_faces):
    """The largest exact distance (mm) of points to a mesh's surface: what
    ``surface_distance(points, vertices, faces).max()`` gives, with the exact search for few
    points and only near them.

    Each point's distance is bounded from above by its exact distance to a few triangles: those
    of the guides nearest it (points on the mesh with the triangle each lies on, e.g. the
    mesh's own probes). A point whose bound cannot beat the largest distance found needs no
    search; for the others VTK's static cell locator finds the closest triangle within the
    bound (a small sphere: the full search is 20-40 us a point on a mesh of long slivers).

    Parameters
    ----------
    points : (n, 3) float
    vertices : (v, 3) float
    faces : (m, 3) int
    guides : (g, 3) float
        Points on the mesh's surface.
    guide_faces : (g,) int
        The triangle (row of faces) each guide lies on.

    Returns
    -------
    float
    """
    import vtk
    from scipy.spatial import cKDTree

    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    guide_faces = np.asarray(guide_faces, dtype=np.int64)
    if not len(points) or not len(guide_faces):
        raise ValueError(f"max_surface_distance needs points and guides, got {len(points)} points "
                         f"and {len(guide_faces)} guides")
    num_guides = min(NUM_GUIDES, len(guide_faces))
    _, nearest = cKDTree(guides).query(points, k=num_guides)
    bound = np.full(len(points), np.inf)
    for column in guide_faces[nearest.reshape(len(points), num_guides)].T:
        bound = np.minimum(bound, point_triangle_distance(points, vertices[faces[column]]))

    locator = vtk.vtkStaticCellLocator()
    locator.SetDataSet(_vtk_surface(vertices, faces))
    locator.BuildLocator()
    cell, closest = vtk.vtkGenericCell(), [0.0, 0.0, 0.0]
    cell_id, sub_id, distance2, inside = vtk.reference(0), vtk.reference(0), vtk.reference(0.0), vtk.reference(0)

    def exact(k):
        radius = bound[k] * (1 + BOUND_SLACK) if np.isfinite(bound[k]) else 0.0
        found = radius > 0 and locator.FindClosestPointWithinRadius(points[k], radius, closest, cell, cell_id,
                                                                      sub_id, distance2, inside)
        if not found:  # no bound, or one that rounded low: the full search
            locator.FindClosestPoint(points[k], closest, cell, cell_id, sub_id, distance2)
        return np.sqrt(distance2.get())

    largest = 0.0
    for k in np.argsort(-bound, kind="stable"):  # loosest bounds first: the largest comes early
        if bound[k] <= largest * (1 - BOUND_SLACK):
            break  # this point and all after it are no farther than the largest found
        largest = max(largest, exact(k))
    return float(largest)


def hausdorff(mesh_a, mesh_b, samples=tol.HAUSDORFF_SAMPLES, align=True, seed=0):
    """Symmetric Hausdorff distance between two meshes' surfaces (mm).

    Each surface is probed at its vertices and ``samples`` random points; each probe's
    distance to the other surface is exact.

    Parameters
    ----------
    mesh_a, mesh_b : core Mesh (or anything with ``vertices`` and ``faces``)
    samples : int
    align : bool
        Move each mesh so its bounding box's minimum corner is the origin first (DESIGN.md).
    seed : int
        Seed of the random probes: the same inputs give the same figure.

    Returns
    -------
    float
    """
    va, vb = np.asarray(mesh_a.vertices, np.float64), np.asarray(mesh_b.vertices, np.float64)
    if align:
        va = va - va[np.unique(mesh_a.faces)].min(axis=0)
        vb = vb - vb[np.unique(mesh_b.faces)].min(axis=0)
    probes_a, on_a = _sample_surface(va, mesh_a.faces, samples, seed)
    probes_b, on_b = _sample_surface(vb, mesh_b.faces, samples, seed + 1)
    # each surface's probes guide the search for the other's: see max_surface_distance
    a_to_b = max_surface_distance(probes_a, vb, mesh_b.faces, probes_b, on_b)
    b_to_a = max_surface_distance(probes_b, va, mesh_a.faces, probes_a, on_a)
    return float(max(a_to_b, b_to_a))


def naive_resize(mesh, size):
    """Scale a mesh about its minimum corner to the target extents (the baseline)."""
    used = np.unique(mesh.faces)
    lo = mesh.vertices[used].min(axis=0)
    extent = mesh.vertices[used].max(axis=0) - lo
    target = np.array([e if s is None else s for e, s in zip(extent, size)], dtype=np.float64)
    return mesh.replace(vertices=lo + (mesh.vertices - lo) * (target / extent))


def resize_with(method, mesh, size, analysis=None):
    """Resize a mesh to size by "sar", "paper" or "naive"; an analysis can be reused for sar."""
    from SARWorkbench.core import analyze, resize

    if method == "naive":
        return naive_resize(mesh, size)
    if method == "paper":
        an = analyze(mesh, short_run=0.0, strategies=(), fold_check=False)
    elif method == "sar":
        an = analysis if analysis is not None else analyze(mesh)
    else:
        raise ValueError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")
    return resize(mesh, an, size, anchor="min")


def deviation_from_truth(resized, family, parameters, samples=tol.HAUSDORFF_SAMPLES):
    """Hausdorff distance (mm) between a resized mesh and the family rebuilt with parameters."""
    from .build import build, tessellate

    truth = tessellate(build(family, parameters))
    return hausdorff(resized, truth, samples)


def ground_truth(family, targets, form=None, methods=METHODS, samples=tol.HAUSDORFF_SAMPLES):
    """Deviation of each method from the rebuilt family, for several target sizes.

    Parameters
    ----------
    family : str or Family
    targets : sequence of dict
        Sizes to reach, e.g. ``{"width": 2400}``; missing sizes keep the base's.
    form : dict, optional
        Parameters other than the sizes, for base and truth alike (defaults otherwise).
    methods : sequence of str

    Returns
    -------
    list of dict
        Per target: ``target`` (the dict), ``size`` (3 floats), and one deviation in mm per
        method name.
    """
    from SARWorkbench.core import analyze

    from .build import build, get_family, tessellate
    from .params import SIZE_NAMES

    family = get_family(family)
    form = {k: v for k, v in (form or {}).items() if k not in SIZE_NAMES}
    base = tessellate(build(family, form))
    analysis = analyze(base)
    rows = []
    for target in targets:
        values = family.resolve({**form, **target})
        size = [values[name] for name in SIZE_NAMES]
        truth = tessellate(family.build(values))
        row = {"target": dict(target), "size": size, "stages": _stages(analysis, size)}
        for method in methods:
            resized = resize_with(method, base, size, analysis if method == "sar" else None)
            row[method] = hausdorff(resized, truth, samples)
        rows.append(row)
    return rows


def _stages(analysis, size):
    """Per axis, which part of the map a size uses: "keep", "grow", "shrink" or "deep" (a shrink
    past the clean runs, into the second stage)."""
    out = []
    for axis, target in zip(analysis.axes, size):
        delta = target - axis.extent
        if abs(delta) <= 1e-9 * axis.extent:
            out.append("keep")
        elif delta > 0:
            out.append("grow")
        else:
            out.append("deep" if axis.deep_from is not None and delta < axis.deep_from else "shrink")
    return out


#: Named dimensions the families rebuild: (family, parameter and dimension name). Rebuilt at
#: another value with the overall height changed by as much, only the legs change.
DIMENSION_FAMILIES = (("chair", "seat_height"), ("settee", "seat_height"), ("bed", "sleeping_height"))


def dimension_truth(family, name, values, samples=tol.HAUSDORFF_SAMPLES):
    """Deviation of a resize by a named dimension from the family rebuilt with it.

    The base build is resized with ``dims={name: value}`` (the analysis finds the dimension);
    the truth is the family rebuilt with that parameter and the overall height changed by the
    same amount.

    Returns
    -------
    list of dict
        Per value: ``value``, ``change`` (mm), ``sar`` (Hausdorff distance, mm), ``share`` (of
        the change) and the ``found`` length of the dimension in the base.
    """
    from SARWorkbench.core import analyze, resize

    from .build import build, get_family, tessellate

    family = get_family(family)
    base = tessellate(build(family, {}))
    analysis = analyze(base)
    found = analysis.dimension(name)
    default = family.parameter(name).default
    height = family.parameter("height").default
    rows = []
    for value in values:
        change = value - default
        resized = resize(base, analysis, dims={name: found.length + change})
        truth = tessellate(family.build(family.resolve({name: value, "height": height + change})))
        error = hausdorff(resized, truth, samples)
        rows.append({"value": value, "change": change, "sar": error, "share": error / abs(change),
                     "found": found.length, "naive": hausdorff(naive_resize(base, [None, None, height + change]),
                                                               truth, samples)})
    return rows
