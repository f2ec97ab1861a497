"""Exact resizing of solids (B-rep) with FreeCAD's Part API.

>>> sa = analyze_shape(shape)                      # tessellate, analyse, fit slabs to the B-rep
>>> out = resize_shape(shape, sa, size=(1800, None, None), anchor="center")

Importing this package imports FreeCAD (through :mod:`SARWorkbench.freecad_env` outside it).
"""

from .analysis import ShapeAnalysis, analyze_shape, tessellate
from .resize import resize_shape, stretch_planes

__all__ = ["ShapeAnalysis", "analyze_shape", "resize_shape", "stretch_planes", "tessellate"]
