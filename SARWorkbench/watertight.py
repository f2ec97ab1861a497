"""Watertightness checks with manifold3d: what manufacturing export and the catalogue rely on."""

import numpy as np

from .core.components import connected_components, weld


def check_mesh(mesh):
    """Ask manifold3d whether a mesh is a closed, consistently oriented solid.

    Vertices at the same position are welded first: files split them at UV seams and normals,
    which says nothing about whether the surface is closed.

    Parameters
    ----------
    mesh : SARWorkbench.core.Mesh

    Returns
    -------
    dict
        ``is_watertight`` (bool), ``status`` (manifold3d's word for what is wrong, "NoError" when
        fine), ``volume`` (cubic units, None unless watertight), ``genus`` (None unless
        watertight), ``num_parts`` (connected components), ``num_triangles``.
    """
    import manifold3d

    ids = weld(mesh.vertices)
    points = np.zeros((ids.max() + 1, 3)) if len(ids) else np.zeros((0, 3))
    points[ids] = mesh.vertices
    faces = ids[mesh.faces]
    labels = connected_components(faces, len(points))
    used = np.unique(faces)
    num_parts = len(np.unique(labels[used])) if len(used) else 0
    solid = manifold3d.Manifold(manifold3d.Mesh(
        vert_properties=points.astype(np.float32), tri_verts=faces.astype(np.uint32)))
    status = solid.status()
    name = getattr(status, "name", str(status).split(".")[-1])
    ok = name == "NoError" and not solid.is_empty()
    return {
        "is_watertight": bool(ok),
        "status": name if not (name == "NoError" and solid.is_empty()) else "Empty",
        "volume": float(solid.volume()) if ok else None,
        "genus": int(solid.genus()) if ok else None,
        "num_parts": int(num_parts),
        "num_triangles": int(mesh.num_faces),
    }
