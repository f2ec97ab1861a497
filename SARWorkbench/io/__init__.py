"""Files in and out: meshes and scenes through numpy and trimesh, STEP through OCP.

The names below load their modules (and numpy) on first use, so that importing a constant
module such as :mod:`.names` stays cheap. (No module here shares a name with them: importing it
would hide the function.)
"""

from .._lazy import lazy_names

#: Public name -> the module that defines it.
_HOME = {
    "READ_FORMATS": "names", "WRITE_FORMATS": "names",
    "Asset": "asset", "Part": "asset",
    "FileError": "errors",
    "atomic_write": "atomic", "atomic_write_all": "atomic",
    "check_output": "outputs",
    "file_format": "reading", "load": "reading",
    "read_parameter_sets": "parameter_sets",
    "save": "writing", "scene_with": "writing", "write_mesh": "writing",
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _HOME, submodules=True)
