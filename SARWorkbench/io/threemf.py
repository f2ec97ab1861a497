"""3MF written through lib3mf, the 3MF Consortium's own library.

One mesh object per part, with its name and its colour (a base material of the core
specification), vertices shared by position (3MF readers treat unshared vertices as a mesh of
loose triangles), no triangle with a repeated corner (lib3mf refuses them: "Invalid Model
Coordinate Indices") or duplicated, the unit declared. The file passes lib3mf's own reader in
strict mode.
"""

import ctypes
import tempfile
from pathlib import Path

import numpy as np

from .topology import clean_faces, welded

#: The 3MF unit attribute for each short unit name.
MODEL_UNITS = {"mm": "MilliMeter", "cm": "CentiMeter", "m": "Meter", "in": "Inch"}


def _lib3mf():
    from .meshfile import FileError

    try:
        import lib3mf
    except ImportError:
        raise FileError("writing 3MF needs lib3mf (pip install lib3mf; make setup does)") from None
    return lib3mf


def threemf_bytes(parts, unit="mm", application="SARWorkbench"):
    """A 3MF file of several named, coloured meshes.

    Parameters
    ----------
    parts : list of dict
        Each with ``name`` (str), ``vertices`` ((n, 3) float, in ``unit``), ``faces``
        ((m, 3) int) and optionally ``color`` ((4,) uint8 RGBA or None).
    unit : "mm", "cm", "m" or "in"
        Declared in the model's ``unit`` attribute.
    application : str
        Written as the model's ``Application`` metadata.

    Returns
    -------
    bytes
    """
    lib3mf = _lib3mf()
    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    model.SetUnit(getattr(lib3mf.ModelUnit, MODEL_UNITS[unit]))
    model.GetMetaDataGroup().AddMetaData("", "Application", application, "xs:string", False)
    materials = None
    colors = {}
    for part in parts:
        points, faces, _ = welded(part["vertices"], part["faces"])
        faces, _ = clean_faces(faces)
        if not len(faces):
            continue
        used = np.unique(faces)
        renumber = np.full(len(points), -1, dtype=np.int64)
        renumber[used] = np.arange(len(used))
        points, faces = points[used], renumber[faces]
        mesh = model.AddMeshObject()
        mesh.SetName(str(part["name"]))
        _set_geometry(lib3mf, mesh, points, faces)
        color = part.get("color")
        if color is not None:
            key = tuple(int(c) for c in np.asarray(color, dtype=np.uint8)[:4])
            if materials is None:
                materials = model.AddBaseMaterialGroup()
            if key not in colors:
                colors[key] = materials.AddMaterial(_color_name(key), wrapper.RGBAToColor(*key))
            mesh.SetObjectLevelProperty(materials.GetResourceID(), colors[key])
        model.AddBuildItem(mesh, wrapper.GetIdentityTransform())
    writer = model.QueryWriter("3mf")
    with tempfile.TemporaryDirectory(prefix="sar-3mf-") as scratch:
        # a file, not WriteToBuffer: the binding hands a buffer back as a list of ints
        temp = Path(scratch) / "model.3mf"
        writer.WriteToFile(str(temp))
        return temp.read_bytes()


def _set_geometry(lib3mf, mesh, points, faces):
    # ctypes arrays straight from numpy: building one Position per vertex in Python is the slow
    # part of a large mesh otherwise
    vertices = (lib3mf.Position * len(points)).from_buffer_copy(
        np.ascontiguousarray(points, dtype="<f4").tobytes())
    triangles = (lib3mf.Triangle * len(faces)).from_buffer_copy(
        np.ascontiguousarray(faces, dtype="<u4").tobytes())
    wrapper = mesh._wrapper
    wrapper.checkError(mesh, wrapper.lib.lib3mf_meshobject_setgeometry(
        mesh._handle, ctypes.c_uint64(len(points)), vertices, ctypes.c_uint64(len(faces)), triangles))


def _color_name(rgba):
    return "#" + "".join(f"{c:02X}" for c in rgba)


def read_strict(data):
    """Read 3MF bytes with lib3mf in strict mode: what the 3MF Consortium's reader sees.

    Returns
    -------
    dict
        ``unit`` (short name), ``objects``: a list of ``{"name", "vertices", "faces",
        "color", "is_manifold_and_oriented"}`` per mesh object, and ``warnings`` (strings).

    Raises
    ------
    lib3mf.ELib3MFException
        What lib3mf refuses, as it says it.
    """
    lib3mf = _lib3mf()
    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    reader = model.QueryReader("3mf")
    reader.SetStrictModeActive(True)
    with tempfile.TemporaryDirectory(prefix="sar-3mf-") as scratch:
        temp = Path(scratch) / "model.3mf"
        temp.write_bytes(bytes(data))
        reader.ReadFromFile(str(temp))
    warnings = [str(reader.GetWarning(i)) for i in range(reader.GetWarningCount())]
    units = {getattr(lib3mf.ModelUnit, name): short for short, name in MODEL_UNITS.items()}
    objects = []
    iterator = model.GetMeshObjects()
    while iterator.MoveNext():
        mesh = iterator.GetCurrentMeshObject()
        vertices = np.array([list(p.Coordinates) for p in mesh.GetVertices()], dtype=np.float64)
        faces = np.array([list(t.Indices) for t in mesh.GetTriangleIndices()], dtype=np.int64)
        color = None
        resource, index, has = mesh.GetObjectLevelProperty()
        if has:
            group = model.GetBaseMaterialGroupByID(resource)
            c = group.GetDisplayColor(index)
            color = (c.Red, c.Green, c.Blue, c.Alpha)
        objects.append({"name": mesh.GetName(), "vertices": vertices.reshape(-1, 3),
                        "faces": faces.reshape(-1, 3), "color": color,
                        "is_manifold_and_oriented": bool(mesh.IsManifoldAndOriented())})
    return {"unit": units.get(model.GetUnit()), "objects": objects, "warnings": warnings}
