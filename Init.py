# SARWorkbench: structure-aware resizing of furniture models (App side).
# Thin on purpose: the objects live in SARWorkbench.freecad and load when a document needs them.
