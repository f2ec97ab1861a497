"""3MF written through lib3mf, the 3MF Consortium's own library.

One mesh object per part, with its name and its colour (a base material of the core
specification), vertices shared by position (3MF readers treat unshared vertices as a mesh of
loose triangles), no triangle with a repeated corner (lib3mf refuses them: "Invalid Model
Coordinate Indices") or duplicated, the unit declared. The file passes lib3mf's own reader in
strict mode.
"""

import ctypes
import zipfile
import zlib
from io import BytesIO
from pathlib import Path

import numpy as np

from . import limits
from .errors import FileError
from .scratch import written_bytes
from .topology import clean_faces, welded

#: The 3MF unit attribute for each short unit name.
MODEL_UNITS = {"mm": "MilliMeter", "cm": "CentiMeter", "m": "Meter", "in": "Inch"}


def _lib3mf():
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
        ((m, 3) int) and optionally ``color`` ((4,) uint8 RGBA or None) and ``material_name``
        (the base material's name; by default the colour's hex code).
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
            rgba = tuple(int(c) for c in np.asarray(color, dtype=np.uint8)[:4])
            # a base material per material the parts name (its colour too), else per colour
            key = (rgba, str(part.get("material_name") or _color_name(rgba)))
            if materials is None:
                materials = model.AddBaseMaterialGroup()
            if key not in colors:
                colors[key] = materials.AddMaterial(key[1], wrapper.RGBAToColor(*rgba))
            mesh.SetObjectLevelProperty(materials.GetResourceID(), colors[key])
        model.AddBuildItem(mesh, wrapper.GetIdentityTransform())
    writer = model.QueryWriter("3mf")
    # a file, not WriteToBuffer: the binding hands a buffer back as a list of ints
    return written_bytes(writer.WriteToFile, "model.3mf", prefix="sar-3mf-")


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


def member_bound(file_size):
    """The most bytes one 3MF member (and all that are read, together) may unpack to.

    Parameters
    ----------
    file_size : int
        The 3MF file's size in bytes.
    """
    return min(limits.MAX_ZIP_MEMBER_BYTES, max(limits.ZIP_RATIO * file_size, limits.MIN_ZIP_BOUND_BYTES))


def _needed(name):
    # what a 3MF reader needs for geometry: the package relationships (which part is the model)
    # and the model parts; thumbnails, textures and print tickets are not read
    lower = name.lower().replace("\\", "/")
    return lower == "_rels/.rels" or lower.endswith(".model")


def bounded_archive(path):
    """A 3MF file's model parts, unpacked within bounds, as a small zip for a reader.

    Only ``_rels/.rels`` and the ``*.model`` parts are unpacked; each, and all of them together,
    must stay under :func:`member_bound` both as the archive declares it and as it unpacks.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    bytes
        A zip (stored, not compressed) holding only those members.

    Raises
    ------
    FileError
        Not a zip archive, an encrypted or broken one, or a member beyond the bound.
    """
    path = Path(path)
    size = path.stat().st_size
    bound = member_bound(size)

    def refuse(member, amount):
        return FileError(f"refusing to unpack {path.name}: its part {member} would take "
                         f"{amount / 2**20:.0f} MiB, and at most {bound / 2**20:.0f} MiB are read from "
                         f"a {size / 2**20:.1f} MiB file (a zip bomb, or not a model)")

    out = BytesIO()
    total = 0
    try:
        with zipfile.ZipFile(path) as archive, zipfile.ZipFile(out, "w", zipfile.ZIP_STORED) as packed:
            for info in archive.infolist():
                if info.is_dir() or not _needed(info.filename):
                    continue
                if info.file_size > bound or total + info.file_size > bound:
                    raise refuse(info.filename, max(info.file_size, total + info.file_size))
                with archive.open(info) as stream:
                    data = stream.read(bound - total + 1)
                if total + len(data) > bound:
                    raise refuse(info.filename, total + len(data))
                total += len(data)
                packed.writestr(info.filename, data)
    except FileError:
        raise
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, zlib.error) as error:
        raise FileError(f"cannot read {path.name} as 3MF: not a readable zip archive ({error})") from None
    except (RuntimeError, NotImplementedError) as error:  # encrypted, or a compression zipfile lacks
        raise FileError(f"cannot read {path.name} as 3MF: {error}") from None
    return out.getvalue()
