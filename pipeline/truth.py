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
    return np.vstack([vertices[np.unique(faces)], points])


def surface_distance(points, vertices, faces):
    """Exact distance (mm) of each point to a triangle mesh's surface.

    VTK's implicit poly-data distance (a cell locator and the closest point on each nearby
    triangle, in C++): about a second for 300k points.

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
    from vtk.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray, vtk_to_numpy

    faces = np.asarray(faces, dtype=np.int64)
    vtk_points = vtk.vtkPoints()
    vtk_points.SetData(numpy_to_vtk(np.ascontiguousarray(vertices, dtype=np.float64), deep=True))
    cells = vtk.vtkCellArray()
    cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(faces) + 1, 3, dtype=np.int64), deep=True),
                  numpy_to_vtkIdTypeArray(faces.ravel().copy(), deep=True))
    surface = vtk.vtkPolyData()
    surface.SetPoints(vtk_points)
    surface.SetPolys(cells)
    distance = vtk.vtkImplicitPolyDataDistance()
    distance.SetInput(surface)
    out = vtk.vtkDoubleArray()
    distance.FunctionValue(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True), out)
    return np.abs(vtk_to_numpy(out))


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
    a_to_b = surface_distance(sample_surface(va, mesh_a.faces, samples, seed), vb, mesh_b.faces)
    b_to_a = surface_distance(sample_surface(vb, mesh_b.faces, samples, seed + 1), va, mesh_a.faces)
    return float(max(a_to_b.max(), b_to_a.max()))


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
