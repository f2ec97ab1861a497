"""Parameter sets: OpenSCAD's Customizer JSON read and checked, output formats, the folder name of a set."""

import hashlib
import re

from SARWorkbench.io import parameter_sets
from SARWorkbench.io.errors import FileError

from ..params import ParameterError
from .names import INDEX_NAME, MANIFEST_NAME, OUTPUTS


class CatalogueError(ParameterError):
    """Bad catalogue input (parameter sets, formats, source): one line that says what is wrong."""


def read_parameter_sets(path, name=None):
    """:func:`SARWorkbench.io.parameter_sets.read_parameter_sets`, its refusals as
    :class:`CatalogueError` (bad catalogue input)."""
    try:
        return parameter_sets.read_parameter_sets(path, name)
    except FileError as error:
        raise CatalogueError(str(error)) from None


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
