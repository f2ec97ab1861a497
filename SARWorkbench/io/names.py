"""The formats and units the file layer knows, by name: constants and string work only, so that the command
line can build its help from them without loading numpy (``sar --help`` stays fast)."""

import math
import re

#: Extensions read through trimesh (STEP goes through :mod:`.step`).
MESH_FORMATS = ("obj", "glb", "gltf", "stl", "ply", "off", "3mf")
STEP_FORMATS = ("step", "stp")
READ_FORMATS = MESH_FORMATS + STEP_FORMATS
WRITE_FORMATS = ("obj", "glb", "stl", "ply", "off", "3mf")

#: Millimetres per unit, by the short names the command line takes.
MM_PER_UNIT = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "ft": 304.8}

UNITS = tuple(MM_PER_UNIT)

#: Cut-list layouts: ours (cutlist.csv), and the CSV imports of CutList Optimizer and OpenCutList.
CUTLIST_LAYOUTS = ("sar", "cutlistoptimizer", "opencutlist")

#: Axis index of each size name, per up axis. Width is x; depth and height follow the up axis.
AXIS_OF = {
    "z": {"width": 0, "depth": 1, "height": 2},
    "y": {"width": 0, "height": 1, "depth": 2},
}


def size_names(up="z"):
    """Names of the x, y, z extents for an up axis, e.g. ("width", "depth", "height")."""
    names = [None] * 3
    for name, index in AXIS_OF[up].items():
        names[index] = name
    return tuple(names)


#: How a size names its unit after the number ("2600mm", "2.6 m", "102in" or 102", "8.5 ft").
_LENGTH = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z]*)\s*")
_UNIT_WORDS = {"mm": "mm", "cm": "cm", "m": "m", "in": "in", "inch": "in", "inches": "in",
               "ft": "ft", "foot": "ft", "feet": "ft"}


def shown(text, most=40):
    """A value as a message shows it: a 5 000-digit one cut to its start and its length."""
    text = str(text)
    return text if len(text) <= most else f"{text[:most]}... ({len(text)} characters)"


def parse_length(text):
    """A size as typed: a positive number, with or without a unit after it.

    Parameters
    ----------
    text : str or float

    Returns
    -------
    value : float
    unit : str or None
        The short name of the unit typed ("mm", "cm", "m", "in", "ft"), None for a bare number.

    Raises
    ------
    ValueError
        With a message for a person: not a number, an unknown unit, not positive or not finite.
    """
    try:  # a bare number, as float() reads it (inf and nan too, refused below with a reason)
        value, unit = float(text), None
    except (TypeError, ValueError):
        found = _LENGTH.fullmatch(str(text).replace('"', "in"))
        if not found:
            raise ValueError(f"not a size: {shown(repr(text))} (a number, optionally with a unit: 2600mm, "
                             "2.6m, 102in)")
        value, word = float(found.group(1)), found.group(2).lower()
        if word and word not in _UNIT_WORDS:
            raise ValueError(f"unknown unit {shown(repr(found.group(2)))} in {shown(repr(text))} (use one of "
                             f"{', '.join(UNITS)})")
        unit = _UNIT_WORDS[word] if word else None
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"a size must be a positive, finite number, got {shown(text)}")
    return value, unit
