"""Export a Resizable's result (or any solid or mesh) with a watertightness report.

STEP writes the exact solid; STL, 3MF and OBJ write a mesh (a solid is tessellated with the
object's deflections). Furniture of several parts is written as one file, or for manufacturing
as one file per part (:func:`export_parts`: STEP for solids, a mesh format for meshes) with the
cut list beside them (the rows ``sar parts`` writes, through :mod:`SARWorkbench.ops.cutlist`), all or
nothing. The report comes from manifold3d where it can be imported (the project's venv) and from
FreeCAD's own checks otherwise (FreeCAD's Python has no manifold3d).
"""

import math
import re
from pathlib import Path

import FreeCAD

from ..core import ResizeError, defaults
from ..io.scratch import written_bytes
from .checks import mesh_report

#: Extension -> FreeCAD's mesh writer format name (None: STEP, written from the solid).
FORMATS = {"step": None, "stp": None, "stl": "STL", "3mf": "3MF", "obj": "OBJ"}

#: A mesh part has no exact solid: exported per part as STEP, it is written as this instead.
MESH_FALLBACK = "stl"

#: Tessellation of solids for mesh export when the object has no deflection properties: the
#: analysis' own.
EXPORT_LINEAR_DEFLECTION_MM = defaults.LINEAR_DEFLECTION_MM
EXPORT_ANGULAR_DEFLECTION_DEG = defaults.ANGULAR_DEFLECTION_DEG

#: Tessellation a solid part is measured on for the cut list: the figures ``sar parts`` measures
#: a STEP solid with (SARWorkbench.io.step), so both give the same rows for the same solid.
CUTLIST_LINEAR_DEFLECTION_MM = defaults.LINEAR_DEFLECTION_MM
CUTLIST_ANGULAR_DEFLECTION_RAD = defaults.STEP_ANGULAR_DEFLECTION_RAD

#: The cut list's file beside the part files: ``table.step`` gives ``table-cutlist.csv`` (a part
#: named "cutlist" is ``table-cutlist.step``, never the same file).
CUTLIST_SUFFIX = "-cutlist.csv"


