"""Which pip extra brings a module that parts of the product import only when they run.

``pip install sarworkbench`` gives the engine, the files and the checks; the parametric
pipeline (cadquery, with its OCP for STEP input and VTK for thumbnails) and the Dask cluster
runner are extras, and FreeCAD comes from the system. A command that needs one that is missing
says which, in one line, instead of an internal error.
"""

#: Top-level module -> the extra of pyproject.toml that installs it.
EXTRA_OF = {
    "cadquery": "pipeline", "OCP": "pipeline", "vtk": "pipeline", "vtkmodules": "pipeline",
    "dask": "cluster", "distributed": "cluster",
}

#: Modules pip cannot install: where they come from instead.
SYSTEM = {name: "FreeCAD 0.20 or newer (Debian and Ubuntu: apt install freecad)"
          for name in ("FreeCAD", "FreeCADGui", "Part", "Mesh", "MeshPart")}


def install_hint(module):
    """How to get a missing module, e.g. "pip install 'sarworkbench[pipeline]'", or None."""
    top = (module or "").split(".")[0]
    if top in EXTRA_OF:
        return f"pip install 'sarworkbench[{EXTRA_OF[top]}]'"
    if top in SYSTEM:
        return SYSTEM[top]
    return None


def missing_message(error):
    """The one line for a ModuleNotFoundError of an optional part, or None for other ones."""
    hint = install_hint(getattr(error, "name", None))
    if hint is None:
        return None
    return f"this needs {error.name.split('.')[0]}, which is not installed here: {hint}"
