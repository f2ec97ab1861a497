"""Export a Resizable's result (or any solid or mesh) with a watertightness report.

STEP writes the exact solid; STL, 3MF and OBJ write a mesh (a solid is tessellated with the
object's deflections). The report comes from manifold3d where it can be imported (the project's
venv) and from FreeCAD's own checks otherwise (FreeCAD's Python has no manifold3d).
"""

import math
import tempfile
from pathlib import Path

from ..core import Mesh, ResizeError

#: Extension -> FreeCAD's mesh writer format name (None: STEP, written from the solid).
FORMATS = {"step": None, "stp": None, "stl": "STL", "3mf": "3MF", "obj": "OBJ"}

#: Tessellation of solids for mesh export when the object has no deflection properties.
EXPORT_LINEAR_DEFLECTION_MM = 0.1
EXPORT_ANGULAR_DEFLECTION_DEG = 10.0


def export_result(obj, path):
    """Write an object's geometry to a file, format from the extension.

    Parameters
    ----------
    obj : App.DocumentObject
        A Resizable, or anything with a Shape or Mesh. Written in document coordinates
        (its placement applied).
    path : str or Path
        Ends in .step/.stp, .stl, .3mf or .obj.

    Returns
    -------
    dict
        ``path``, ``format``, ``is_watertight``, ``checker`` ("manifold3d", "FreeCAD mesh
        check" or "OCC solid check"), ``volume`` (mm^3 or None), ``num_triangles`` (None for
        STEP), ``status`` (a word for what is wrong, "NoError" when fine).
    """
    path = Path(path)
    kind = path.suffix.lower().lstrip(".")
    if kind not in FORMATS:
        raise ResizeError(f"cannot export {path.name}: use one of "
                          f"{', '.join('.' + k for k in FORMATS)}")
    is_mesh = obj.isDerivedFrom("Mesh::Feature")
    if FORMATS[kind] is None:
        if is_mesh:
            raise ResizeError(f"{obj.Label} is a mesh: STEP needs an exact solid (make the "
                              "Resizable from a solid), or export STL, 3MF or OBJ")
        from ..brep.stepfile import write_step

        shape = obj.Shape
        write_step(shape, path)
        from .resizable import shape_is_watertight

        ok = shape_is_watertight(shape)
        return {"path": str(path), "format": "STEP", "is_watertight": ok, "checker": "OCC solid check",
                "volume": float(shape.Volume) if ok else None, "num_triangles": None,
                "status": "NoError" if ok else "NotClosed"}
    mesh_object = obj.Mesh.copy() if is_mesh else tessellate_for_export(obj)
    _write_mesh(mesh_object, path, FORMATS[kind])
    report = check_mesh_object(mesh_object)
    report.update({"path": str(path), "format": FORMATS[kind]})
    return report


def tessellate_for_export(obj):
    """A ``Mesh.Mesh`` of an object's shape, in document coordinates."""
    return tessellate_geometry(obj.Shape, obj)


def tessellate_geometry(shape, obj=None):
    """A ``Mesh.Mesh`` of a shape, with the deflections of ``obj`` when it has them."""
    import MeshPart

    if not shape.Solids:
        raise ResizeError("there is no solid to export")
    linear = getattr(obj, "LinearDeflection", None)
    angular = getattr(obj, "AngularDeflection", None)
    linear = linear.Value if linear is not None else EXPORT_LINEAR_DEFLECTION_MM
    angular = angular.Value if angular is not None else EXPORT_ANGULAR_DEFLECTION_DEG
    return MeshPart.meshFromShape(Shape=shape, LinearDeflection=float(linear),
                                  AngularDeflection=math.radians(float(angular)), Relative=False)


def check_mesh_object(mesh_object):
    """Watertightness of a ``Mesh.Mesh``: manifold3d where importable, else FreeCAD's checks."""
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
    from ..watertight import check_mesh
    from .meshkernel import dump

    # in the mesh's own frame: a placement moves it rigidly, which changes neither answer
    template = dump(mesh_object)
    report = check_mesh(Mesh(template.points(), template.faces()))
    return {"is_watertight": report["is_watertight"], "checker": "manifold3d",
            "volume": report["volume"], "num_triangles": report["num_triangles"],
            "status": report["status"]}


def _write_mesh(mesh_object, path, format_name):
    """Write a mesh atomically (:func:`SARWorkbench.io.atomic_write`): FreeCAD writes it under
    its own name in a scratch folder, then the bytes move into place."""
    from ..io import atomic_write, check_output

    path = Path(path)
    check_output(path)
    with tempfile.TemporaryDirectory(prefix="sar-mesh-") as scratch:
        temp = Path(scratch) / path.name
        mesh_object.write(Filename=str(temp), Format=format_name)
        data = temp.read_bytes()
    atomic_write(path, data)


def describe_report(report):
    """One line for a person: what was written and whether it is watertight."""
    name = Path(report["path"]).name
    if report["is_watertight"]:
        volume = f", volume {report['volume']:.6g} mm^3" if report.get("volume") is not None else ""
        return f"wrote {name} ({report['format']}): watertight{volume} ({report['checker']})"
    return (f"wrote {name} ({report['format']}): NOT watertight, {report['status']} "
            f"({report['checker']})")
