"""What a Resizable's analysis depends on, read from the object: its sources, frame and
parameters, and the keys that say when an analysis kept in memory or in the document still holds."""

import json

import numpy as np

from ..core import AXES, ResizeError
from . import parts as source_parts, tol
from .names import ANALYSIS_PROPERTIES, STRETCH_MODES, UNITS_MM
from .stored import STATE_VERSION


def sources_of(obj):
    """What a Resizable resizes: its Source, or the list in Sources."""
    source = getattr(obj, "Source", None)
    if source is not None:
        return source
    listed = [o for o in (getattr(obj, "Sources", None) or []) if o is not None]
    if not listed:
        raise ResizeError("no source: set Source to a solid or a mesh (or Sources to several)")
    return listed if len(listed) > 1 else listed[0]


def assembly(obj):
    """The Resizable's source resolved into parts (a ResizeError when it holds none)."""
    try:
        return source_parts.assembly_of(sources_of(obj))
    except ValueError as error:
        if isinstance(error, ResizeError):
            raise
        raise ResizeError(str(error)) from None


def unit_factor(obj):
    """Millimetres per unit of the mesh parts' own numbers (SourceUnit; solids are in mm)."""
    return UNITS_MM.get(getattr(obj, "SourceUnit", "mm"), 1.0)


def turn_of(obj, found=None):
    """The signed permutation whose rows are the local axes of Width, Depth and Height, or None
    for x, y, z. The height is the axis Up names, or with Up = Auto the axis the object's
    placement stands up; where the placement turns nothing (a mesh imported as it is), a mesh's
    own floor decides (:func:`floor_up`): a Y-up OBJ stands on y = 0. Width and depth follow,
    right-handed.

    Parameters
    ----------
    obj : App.DocumentObject
        The Resizable.
    found : Assembly, optional
        Its parts, when the caller has them (else resolved here when the floor is needed).
    """
    up = getattr(obj, "Up", "Z")
    if up == "Y":
        axis, sign = 1, 1.0
    elif up == "Auto" and hasattr(obj, "getGlobalPlacement"):
        rotation, _ = source_parts.placement_matrix(obj.getGlobalPlacement())
        axis = int(np.argmax(np.abs(rotation[2])))
        sign = float(np.sign(rotation[2, axis])) or 1.0
        if np.allclose(rotation, np.eye(3), atol=tol.TURNED_NOTHING):
            axis = mesh_floor_axis(obj, found)
    else:
        axis, sign = 2, 1.0
    if axis == 2 and sign > 0:
        return None
    height = np.zeros(3)
    height[axis] = sign
    width = np.eye(3)[1 if axis == 0 else 0]
    depth = np.cross(height, width)
    return np.array([width, depth, height])


def up_from_floor(obj, found=None):
    """Whether Up = Auto took the height from a mesh's floor (:func:`floor_up`): y, where the
    placement says z."""
    if getattr(obj, "Up", "Z") != "Auto" or not hasattr(obj, "getGlobalPlacement"):
        return False
    rotation, _ = source_parts.placement_matrix(obj.getGlobalPlacement())
    return np.allclose(rotation, np.eye(3), atol=tol.TURNED_NOTHING) and mesh_floor_axis(obj, found) == 1


def mesh_floor_axis(obj, found=None):
    """1 (y) when the Resizable's parts are meshes whose file coordinates stand on y = 0 by
    :func:`floor_up` (their boxes in the Resizable's frame), else 2 (z)."""
    if found is None:
        try:
            found = assembly(obj)
        except ResizeError:
            return 2  # no source: the recompute says why
    if not found.parts or found.kinds != {"mesh"}:
        return 2  # solids come from CAD, drawn with z up
    index = np.arange(8)
    pick = np.stack([(index >> k) & 1 for k in range(3)], axis=1).astype(bool)  # the corners
    corners = []
    for part in found.parts:
        mesh = part.obj.Mesh
        box = mesh.BoundBox  # where the mesh's placement puts it: taken off, the part's put on
        rotation, translation = source_parts.placement_matrix(part.placement.multiply(mesh.Placement.inverse()))
        own = np.where(pick, (box.XMax, box.YMax, box.ZMax), (box.XMin, box.YMin, box.ZMin))
        corners.append(own @ rotation.T + translation)
    corners = np.concatenate(corners)
    return floor_up(corners.min(axis=0), corners.max(axis=0))


def floor_up(lows, highs):
    """The up axis of a model whose file says none, from where it stands: 1 (y) when its lowest y
    is at 0 and its lowest z is not, else 2 (z).

    Furniture models are drawn standing on the floor at the origin: asset stores' Y-up models
    (Sweet Home 3D's, most OBJ) on y = 0, CAD's Z-up ones on z = 0. Where both or neither stand
    at 0 this says z, as FreeCAD does. Of the 116 Y-up corpus models, 44 stand on y = 0 alone
    (1 on z = 0 alone, 71 on neither or both).

    Parameters
    ----------
    lows, highs : (3,) float, any length unit
        The model's bounding box in its own coordinates.

    Returns
    -------
    int
        1 or 2.
    """
    lows, highs = np.asarray(lows, dtype=np.float64), np.asarray(highs, dtype=np.float64)
    near = tol.FLOOR_SHARE * float(np.max(highs - lows))
    on_floor = np.abs(lows) <= near
    return 1 if on_floor[1] and not on_floor[2] else 2


