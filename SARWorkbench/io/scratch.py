"""Bytes from libraries that write only to a file name (OCC's STEP and BREP writers, lib3mf,
FreeCAD's Mesh): they write in a scratch folder, the bytes are read back and the folder goes.
Callers then write the bytes atomically where they belong (:mod:`.atomic`)."""

import tempfile
from pathlib import Path


def written_bytes(write, name, prefix="sar-scratch-"):
    """The bytes ``write(path)`` puts in a file named ``name``.

    Parameters
    ----------
    write : callable
        Called with the file's path (str); its return value is ignored.
    name : str
        The file's name (libraries read the format, and OCC the product name, from it).
    prefix : str
        The scratch folder's name starts with it (what made it, in a listing of $TMPDIR).

    Raises
    ------
    OSError
        ``write`` made no file.
    """
    with tempfile.TemporaryDirectory(prefix=prefix) as scratch:
        temp = Path(scratch) / name
        write(str(temp))
        if not temp.is_file():
            raise OSError(f"nothing was written for {name}")
        return temp.read_bytes()
