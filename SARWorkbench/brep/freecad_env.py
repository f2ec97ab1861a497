"""Import FreeCAD's modules from a Python that is not FreeCAD's own (the project's venv).

Inside FreeCAD nothing is needed: ``FreeCAD`` is already importable. Elsewhere (the ``sar`` CLI
writing STEP, pytest, the benchmark) :func:`import_freecad` adds FreeCAD's library folder to
``sys.path``, only when called, never at import time of this module.
"""

import os
import sys

#: Folders that hold ``FreeCAD.so`` in common installs, tried in order after ``$FREECAD_LIB``:
#: Debian/Ubuntu packages (0.20 and 1.0), then builds installed under /usr/local or /opt.
LIB_DIRS = (
    "/usr/lib/freecad-python3/lib",
    "/usr/lib/freecad/lib",
    "/usr/local/lib/freecad/lib",
    "/usr/local/lib",
    "/opt/freecad/lib",
)


def freecad_lib_dirs():
    """Folders searched for FreeCAD's modules, ``$FREECAD_LIB`` first when set."""
    env = os.environ.get("FREECAD_LIB")
    return ((env,) if env else ()) + LIB_DIRS


def find_freecad_lib():
    """The first folder holding ``FreeCAD.so`` (or ``FreeCAD.pyd``), or None."""
    for folder in freecad_lib_dirs():
        if any(os.path.exists(os.path.join(folder, name)) for name in ("FreeCAD.so", "FreeCAD.pyd")):
            return folder
    return None


def import_freecad():
    """Import and return the ``FreeCAD`` module, making it importable first if needed.

    Raises
    ------
    ImportError
        With the folders looked in, when FreeCAD is not installed.
    """
    try:
        import FreeCAD
        return FreeCAD
    except ImportError:
        pass
    folder = find_freecad_lib()
    if folder is None:
        raise ImportError("FreeCAD is not installed: no FreeCAD.so in "
                          f"{', '.join(freecad_lib_dirs())} (set FREECAD_LIB to the folder holding it)")
    if folder not in sys.path:
        sys.path.append(folder)
    import FreeCAD
    return FreeCAD


def is_available():
    """True when :func:`import_freecad` would succeed."""
    try:
        import_freecad()
    except ImportError:
        return False
    return True
