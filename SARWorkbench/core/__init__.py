"""Structure-aware resizing, pure numpy: analysis, resize, texture correction.

>>> mesh = Mesh(vertices, faces)
>>> an = analyze(mesh)                      # once per part
>>> out = resize(mesh, an, size=(2600, None, None), anchor="center")   # many times
"""

from .analysis import Analysis, analyze
from .mesh import Mesh, ResizeError, face_normals
from .metrics import distortion_report
from .resize import ANCHORS, AxisMap, axis_maps, resize
from .slabs import AXES, AxisAnalysis, Slab

__all__ = ["AXES", "ANCHORS", "Analysis", "AxisAnalysis", "AxisMap", "Mesh", "ResizeError", "Slab",
           "analyze", "axis_maps", "distortion_report", "face_normals", "resize"]
