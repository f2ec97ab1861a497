"""Files in and out: meshes and scenes through trimesh, STEP through OCP."""

from .meshfile import (READ_FORMATS, WRITE_FORMATS, Asset, FileError, Part, atomic_write,
                       atomic_write_all, check_output, file_format, load, save, scene_with, write_mesh)

__all__ = ["READ_FORMATS", "WRITE_FORMATS", "Asset", "FileError", "Part", "atomic_write",
           "atomic_write_all", "check_output", "file_format", "load", "save", "scene_with", "write_mesh"]
