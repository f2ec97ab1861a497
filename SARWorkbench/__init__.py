"""SARWorkbench: structure-aware resizing of furniture models.

The engine is :mod:`SARWorkbench.core` (numpy only). FreeCAD code lives in
:mod:`SARWorkbench.freecad` and is imported only inside FreeCAD.
"""

__version__ = "0.1.0"
