# SARWorkbench: structure-aware resizing of furniture models (App side).
# Thin on purpose: the objects live in SARWorkbench.freecad and load when a document needs them.
# The App tests are registered with FreeCAD's test framework: `freecadcmd -t SARWorkbench`, or
# the Test workbench's list (`-t 0` runs them with all others).
FreeCAD.__unit_test__ += ["SARWorkbench"]  # noqa: F821 (FreeCAD runs this file with FreeCAD defined)
