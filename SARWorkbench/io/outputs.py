"""Outputs checked before any work: never the input or a file it uses, never a folder, and every
sidecar file (an OBJ's MTL and textures) too."""

import os
from pathlib import Path

from . import referenced
from .atomic import refuse_long_name, refuse_protected
from .errors import FileError


def check_output(path, source=None, sources=None):
    """Refuse an output path before anything is written.

    Parameters
    ----------
    path : str or Path
        Where the output goes.
    source : str or Path, optional
        The input: writing over it, or over any file it uses (an OBJ's MTL and textures, a
        glTF's buffers), is refused, through links too; for an OBJ output its MTL as well.
    sources : iterable of Path, optional
        The files the input uses, when known already (:attr:`Asset.sources`); else they are
        looked up (:func:`.referenced.input_files`).

    Raises
    ------
    FileError
        The path is the input or one of its files, a folder, or in a folder that does not exist
        or is not writable.
    """
    path = Path(path)
    refuse_long_name(path)
    folder = path.parent if str(path.parent) else Path(".")
    if source is not None and path.exists() and path.resolve() == Path(source).resolve():
        raise FileError(f"refusing to overwrite the input {path.name}: choose another output")
    if source is not None:
        check_sidecars(path, referenced.input_files(source) if sources is None else sources)
    if path.is_dir():
        raise FileError(f"cannot write {path}: it is a folder")
    if not folder.is_dir():
        raise FileError(f"cannot write {path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise FileError(f"cannot write {path}: folder {folder} is not writable")


def sidecars(path):
    """The files written beside an output whose names are known before writing (an OBJ's MTL)."""
    path = Path(path)
    return [path.with_suffix(".mtl")] if path.suffix.lower() == ".obj" else []


def check_sidecars(path, sources):
    """Refuse an output that, or whose MTL, would overwrite a file the input reads.

    Parameters
    ----------
    path : str or Path
    sources : iterable of Path
        The input and the files it refers to (:attr:`Asset.sources`,
        :func:`.referenced.input_files`).
    """
    refuse_protected([Path(path), *sidecars(path)], sources)
