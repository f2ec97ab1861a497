"""Structure-aware resizing, pure numpy: analysis, resize, texture correction.

>>> mesh = Mesh(vertices, faces)
>>> an = analyze(mesh)                      # once per part
>>> out = resize(mesh, an, size=(2600, None, None), anchor="center")   # many times
"""

from .analysis import AXES, Analysis, AxisAnalysis, Slab, analyze
from .mesh import Mesh, ResizeError, face_normals
from .metrics import distortion_report
from .resize import ANCHORS, resize

__all__ = ["AXES", "ANCHORS", "Analysis", "AxisAnalysis", "Mesh", "ResizeError", "Slab",
           "analyze", "distortion_report", "face_normals", "resize"]
