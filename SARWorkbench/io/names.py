"""The formats and units the file layer knows, by name: constants only, so that the command
line can build its help from them without loading numpy (``sar --help`` stays fast)."""

#: Extensions read through trimesh (STEP goes through :mod:`.step`).
MESH_FORMATS = ("obj", "glb", "gltf", "stl", "ply", "off", "3mf")
STEP_FORMATS = ("step", "stp")
READ_FORMATS = MESH_FORMATS + STEP_FORMATS
WRITE_FORMATS = ("obj", "glb", "stl", "ply", "off", "3mf")

#: Millimetres per unit, by the short names the command line takes.
MM_PER_UNIT = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "ft": 304.8}

UNITS = tuple(MM_PER_UNIT)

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
