"""An asset whose mesh gained or lost triangles: a row laid out again at its pitch
(:func:`SARWorkbench.core.pitch.pitch_layout`) writes with each copy in its original's part, its
material and its UVs.

The copies' rows are put in their source's part (the parts of an asset are runs of rows), and
each part whose triangles changed gets a copy of its scene geometry with the new triangles.
"""

from dataclasses import replace

import numpy as np

from ..core import Mesh
from .errors import FileError


def asset_with_copies(asset, mesh, vertex_source, face_source):
    """The asset and mesh to write a laid-out mesh with :func:`.writing.save`.

    Parameters
    ----------
    asset : Asset
        What the mesh was resized from.
    mesh : Mesh
        The laid-out mesh.
    vertex_source, face_source : (n',) and (m',) int64
        The asset mesh's vertex and triangle each of its vertices and triangles copies.

    Returns
    -------
    (Asset, Mesh)
        An asset whose parts and scene hold the new rows, and the mesh in their order.
    """
    vertex_source = np.asarray(vertex_source, dtype=np.int64)
    face_source = np.asarray(face_source, dtype=np.int64)
    if asset.plain_glb is not None:
        raise FileError("a row laid out at its pitch is written through a scene: read the GLB without "
                        "output_kind='glb'")
    if not asset.parts:
        return replace(asset, mesh=mesh, scene=None), mesh
    count = len(asset.parts)
    vertex_part = np.full(asset.mesh.num_vertices, count, np.int64)
    face_part = np.full(asset.mesh.num_faces, count, np.int64)
    for k, part in enumerate(asset.parts):
        vertex_part[part.vertices] = k
        face_part[part.faces] = k
    new_vertex_part = vertex_part[vertex_source]
    new_face_part = face_part[face_source]
    vertex_order = np.argsort(new_vertex_part, kind="stable")
    face_order = np.argsort(new_face_part, kind="stable")
    renumber = np.empty(len(vertex_order), np.int64)
    renumber[vertex_order] = np.arange(len(vertex_order))
    faces = renumber[np.asarray(mesh.faces)[face_order]]
    out = Mesh(np.asarray(mesh.vertices)[vertex_order], faces,
               None if mesh.uvs is None else np.asarray(mesh.uvs)[vertex_order])
    vertex_ends = np.searchsorted(new_vertex_part[vertex_order], np.arange(count + 1))
    face_ends = np.searchsorted(new_face_part[face_order], np.arange(count + 1))
    import trimesh

    scene = trimesh.Scene(base_frame=asset.scene.graph.base_frame)
    scene.metadata.update(asset.scene.metadata)
    parts = []
    for k, part in enumerate(asset.parts):
        rows = slice(int(vertex_ends[k]), int(vertex_ends[k + 1]))
        triangles = slice(int(face_ends[k]), int(face_ends[k + 1]))
        source = asset.scene.geometry[part.geometry]
        name = f"{part.geometry}_{part.name}" if part.geometry in scene.geometry else part.geometry
        changed = (rows.stop - rows.start != part.vertices.stop - part.vertices.start
                   or triangles.stop - triangles.start != part.faces.stop - part.faces.start)
        geometry = source.copy()
        if changed:
            # its rows are its own: the new triangles in the part's numbering
            geometry = trimesh.Trimesh(np.asarray(out.vertices[rows]), faces[triangles] - rows.start,
                                       visual=_visual(source, out, rows), process=False)
        scene.add_geometry(geometry, geom_name=name, node_name=f"{part.name}__laidout")
        parts.append(replace(part, geometry=name, vertices=rows, faces=triangles))
    return replace(asset, mesh=out, scene=scene, parts=parts), out


def _visual(source, mesh, rows):
    """The source geometry's material with the new rows' UVs (a texture), or its colour."""
    import trimesh

    visual = getattr(source, "visual", None)
    material = getattr(visual, "material", None)
    if material is not None:
        uv = None if mesh.uvs is None else np.asarray(mesh.uvs[rows])
        return trimesh.visual.TextureVisuals(uv=uv, material=material)
    return None
