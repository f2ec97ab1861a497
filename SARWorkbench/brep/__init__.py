"""Exact resizing of solids (B-rep) with FreeCAD's Part API.

>>> sa = analyze_shape(shape)                      # tessellate, analyse, fit slabs to the B-rep
>>> out = resize_shape(shape, sa, size=(1800, None, None), anchor="center")

The names below import FreeCAD (through :mod:`.freecad_env` outside it) on first use, so that
:mod:`.freecad_env` itself can say whether FreeCAD is there without needing it.
"""

from .._lazy import lazy_names

#: Public name -> the module that defines it.
_HOME = {"ShapeAnalysis": "analysis", "analyze_shape": "analysis", "tessellate": "analysis",
         "resize_shape": "resize", "stretch_planes": "resize"}

__getattr__, __dir__, __all__ = lazy_names(__name__, _HOME)
