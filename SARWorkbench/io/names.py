"""The formats and units the file layer knows, by name: constants only, so that the command
line can build its help from them without loading numpy (``sar --help`` stays fast)."""

#: Extensions read through trimesh (STEP goes through :mod:`.step`).
MESH_FORMATS = ("obj", "glb", "gltf", "stl", "ply", "off", "3mf")
STEP_FORMATS = ("step", "stp")
READ_FORMATS = MESH_FORMATS + STEP_FORMATS
WRITE_FORMATS = ("obj", "glb", "stl", "ply", "off", "3mf")

#: Millimetres per unit, by the short names the command line takes.
MM_PER_UNIT = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}

UNITS = tuple(MM_PER_UNIT)
