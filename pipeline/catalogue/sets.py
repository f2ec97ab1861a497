"""Parameter sets: OpenSCAD's Customizer JSON read and checked, output formats, the folder name of a set."""

import hashlib
import json
import re
from pathlib import Path

from ..params import ParameterError
from .names import INDEX_NAME, MANIFEST_NAME, OUTPUTS


class CatalogueError(ParameterError):
    """Bad catalogue input (parameter sets, formats, source): one line that says what is wrong."""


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
    CatalogueError
        For a missing or malformed file, or an unknown set name (the message lists the sets).
    """
    path = Path(path)
    if not path.is_file():
        raise CatalogueError(f"no such parameter file: {path}")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise CatalogueError(f"{path.name}: not a text file") from None
    except json.JSONDecodeError as error:
        raise CatalogueError(f"{path.name}: not valid JSON: {error.msg} at line {error.lineno} "
                             f"column {error.colno}") from None
    except RecursionError:
        raise CatalogueError(f"{path.name}: nested too deeply to be parameter sets") from None
    except ValueError:  # Python refuses integers of more than 4300 digits
        raise CatalogueError(f"{path.name}: holds a number too long to be a size (thousands of digits)") from None
    if not isinstance(data, dict) or not isinstance(data.get("parameterSets"), dict):
        raise CatalogueError(f"{path.name}: expected OpenSCAD parameter sets: "
                             '{"fileFormatVersion": "1", "parameterSets": {"name": {...}}}')
    version = data.get("fileFormatVersion", "1")
    if str(version) != "1":
        raise CatalogueError(f"{path.name}: fileFormatVersion {version!r} is not supported (use \"1\")")
    sets = data["parameterSets"]
    if not sets:
        raise CatalogueError(f"{path.name}: parameterSets is empty")
    for set_name, values in sets.items():
        if not isinstance(values, dict):
            raise CatalogueError(f"{path.name}: parameter set {set_name!r} must be an object of "
                                 f"name: value, got {type(values).__name__}")
    if name is not None:
        if name not in sets:
            raise CatalogueError(f"{path.name} has no parameter set {name!r} "
                                 f"(sets: {', '.join(sets)})")
        return {name: sets[name]}
    return dict(sets)


def parse_formats(formats):
    """A tuple of output formats from "stl,glb,step" or a sequence, checked and deduplicated."""
    if isinstance(formats, str):
        formats = [f for f in formats.split(",")]
    out = []
    for fmt in formats:
        fmt = fmt.strip().lower().lstrip(".")
        fmt = "step" if fmt == "stp" else fmt
        if fmt not in OUTPUTS:
            raise CatalogueError(f"unknown output format {fmt or '(empty)'!r} (use {', '.join(OUTPUTS)})")
        if fmt not in out:
            out.append(fmt)
    if not out:
        raise CatalogueError("no output format given")
    return tuple(out)


#: Longest folder and file stem made from a set's name: file names may be 255 bytes, and a
#: variant's files add their extension, a temporary file's prefix and suffix to the stem.
MAX_SLUG_CHARS = 64


#: Names a variant's folder may not take: the run's own files beside the variant folders, and
#: the device names Windows reserves in every folder (with any extension).
RUN_FILES = (MANIFEST_NAME, INDEX_NAME)


WINDOWS_DEVICES = {"con", "prn", "aux", "nul", *(f"com{k}" for k in range(1, 10)),
                   *(f"lpt{k}" for k in range(1, 10))}


def slugify(name):
    """A file-system-safe name for a variant's folder and files, whatever the set's name.

    ASCII letters, digits, ``.``, ``_`` and ``-`` only, never hidden, at most
    :data:`MAX_SLUG_CHARS` (a longer name is cut and ends in 8 hex digits of its hash, so two long
    names stay apart), never one of the run's own files (``manifest.json`` becomes
    ``manifest-json``) or a Windows device name.
    """
    slug = re.sub(r"[^A-Za-z0-9._-]+", "-", str(name)).strip("-.") or "variant"
    if slug.lower() in RUN_FILES:
        slug = slug.replace(".", "-")
    if slug.split(".")[0].lower() in WINDOWS_DEVICES:
        slug = f"{slug}-set"
    if len(slug) > MAX_SLUG_CHARS:
        tag = hashlib.sha256(str(name).encode("utf-8", "surrogatepass")).hexdigest()[:8]
        slug = f"{slug[:MAX_SLUG_CHARS - 9].rstrip('-.')}-{tag}"
    return slug
