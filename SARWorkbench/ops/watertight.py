"""Watertightness checks: what manufacturing export and the catalogue rely on.

A mesh is watertight here when manifold3d accepts it *and* the readers a workshop uses would
too: trimesh (``is_watertight`` after its default vertex merge) and FreeCAD's Mesh (``isSolid``,
``hasNonManifolds``) count every edge of every triangle, including the triangles manifold3d
quietly collapses, and lib3mf refuses a triangle with a repeated corner outright. So the check
is at least as strict as each of them, and says what each would say where they differ.
"""

import numpy as np

from ..core import Mesh, tol
from ..core.components import connected_components
from ..io.topology import edge_use, welded


def check_mesh(mesh):
    """Ask manifold3d and count edges whether a mesh is a closed, consistently oriented solid.

    Vertices at the same position are welded first: files split them at UV seams and normals,
    which says nothing about whether the surface is closed.

    Parameters
    ----------
    mesh : SARWorkbench.core.Mesh

    Returns
    -------
    dict
        ``is_watertight`` (bool: manifold3d accepts it and no edge, corner or duplicate is
        wrong), ``status`` ("NoError" when fine, else manifold3d's word, or "DegenerateTriangles"
        / "DuplicateTriangles" where only the edge count finds fault), ``volume`` (cubic units,
        None unless watertight), ``genus`` (None unless watertight), ``num_parts`` (connected
        components), ``num_triangles``, ``topology`` (the counts of
        :func:`SARWorkbench.io.topology.edge_use`), ``manifold3d`` (its status alone) and
        ``readers`` (what trimesh and FreeCAD would say: ``{"trimesh": {"is_watertight",
        "is_winding_consistent"}, "freecad": {"isSolid", "hasNonManifolds"}}``), and ``notes``
        (one line per reader that disagrees with manifold3d, empty when they all agree).
    """
    points, faces, _ = welded(mesh.vertices, mesh.faces)
    return _report(points, faces, _num_parts(points, faces), edge_use(faces), int(mesh.num_faces))


class ResizedMeshChecker:
    """:func:`check_mesh` for many resizes of one mesh (a catalogue's variants), at the cost of
    the weld and manifold3d's check.

    A resize moves vertices and keeps the triangles, so the edge counts and the parts (what
    costs most of :func:`check_mesh` after manifold3d) are the base's whenever the variant's
    vertices weld into the same positions as the base's did: the weld of each variant is
    compared with the base's, and a variant whose weld differs (two positions came together)
    or whose triangles differ gets the full :func:`check_mesh`. manifold3d always checks the
    variant's own coordinates.

    Parameters
    ----------
    mesh : SARWorkbench.core.Mesh
        The base mesh.

    Attributes
    ----------
    report : dict
        :func:`check_mesh` of the base.
    num_full_checks : int
        Resizes that needed the full check.
    """

    def __init__(self, mesh):
        points, faces, ids = welded(mesh.vertices, mesh.faces)
        self._source_faces = np.asarray(mesh.faces)
        self._ids = ids
        self._topology = edge_use(faces)
        self._num_parts = _num_parts(points, faces)
        self.num_full_checks = 0
        self.report = _report(points, faces, self._num_parts, self._topology, int(mesh.num_faces))

    def check(self, mesh):
        """:func:`check_mesh` of a resize of the base (its triangles, its vertices moved)."""
        faces = np.asarray(mesh.faces)
        if faces is not self._source_faces and not np.array_equal(faces, self._source_faces):
            self.num_full_checks += 1
            return check_mesh(mesh)
        points, welded_faces, ids = welded(mesh.vertices, faces)
        if not np.array_equal(ids, self._ids):  # the same ids: the same positions shared
            self.num_full_checks += 1
            return check_mesh(mesh)
        return _report(points, welded_faces, self._num_parts, self._topology, int(mesh.num_faces))


