"""Structure-aware resizing, pure numpy: analysis, resize, texture correction.

>>> mesh = Mesh(vertices, faces)
>>> an = analyze(mesh)                      # once per part
>>> out = resize(mesh, an, size=(2600, None, None), anchor="center")   # many times

The names below load their modules (and numpy) on first use, so that the command line reads
:mod:`.defaults` to build its help without loading numpy. (No module here shares a name with
the functions below: importing it would hide the function.)
"""

from .._lazy import lazy_names

#: Public name -> the module that defines it.
_HOME = {
    "Analysis": "analysis", "analyze": "analysis",
    "Mesh": "mesh", "face_normals": "mesh",
    "ResizeError": "errors", "refusal_text": "errors",
    "distortion_report": "metrics",
    "ANCHORS": "resizing", "AxisMap": "resizing", "axis_maps": "resizing", "resize": "resizing",
    "AXES": "slabs", "AxisAnalysis": "slabs", "Slab": "slabs",
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _HOME)
