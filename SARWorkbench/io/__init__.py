"""Files in and out: meshes and scenes through numpy and trimesh, STEP through OCP.

The names below load their modules (and numpy) on first use, so that importing a constant
module such as :mod:`.names` stays cheap. (No module here shares a name with them: importing it
would hide the function.)
"""

import importlib

#: Public name -> the module that defines it.
_HOME = {
    "READ_FORMATS": "names", "WRITE_FORMATS": "names",
    "Asset": "asset", "Part": "asset",
    "FileError": "errors",
    "atomic_write": "atomic", "atomic_write_all": "atomic",
    "check_output": "outputs",
    "file_format": "reading", "load": "reading",
    "save": "writing", "scene_with": "writing", "write_mesh": "writing",
}

__all__ = sorted(_HOME)


def __getattr__(name):
    if name in _HOME:
        return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
    try:
        return importlib.import_module(f".{name}", __name__)  # a submodule: io.units
    except ModuleNotFoundError as error:
        if error.name != f"{__name__}.{name}":
            raise
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None


def __dir__():
    return __all__