def analysis_frame(obj):
    """The core's frame argument for the object's Frame property."""
    return "natural" if getattr(obj, "Frame", "Own") == "Natural" else None


def parameters_key(obj, found=None):
    values = [_key_value(getattr(obj, name)) for name in ANALYSIS_PROPERTIES if hasattr(obj, name)]
    turn = turn_of(obj, found)
    return tuple(values) + (None if turn is None else tuple(turn.ravel().tolist()),)


def _key_value(value):
    """A property's value as something hashable (lists as tuples, quantities as floats)."""
    if isinstance(value, list):
        return tuple(value)
    return getattr(value, "Value", value)


def analysis_key(obj, found):
    """What an analysis depends on, cheap to compute at every recompute: the parts (document,
    name, revision, placement) and the parameters."""
    kind = "mesh" if obj.isDerivedFrom("Mesh::Feature") else "solid"
    return (kind, obj.Document.Name,
            tuple((p.obj.Name, p.kind, source_revision(p.obj), source_parts.placement_key(p.placement))
                  for p in found.parts),
            parameters_key(obj, found))


def lasting_key(obj, found):
    """What an analysis depends on, identified so that it survives saving and reopening."""
    items = []
    for part in found.parts:
        if part.kind == "solid":
            fingerprint = source_parts.shape_fingerprint(source_parts.local_shape(part.obj, copy=False))
        else:
            mesh = part.obj.Mesh
            box = mesh.BoundBox
            fingerprint = (mesh.CountPoints, mesh.CountFacets,
                           round(box.XMin, 6), round(box.YMin, 6), round(box.ZMin, 6),
                           round(box.XMax, 6), round(box.YMax, 6), round(box.ZMax, 6))
        items.append([part.obj.Name, part.kind, list(fingerprint),
                      list(source_parts.placement_key(part.placement))])
    return json.loads(json.dumps([STATE_VERSION, items, list(parameters_key(obj, found))]))


_REVISIONS = {}


def object_key(obj):
    try:
        return obj.Document.Name, obj.Name
    except (AttributeError, ReferenceError):
        return None, None


def note_change(obj):
    """Count a change of an object's geometry (the document observer calls this)."""
    key = object_key(obj)
    _REVISIONS[key] = _REVISIONS.get(key, 0) + 1


def source_revision(source):
    """Something that changes whenever the source's geometry does."""
    revision = _REVISIONS.get(object_key(source), 0)
    if source_parts.is_mesh_leaf(source):
        mesh = source.Mesh
        box = mesh.BoundBox
        return (revision, mesh.CountPoints, mesh.CountFacets,
                (box.XMin, box.YMin, box.ZMin, box.XMax, box.YMax, box.ZMax))
    return revision, source.Shape.hashCode()  # the stored shape's, not a copy's (a new TShape)


def part_stretch(entries, parts):
    """Each part's mode (:data:`STRETCH_MODES`) from PartStretch lines "name=mode", where a
    name is a part's label (PartNames) or its key (a ResizedPart's SourceKey).

    Parameters
    ----------
    entries : list of str
    parts : list of SourcePart

    Returns
    -------
    list of str
        One mode per part.
    """
    modes = {}
    for entry in entries:
        name, _, mode = entry.rpartition("=")
        mode = mode.strip().lower()
        if not name.strip() or mode not in STRETCH_MODES:
            raise ResizeError(f"PartStretch: {entry!r} is not a part and a mode such as Leg1=never "
                              f"({', '.join(STRETCH_MODES)})")
        modes[name.strip()] = mode
    known = {p.key for p in parts} | {p.label for p in parts}
    unknown = sorted(set(modes) - known)
    if unknown:
        raise ResizeError(f"PartStretch: no part {unknown[0]!r}; the parts are "
                          f"{', '.join(p.label for p in parts)}")
    return [modes.get(p.key, modes.get(p.label, "auto")) for p in parts]


def rigid_parts(modes):
    """Indices of the parts that keep their size: "never" ones, and when some are "only", all
    the others."""
    if "only" in modes:
        return [k for k, mode in enumerate(modes) if mode != "only"]
    return [k for k, mode in enumerate(modes) if mode == "never"]


def disabled_slabs(entries):
    """{"x": [0, 2], ...} from DisabledSlabs lines such as "x0" or "z 2"."""
    out = {}
    for entry in entries:
        text = entry.replace(" ", "").replace(":", "").lower()
        if not text:
            continue
        if text[0] not in AXES or not text[1:].isdigit():
            raise ResizeError(f"DisabledSlabs: {entry!r} is not an axis and slab number such as x0")
        out.setdefault(text[0], []).append(int(text[1:]))
    return out
