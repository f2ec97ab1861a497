"""Whether a result is closed: the solids' shells, and a mesh by manifold3d where FreeCAD's Python
can import it, else by FreeCAD's own mesh checks."""


def shape_is_closed(shape):
    """Solids with closed shells only (validity is checked by the resize itself)."""
    solids = shape.Solids
    return bool(solids) and all(sh.isClosed() for s in solids for sh in s.Shells)


def shape_is_watertight(shape):
    """Valid solids with closed shells only."""
    return shape_is_closed(shape) and shape.isValid()


def mesh_report(mesh_object, mesh=None):
    """Watertightness of a ``Mesh.Mesh``: manifold3d where it can be imported (the project's
    venv), else FreeCAD's own mesh checks (FreeCAD's Python has no manifold3d).

    Parameters
    ----------
    mesh_object : Mesh.Mesh
    mesh : core Mesh, optional
        The same triangles as numpy arrays, when the caller has them (saves dumping them).

    Returns
    -------
    dict
        ``is_watertight``, ``checker`` ("manifold3d" or "FreeCAD mesh check"), ``volume`` (None
        when not watertight, for FreeCAD's check), ``num_triangles``, ``status``.
    """
    try:
        import manifold3d  # noqa: F401
    except ImportError:
        closed = mesh_object.isSolid()
        manifold = not mesh_object.hasNonManifolds()
        oriented = not mesh_object.hasNonUniformOrientedFacets()
        ok = bool(closed and manifold and oriented)
        status = ("NoError" if ok else "NotClosed" if not closed else "NotManifold" if not manifold
                  else "NotOriented")
        return {"is_watertight": ok, "checker": "FreeCAD mesh check",
                "volume": float(mesh_object.Volume) if ok else None,
                "num_triangles": int(mesh_object.CountFacets), "status": status}
    from ..ops.watertight import check_mesh

    if mesh is None:  # in the mesh's own frame: a placement moves it rigidly, which changes neither answer
        from ..brep.meshkernel import dump
        from ..core import Mesh

        template = dump(mesh_object)
        mesh = Mesh(template.points(), template.faces())
    report = check_mesh(mesh)
    return {"is_watertight": report["is_watertight"], "checker": "manifold3d",
            "volume": report["volume"], "num_triangles": report["num_triangles"],
            "status": report["status"]}


def mesh_is_watertight(mesh, mesh_object):
    """Whether a mesh part is watertight (:func:`mesh_report`)."""
    return bool(mesh_report(mesh_object, mesh)["is_watertight"])
