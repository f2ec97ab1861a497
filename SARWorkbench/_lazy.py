"""Public names of a package that load their modules on first use (PEP 562), so that importing
the package stays cheap: the command line builds its help from :mod:`.core.defaults` and
:mod:`.io.names` without loading numpy, and :mod:`.brep.freecad_env` can say whether FreeCAD is
there without needing it."""

import importlib


def lazy_names(package, home, submodules=False):
    """A package's ``__getattr__``, ``__dir__`` and ``__all__``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    home : dict of str to str
        Public name -> the module of the package that defines it. No module may share a name
        with one of them (importing it would hide the name).
    submodules : bool
        Whether any other attribute is a submodule to import (``io.units``).
    """
    names = sorted(home)

    def __getattr__(name):
        if name in home:
            return getattr(importlib.import_module(f".{home[name]}", package), name)
        if submodules:
            try:
                return importlib.import_module(f".{name}", package)
            except ModuleNotFoundError as error:
                if error.name != f"{package}.{name}":
                    raise
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return names

    return __getattr__, __dir__, names
