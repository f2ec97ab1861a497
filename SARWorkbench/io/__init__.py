"""Files in and out: meshes and scenes through trimesh (or numpy for plain STL and GLB), STEP
through OCP.

The names below load :mod:`.meshfile` (and numpy) on first use, so that importing a constant
module such as :mod:`.names` stays cheap.
"""

import importlib

__all__ = ["READ_FORMATS", "WRITE_FORMATS", "Asset", "FileError", "Part", "atomic_write",
           "atomic_write_all", "check_output", "file_format", "load", "save", "scene_with", "write_mesh"]


def __getattr__(name):
    if name == "FileError":  # no numpy behind it: catching it costs nothing
        return importlib.import_module(".errors", __name__).FileError
    if name in __all__:
        return getattr(importlib.import_module(".meshfile", __name__), name)
    try:
        return importlib.import_module(f".{name}", __name__)  # a submodule: io.units
    except ModuleNotFoundError as error:
        if error.name != f"{__name__}.{name}":
            raise
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None


def __dir__():
    return sorted(__all__)
