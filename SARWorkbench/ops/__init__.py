"""The use cases as library functions: what ``sar``, the catalogue and FreeCAD's export do with
files. They take paths and options, return report objects, and neither print nor parse
arguments; pass ``status=`` a callable to hear each step (a progress display).

>>> from SARWorkbench import ops
>>> found = ops.analyze_file("sofa.obj", up="y", unit="cm")
>>> report = ops.resize_file("sofa.obj", "sofa-260.obj", up="y", unit="cm", width="2.6m")
>>> report.size_after
"""

from .analyze import FileAnalysis, analyze_file
from .check import check_file
from .resize import ResizeReport, resize_file
from .runtime import RuntimeExport, export_runtime_file
from .sizes import file_sizes

__all__ = ["FileAnalysis", "ResizeReport", "RuntimeExport", "analyze_file", "check_file",
           "export_runtime_file", "file_sizes", "resize_file"]