def _num_parts(points, faces):
    labels = connected_components(faces, len(points))
    used = np.unique(faces)
    return len(np.unique(labels[used])) if len(used) else 0


def _report(points, faces, num_parts, topology, num_triangles):
    """:func:`check_mesh`'s report from the welded mesh and what its triangles alone decide."""
    import manifold3d

    solid = manifold3d.Manifold(manifold3d.Mesh(
        vert_properties=points.astype(np.float32), tri_verts=faces.astype(np.uint32)))
    status = solid.status()
    name = getattr(status, "name", str(status).split(".")[-1])
    manifold_ok = name == "NoError" and not solid.is_empty()
    manifold_word = name if not (name == "NoError" and solid.is_empty()) else "Empty"

    open_edges = topology["num_boundary_edges"] + topology["num_nonmanifold_edges"]
    readers = {
        # trimesh: every edge in exactly two faces (the degenerate ones' edges included)
        "trimesh": {"is_watertight": bool(len(faces)) and open_edges == 0,
                    "is_winding_consistent": topology["num_misoriented_edges"] == 0},
        # FreeCAD Mesh: isSolid wants every edge between exactly two facets (checked on 0.20.2:
        # an edge of three or four facets makes it False too), hasNonManifolds three or more
        "freecad": {"isSolid": bool(len(faces)) and open_edges == 0,
                    "hasNonManifolds": topology["num_nonmanifold_edges"] > 0},
    }
    edges_ok = open_edges == 0 and topology["num_misoriented_edges"] == 0
    clean = topology["num_repeated_corner_faces"] == 0 and topology["num_duplicate_faces"] == 0
    ok = manifold_ok and edges_ok and clean
    if not manifold_ok:
        word = manifold_word
    elif topology["num_repeated_corner_faces"]:
        word = "DegenerateTriangles"
    elif topology["num_duplicate_faces"]:
        word = "DuplicateTriangles"
    elif not edges_ok:
        word = "NotManifold"
    else:
        word = "NoError"
    return {
        "is_watertight": bool(ok),
        "status": word,
        "volume": float(solid.volume()) if ok else None,
        "genus": int(solid.genus()) if ok else None,
        "num_parts": int(num_parts),
        "num_triangles": int(num_triangles),
        "topology": dict(topology),
        "manifold3d": manifold_word,
        "readers": readers,
        "notes": _disagreements(manifold_ok, readers, topology),
    }


def _disagreements(manifold_ok, readers, topology):
    """One line per reader whose verdict differs from manifold3d's, saying why."""
    why = []
    if topology["num_repeated_corner_faces"]:
        why.append(f"{topology['num_repeated_corner_faces']} triangle(s) with a repeated corner")
    if topology["num_duplicate_faces"]:
        why.append(f"{topology['num_duplicate_faces']} duplicate triangle(s)")
    if topology["num_nonmanifold_edges"]:
        why.append(f"{topology['num_nonmanifold_edges']} edge(s) shared by three or more triangles")
    if topology["num_boundary_edges"]:
        why.append(f"{topology['num_boundary_edges']} open edge(s)")
    reason = ", ".join(why) or "edge counts"
    notes = []
    trimesh_ok = readers["trimesh"]["is_watertight"] and readers["trimesh"]["is_winding_consistent"]
    freecad_ok = readers["freecad"]["isSolid"] and not readers["freecad"]["hasNonManifolds"]
    if trimesh_ok != manifold_ok:
        notes.append(f"trimesh would call it {'watertight' if trimesh_ok else 'not watertight'}, "
                     f"manifold3d {'accepts' if manifold_ok else 'refuses'} it ({reason})")
    if freecad_ok != manifold_ok:
        notes.append(f"FreeCAD's Mesh would say isSolid {readers['freecad']['isSolid']}, hasNonManifolds "
                     f"{readers['freecad']['hasNonManifolds']}; manifold3d "
                     f"{'accepts' if manifold_ok else 'refuses'} it ({reason})")
    if topology["num_repeated_corner_faces"] and manifold_ok:
        notes.append("lib3mf refuses triangles with a repeated corner (Invalid Model Coordinate Indices)")
    return notes


