"""SARWorkbench: structure-aware resizing of furniture models.

The engine is :mod:`SARWorkbench.core` (numpy only). FreeCAD code lives in
:mod:`SARWorkbench.freecad` and is imported only inside FreeCAD.
"""

__version__ = "0.1.0"


def load_tests(loader, tests, pattern):
    """``freecadcmd -t SARWorkbench`` (and FreeCAD's Test workbench): the workbench's App tests
    in FreeCAD's own Python, :mod:`SARWorkbench.freecad.selftest`. Imported only when tests are
    loaded, so importing this package never imports FreeCAD."""
    from .freecad import selftest

    tests.addTests(loader.loadTestsFromModule(selftest))
    return tests
