"""Structure-aware resizing, pure numpy: analysis, resize, texture correction.

>>> mesh = Mesh(vertices, faces)
>>> an = analyze(mesh)                      # once per part
>>> out = resize(mesh, an, size=(2600, None, None), anchor="center")   # many times

The names below load their modules (and numpy) on first use, so that the command line reads
:mod:`.defaults` to build its help without loading numpy. (No module here shares a name with
the functions below: importing it would hide the function.)
"""

import importlib

#: Public name -> the module that defines it.
_HOME = {
    "Analysis": "analysis", "analyze": "analysis",
    "Mesh": "mesh", "face_normals": "mesh",
    "ResizeError": "errors", "refusal_text": "errors",
    "distortion_report": "metrics",
    "ANCHORS": "resizing", "AxisMap": "resizing", "axis_maps": "resizing", "resize": "resizing",
    "AXES": "slabs", "AxisAnalysis": "slabs", "Slab": "slabs",
}

__all__ = sorted(_HOME)


def __getattr__(name):
    if name in _HOME:
        return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return __all__