def _shells(points, faces):
    """The connected shells of a welded mesh as manifold3d solids, and their labels per face."""
    import manifold3d

    labels = connected_components(faces, len(points))
    face_label = labels[faces[:, 0]]
    solids = []
    for label in np.unique(face_label):
        own = faces[face_label == label]
        used = np.unique(own)
        renumber = np.full(len(points), -1, dtype=np.int64)
        renumber[used] = np.arange(len(used))
        solids.append(manifold3d.Manifold(manifold3d.Mesh(
            vert_properties=points[used].astype(np.float32), tri_verts=renumber[own].astype(np.uint32))))
    return solids


def shell_contacts(mesh):
    """Which separate shells of a mesh touch or overlap: what a union (OpenSCAD's CGAL, a
    slicer's) must resolve, and where CGAL's exact union of coplanar faces has failed.

    Parameters
    ----------
    mesh : SARWorkbench.core.Mesh

    Returns
    -------
    dict
        ``num_shells``; ``touching`` and ``overlapping``: lists of ``(i, j)`` shell pairs (in
        order of first triangle); ``overlap_volume`` (cube of the mesh's unit, summed over the
        overlapping pairs); ``valid``: False when a shell is not closed (nothing is decided).
    """
    points, faces, _ = welded(mesh.vertices, mesh.faces)
    solids = _shells(points, faces) if len(faces) else []
    out = {"num_shells": len(solids), "touching": [], "overlapping": [], "overlap_volume": 0.0,
           "valid": all(s.status().name == "NoError" and not s.is_empty() for s in solids)}
    if len(solids) < 2 or not out["valid"]:
        return out
    reach = tol.SHELL_CONTACT * float(np.linalg.norm(np.ptp(points[np.unique(faces)], axis=0)))
    boxes = np.array([np.asarray(s.bounding_box()).reshape(2, 3) for s in solids])  # (k, 2, 3)
    lo, hi = boxes[:, 0] - reach, boxes[:, 1] + reach
    near = np.all((lo[:, None, :] <= hi[None, :, :]) & (lo[None, :, :] <= hi[:, None, :]), axis=2)
    volumes = [s.volume() for s in solids]
    for i, j in zip(*np.nonzero(np.triu(near, k=1))):
        a, b = solids[i], solids[j]
        if a.min_gap(b, 2.0 * reach) > reach:
            continue
        common = (a ^ b).volume()
        if common > tol.SHELL_OVERLAP * min(volumes[i], volumes[j]):
            out["overlapping"].append((int(i), int(j)))
            out["overlap_volume"] += float(common)
        else:
            out["touching"].append((int(i), int(j)))
    return out


def union_mesh(mesh):
    """The mesh's shells joined into one solid where they touch or overlap (manifold3d's union).

    Parameters
    ----------
    mesh : SARWorkbench.core.Mesh
        Closed shells.

    Returns
    -------
    SARWorkbench.core.Mesh
        In the same unit; without UVs (the union makes new triangles).

    Raises
    ------
    ValueError
        When a shell is not closed (manifold3d cannot take it): the message says which.
    """
    import manifold3d

    points, faces, _ = welded(mesh.vertices, mesh.faces)
    solids = _shells(points, faces)
    for k, solid in enumerate(solids):
        if solid.status().name != "NoError" or solid.is_empty():
            raise ValueError(f"shell {k + 1} of {len(solids)} is not a closed solid ({solid.status().name}): "
                             "nothing to join")
    joined = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add) if len(solids) > 1 else solids[0]
    result = joined.to_mesh()
    return Mesh(np.asarray(result.vert_properties, dtype=np.float64)[:, :3],
                np.asarray(result.tri_verts, dtype=np.int64))
