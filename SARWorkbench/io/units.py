"""Units and up axes of files: what a format states, and how to convert between them.

The rule, the same for the command line, the catalogue and the FreeCAD mesh import:

- A file's unit is what the file states (3MF's ``unit`` attribute, glTF's metres by its
  specification, STEP's length unit as OCC reads it into mm). OBJ, STL, PLY and OFF state none:
  their unit is the one the user gives (``--unit``), else millimetres, with a note saying so.
- Sizes the user types are in ``--unit`` when given, else in the file's unit.
- Writing converts to the unit the output format states (3MF and STEP millimetres, glTF
  metres); formats that state none get the numbers in the input's unit, unchanged, but for a
  metre input (a glTF): its unitless output is written in millimetres.
- A format whose specification fixes the up axis (glTF Y up; 3MF and STEP Z up) is written
  turned from the input's up axis, so the model stands in every viewer; a format that fixes
  none keeps the input's frame. Same unit and up axis in and out: nothing is converted.
"""

import numpy as np

from ..core import ResizeError
from .names import MM_PER_UNIT, UNITS  # noqa: F401  (millimetres per unit; their names)

#: Spellings in files and libraries (3MF, trimesh, glTF prose) of the short names.
UNIT_ALIASES = {
    "mm": "mm", "millimeter": "mm", "millimeters": "mm", "millimetre": "mm", "millimetres": "mm",
    "cm": "cm", "centimeter": "cm", "centimeters": "cm", "centimetre": "cm", "centimetres": "cm",
    "m": "m", "meter": "m", "meters": "m", "metre": "m", "metres": "m",
    "in": "in", "inch": "in", "inches": "in",
    "ft": "ft", "foot": "ft", "feet": "ft",
}

#: The unit each format states for itself (None: the format says nothing; the file's own
#: statement is read where the format has one, e.g. 3MF's attribute).
FORMAT_UNIT = {"glb": "m", "gltf": "m", "step": "mm", "stp": "mm", "3mf": "mm"}

#: The unit a format that states none is never written in: a metre input's unitless output
#: (STL, OBJ, PLY, OFF) is written in millimetres.
METRES = "m"

#: The up axis each format's specification fixes (glTF 2.0 section 3.4: +Y up; 3MF core
#: specification: +Z up; STEP and CAD in general: +Z up). Formats not listed fix none.
FORMAT_UP = {"glb": "y", "gltf": "y", "3mf": "z", "step": "z", "stp": "z"}


def unit_name(text):
    """The short name ("mm", "cm", "m", "in") of a unit as files spell it, or None.

    Raises
    ------
    ResizeError
        For a unit this project does not convert (e.g. "yard" or "micron").
    """
    if text is None or str(text).strip() == "":
        return None
    key = str(text).strip().lower()
    if key not in UNIT_ALIASES:
        raise ResizeError(f"unknown unit {text!r} (use one of {', '.join(UNITS)})")
    return UNIT_ALIASES[key]


def unit_label(unit):
    """Short unit for messages ("mm"), or "" when the file does not say; an unknown one as given."""
    try:
        return unit_name(unit) or ""
    except ResizeError:
        return str(unit)


def scale_factor(from_unit, to_unit):
    """Multiply lengths in ``from_unit`` by this to get ``to_unit`` (1.0 exactly when equal)."""
    a, b = unit_name(from_unit), unit_name(to_unit)
    if a == b:
        return 1.0
    return MM_PER_UNIT[a] / MM_PER_UNIT[b]


def resolve_unit(stated, given=None):
    """The unit of a file and of the sizes typed for it, by the rule above.

    Parameters
    ----------
    stated : str or None
        What the file states (``Asset.unit``), None when it states nothing.
    given : str or None
        The user's ``--unit``.

    Returns
    -------
    file_unit : str
        Short name of the unit the file's numbers are in.
    size_unit : str
        Short name of the unit of sizes the user types.
    note : str or None
        One line when millimetres were assumed, or when ``--unit`` differs from what the file
        states (then it is the unit of the sizes only).
    """
    stated, given = unit_name(stated), unit_name(given)
    if stated is not None:
        note = None
        if given is not None and given != stated:
            note = f"the file states {stated}: sizes given in {given} are converted to it"
        return stated, given or stated, note
    if given is not None:
        return given, given, None
    return "mm", "mm", "the file does not state its unit: read as millimetres (say --unit cm, m or in otherwise)"


def up_of(kind, given=None):
    """The up axis of an input: ``given`` (``--up``), else what its format fixes, else z."""
    if given is not None:
        if given not in ("y", "z"):
            raise ResizeError(f"up must be y or z, got {given!r}")
        return given
    return FORMAT_UP.get(kind, "z")


def output_frame(kind, unit, up):
    """The similarity that takes an input's coordinates to what format ``kind`` states.

    Parameters
    ----------
    kind : str
        The output's format (extension without the dot).
    unit : str
        The input's unit.
    up : "y" or "z"
        The input's up axis.

    Returns
    -------
    matrix : (4, 4) float64
        Scale and rotation (no translation); the identity when nothing changes.
    out_unit : str
        The unit the written numbers are in.
    out_up : "y" or "z"
    """
    # a format that states no unit is read as mm by nearly every tool (slicers, CAD, FreeCAD):
    # numbers in metres there would be a model a thousand times too small
    out_unit = FORMAT_UNIT.get(kind) or ("mm" if unit_name(unit) == METRES else unit_name(unit) or "mm")
    out_up = FORMAT_UP.get(kind, up)
    matrix = np.eye(4)
    matrix[:3, :3] = rotation_between(up, out_up) * scale_factor(unit or "mm", out_unit)
    return matrix, out_unit, out_up


def rotation_between(from_up, to_up):
    """(3, 3) float: the turn about x from one up axis to the other.

    Y up to Z up sends (x, y, z) to (x, -z, y): the front, +z in a Y-up file (glTF's forward),
    becomes -y, the front of a Z-up file (FreeCAD's). Z up to Y up is its inverse. Both are
    exact: their entries are 0 and +-1.
    """
    if from_up == to_up:
        return np.eye(3)
    if (from_up, to_up) == ("y", "z"):
        return np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
    if (from_up, to_up) == ("z", "y"):
        return np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
    raise ResizeError(f"up must be y or z, got {from_up!r} and {to_up!r}")


def apply(matrix, points):
    """(n, 3) float: points under a 4 x 4 similarity (returned as they are for the identity)."""
    points = np.asarray(points, dtype=np.float64)
    if np.array_equal(matrix, np.eye(4)):
        return points
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def convert_points(points, from_unit, from_up, to_unit="mm", to_up="z"):
    """(n, 3) float: points in one unit and up axis expressed in another (the identity when
    both are the same)."""
    matrix = np.eye(4)
    matrix[:3, :3] = rotation_between(from_up, to_up) * scale_factor(from_unit, to_unit)
    return apply(matrix, points)


def asset_points(asset, to_unit="mm", to_up="z", unit=None, up=None):
    """(n, 3) float: a loaded file's vertices in a unit and up axis, by the rule above.

    ``unit`` and ``up`` say what the file is in where it states nothing (``--unit``, ``--up``).
    """
    file_unit = resolve_unit(asset.unit, unit)[0]
    return convert_points(asset.mesh.vertices, file_unit, up_of(asset.kind, up), to_unit, to_up)
