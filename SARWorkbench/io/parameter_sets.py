"""OpenSCAD's Customizer parameter sets (``--sets`` of the catalogue, FreeCAD's Variants): the
file read and checked, each set's values as the file has them."""

import json
from pathlib import Path

from .errors import FileError


def read_parameter_sets(path, name=None):
    """The parameter sets of an OpenSCAD Customizer file.

    Parameters
    ----------
    path : str or Path
        JSON like ``{"fileFormatVersion": "1", "parameterSets": {"name": {"width": "1500"}}}``.
    name : str, optional
        Only this set (OpenSCAD's ``-P``).

    Returns
    -------
    dict of str to dict
        Set name to its parameters (values as in the file: OpenSCAD writes every value as a
        string, others write numbers; a Customizer file's labels, flags and colours come as
        they are and are checked, or ignored, by :func:`plan_catalogue`), in file order.

    Raises
    ------
    FileError
        For a missing or malformed file, or an unknown set name (the message lists the sets).
    """
    path = Path(path)
    if not path.is_file():
        raise FileError(f"no such parameter file: {path}")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise FileError(f"{path.name}: not a text file") from None
    except json.JSONDecodeError as error:
        raise FileError(f"{path.name}: not valid JSON: {error.msg} at line {error.lineno} "
                             f"column {error.colno}") from None
    except RecursionError:
        raise FileError(f"{path.name}: nested too deeply to be parameter sets") from None
    except ValueError:  # Python refuses integers of more than 4300 digits
        raise FileError(f"{path.name}: holds a number too long to be a size (thousands of digits)") from None
    if not isinstance(data, dict) or not isinstance(data.get("parameterSets"), dict):
        raise FileError(f"{path.name}: expected OpenSCAD parameter sets: "
                             '{"fileFormatVersion": "1", "parameterSets": {"name": {...}}}')
    version = data.get("fileFormatVersion", "1")
    if str(version) != "1":
        raise FileError(f"{path.name}: fileFormatVersion {version!r} is not supported (use \"1\")")
    sets = data["parameterSets"]
    if not sets:
        raise FileError(f"{path.name}: parameterSets is empty")
    for set_name, values in sets.items():
        if not isinstance(values, dict):
            raise FileError(f"{path.name}: parameter set {set_name!r} must be an object of "
                                 f"name: value, got {type(values).__name__}")
    if name is not None:
        if name not in sets:
            raise FileError(f"{path.name} has no parameter set {name!r} "
                                 f"(sets: {', '.join(sets)})")
        return {name: sets[name]}
    return dict(sets)
