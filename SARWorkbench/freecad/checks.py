"""Whether a result is closed: the solids' shells, and a mesh by manifold3d where FreeCAD's Python
can import it, else by FreeCAD's own mesh checks."""


def shape_is_closed(shape):
    """Solids with closed shells only (validity is checked by the resize itself)."""
    solids = shape.Solids
    return bool(solids) and all(sh.isClosed() for s in solids for sh in s.Shells)


def shape_is_watertight(shape):
    """Valid solids with closed shells only."""
    return shape_is_closed(shape) and shape.isValid()


def mesh_is_watertight(mesh, mesh_object):
    """manifold3d's verdict where it can be imported (the project venv), else FreeCAD's own
    mesh checks (FreeCAD's Python has no manifold3d)."""
    try:
        import manifold3d  # noqa: F401
    except ImportError:
        return bool(mesh_object.isSolid() and not mesh_object.hasNonManifolds()
                    and not mesh_object.hasNonUniformOrientedFacets())
    from ..ops.watertight import check_mesh

    return bool(check_mesh(mesh)["is_watertight"])