def export_result(obj, path):
    """Write an object's geometry to one file, format from the extension.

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
    from ..io import atomic_write_all

    path = Path(path)
    kind = _kind(path)
    data, report = _encode(obj, _geometry_of(obj), kind, path)
    atomic_write_all({path: data})
    return report


def export_parts(obj, path):
    """Write one file per part of a Resizable and its cut list (for manufacturing), all or nothing.

    Parameters
    ----------
    obj : App.DocumentObject
        A Resizable (of one part or many).
    path : str or Path
        A file name whose folder, stem and extension name the files: ``table.step`` gives
        ``table-Top.step``, ``table-Leg1.step``... and the cut list ``table-cutlist.csv``.
        Solids are written in the format asked; a mesh part asked for as STEP is written as STL
        (it has no exact solid).

    Returns
    -------
    list of dict
        One report per part, as :func:`export_result`'s, with ``part`` (the part's label),
        ``size`` (its extents along x, y, z, mm) and ``cutlist`` (the cut list's path). The cut
        list has one row per distinct part (:data:`SARWorkbench.ops.cutlist.COLUMNS`): identical
        parts counted, dimensions sorted, the exact volume of a solid; a part of several solids
        (a Draft array of ten slats) counts each (ten slats, one file). A row laid out at its
        pitch (a ``Patterns`` property set to Pitch) is listed with its new count: its copies
        are in its elements' files, and an element it no longer has gets no file.
    """
    from ..ops import cutlist
    from ..io import atomic_write_all, check_output

    path = Path(path)
    kind = _kind(path)
    result = obj.Proxy.result(obj)
    names = _unique([p.label for p in result.cache.parts])
    files, reports, records = {}, [], []
    for k, (part, name) in enumerate(zip(result.cache.parts, names)):
        geometry = result.part_geometry(k)
        if part.kind == "solid" and not geometry.Solids:
            continue  # an element a row laid out at its pitch no longer has (freecad.patterns)
        geometry.Placement = obj.Placement.multiply(geometry.Placement)
        own = kind if part.kind == "solid" or FORMATS[kind] is not None else MESH_FALLBACK
        target = path.with_name(f"{path.stem}-{_file_name(name)}.{own}")
        check_output(target)
        data, report = _encode(obj, geometry, own, target)
        box = geometry.BoundBox
        report.update({"part": part.label, "size": [box.XLength, box.YLength, box.ZLength]})
        files[target] = data
        reports.append(report)
        grain = grain_of(part.obj)
        if grain is not None:  # the part's own axes turned as the part is in the document
            grain = tuple(geometry.Placement.Rotation.multVec(FreeCAD.Vector(*grain)))
        for k, piece in enumerate(pieces_of(geometry)):
            record = measure_geometry(piece, part.label, material_of(part.obj), grain)
            record.file = target.name if k == 0 else ""  # one file holds them all: named once
            records.append(record)
    sheet = path.with_name(f"{path.stem}{CUTLIST_SUFFIX}")
    check_output(sheet)
    files[sheet] = cutlist.cutlist_csv(cutlist.group_parts(records)).encode()
    atomic_write_all(files)
    for report in reports:
        report["cutlist"] = str(sheet)
    return reports


def pieces_of(geometry):
    """What a part is cut as: each solid of a part of several (a Draft array of slats, a
    compound), else the part itself (one solid, a mesh)."""
    solids = getattr(geometry, "Solids", None)
    return list(solids) if solids is not None and len(solids) > 1 else [geometry]


def measure_geometry(geometry, name, material="", grain=None):
    """A part's cut-list record: a solid's box and volume from its exact geometry, a mesh's from
    its triangles.

    Parameters
    ----------
    geometry : Part.Shape or Mesh.Mesh
        In document coordinates (mm).
    name, material : str
    grain : (3,) float, optional
        The grain's direction in document coordinates (:func:`grain_of`); else the board's
        longest face edge.

    Returns
    -------
    SARWorkbench.ops.cutlist.PartRecord
    """
    import numpy as np

    from ..ops import cutlist

    if hasattr(geometry, "CountFacets"):
        mesh, volume = geometry, None
    else:
        import MeshPart

        mesh = MeshPart.meshFromShape(Shape=geometry, LinearDeflection=CUTLIST_LINEAR_DEFLECTION_MM,
                                      AngularDeflection=CUTLIST_ANGULAR_DEFLECTION_RAD, Relative=False)
        volume = float(geometry.Volume)
    points, facets = mesh.Topology  # points with the mesh's placement applied
    vertices = np.array([(p.x, p.y, p.z) for p in points], dtype=np.float64).reshape(-1, 3)
    faces = np.array(facets, dtype=np.int64).reshape(-1, 3)
    if volume is None:
        return cutlist.measure_part(vertices, faces, name, material, grain=grain)
    # a solid's box from its exact geometry along the axes its tessellation finds (as sar parts
    # measures a STEP's solids): a round leg is its 30 mm, not the 29.98 of its facets
    frame = cutlist.box_frame(vertices, faces)
    turned = geometry.copy()
    turned.transformShape(FreeCAD.Matrix(*frame[0], 0.0, *frame[1], 0.0, *frame[2], 0.0, 0.0, 0.0, 0.0, 1.0))
    box = turned.optimalBoundingBox(False)  # False: the exact surfaces, not a triangulation
    return cutlist.measure_part(vertices, faces, name, material, volume_mm3=volume, frame=frame,
                                extents_mm=(box.XLength, box.YLength, box.ZLength), grain=grain)


#: A ``Grain`` property naming one of the part's own axes.
GRAIN_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def grain_of(obj):
    """The grain a part states: a ``Grain`` property holding a direction in the part's own
    coordinates (a vector, or the name of an axis: "X", "Y", "Z"); None when it states none
    (the cut list then takes the board's longest face edge)."""
    grain = getattr(obj, "Grain", None)
    if isinstance(grain, str):
        return GRAIN_AXES.get(grain.strip().upper())
    if hasattr(grain, "Length") and grain.Length > 0:
        return (grain.x, grain.y, grain.z)
    return None


def material_of(obj):
    """The material a part names: a ``Material`` property holding text, or a material object
    (Arch's, App::MaterialObject) by its label; "" when it names none."""
    material = getattr(obj, "Material", None)
    if isinstance(material, str):
        return material
    if material is not None and hasattr(material, "Label"):
        return material.Label
    return ""


def _kind(path):
    kind = path.suffix.lower().lstrip(".")
    if kind not in FORMATS:
        raise ResizeError(f"cannot export {path.name}: use one of "
                          f"{', '.join('.' + k for k in FORMATS)}")
    return kind


def _geometry_of(obj):
    """What an object holds: a shape, a mesh, or (solids and meshes) both."""
    if obj.isDerivedFrom("Mesh::Feature"):
        return obj.Mesh.copy()
    shape = obj.Shape
    extra = getattr(obj, "ResultMesh", None)
    if extra is not None and extra.CountFacets:
        mesh = extra.copy()
        mesh.Placement = obj.Placement
        return shape, mesh
    return shape


def _encode(obj, geometry, kind, path):
    """The file's bytes and its report."""
    from ..io import check_output

    check_output(path)
    label = getattr(obj, "Label", "object")
    shape, mesh = _split(geometry)
    if FORMATS[kind] is None:
        if mesh is not None:
            raise ResizeError(f"{label} holds a mesh: STEP needs an exact solid (export STL, 3MF or "
                              "OBJ, or one file per part)")
        from ..brep.stepfile import step_bytes
        from .checks import shape_is_watertight

        data = step_bytes(shape, path.stem)
        ok = shape_is_watertight(shape)
        return data, {"path": str(path), "format": "STEP", "is_watertight": ok,
                      "checker": "OCC solid check", "volume": float(shape.Volume) if ok else None,
                      "num_triangles": None, "status": "NoError" if ok else "NotClosed"}
    mesh_object = tessellate_geometry(shape, obj) if shape is not None else None
    if mesh is not None:
        if mesh_object is None:
            mesh_object = mesh
        else:
            mesh_object.addMesh(mesh)
    data = _mesh_bytes(mesh_object, path, FORMATS[kind])
    report = mesh_report(mesh_object)
    report.update({"path": str(path), "format": FORMATS[kind]})
    return data, report


def _split(geometry):
    if isinstance(geometry, tuple):
        return geometry
    if hasattr(geometry, "CountFacets"):
        return None, geometry
    return geometry, None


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


def _mesh_bytes(mesh_object, path, format_name):
    """A mesh file's bytes: FreeCAD writes it under its own name in a scratch folder."""
    return written_bytes(lambda temp: mesh_object.write(Filename=temp, Format=format_name), Path(path).name,
                         prefix="sar-mesh-")


def _file_name(name):
    """A part's name made safe as part of a file name."""
    return re.sub(r"[^\w.-]+", "_", name).strip("._") or "part"


def _unique(names):
    seen, out = {}, []
    for name in names:
        seen[name] = seen.get(name, 0) + 1
        out.append(name if seen[name] == 1 else f"{name}_{seen[name]}")
    return out


def describe_report(report):
    """One line for a person: what was written and whether it is watertight."""
    name = Path(report["path"]).name
    if report["is_watertight"]:
        volume = f", volume {report['volume']:.6g} mm^3" if report.get("volume") is not None else ""
        return f"wrote {name} ({report['format']}): watertight{volume} ({report['checker']})"
    return (f"wrote {name} ({report['format']}): NOT watertight, {report['status']} "
            f"({report['checker']})")
