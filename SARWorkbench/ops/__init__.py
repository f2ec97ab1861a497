"""The use cases as library functions: what ``sar``, the catalogue and FreeCAD's export do with
files. They take paths and options, return report objects, and neither print nor parse
arguments; pass ``status=`` a callable to hear each step (a progress display).

>>> from SARWorkbench import ops
>>> found = ops.analyze_file("sofa.obj", up="y", unit="cm")
>>> report = ops.resize_file("sofa.obj", "sofa-260.obj", up="y", unit="cm", width="2.6m")
>>> report.size_after

The names below load their modules on first use (the command line reads the cut-list layouts
without loading numpy). No module here shares a name with a function below.
"""

from .._lazy import lazy_names

#: Public name -> the module that defines it.
_HOME = {
    "FileAnalysis": "analyze", "analyze_file": "analyze",
    "check_file": "check",
    "ResizeReport": "resize", "resize_file": "resize", "resized_mesh": "resize",
    "RuntimeExport": "runtime", "export_runtime_file": "runtime",
    "file_sizes": "sizes",
    "PartsReport": "cutting", "parts_and_cutlist": "cutting",
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _HOME)
