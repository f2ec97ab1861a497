"""The files an input refers to (an OBJ's MTL files and texture images, a glTF's buffers and
images), read safely.

Only regular files inside the input's folder (or below it) are read, each up to a bound
(:mod:`.limits`): a name that leads elsewhere (``mtllib /dev/zero``, ``../../etc/passwd``, a link
out of the folder), to a folder, a pipe or a device, or to a file too large is skipped, and the
skip is reported as a one-line warning naming it. The same rules serve the loader (a trimesh
resolver) and the check that no output overwrites a file the input uses.
"""

import errno
import io
import json
import os
import re
import stat
from pathlib import Path
from urllib.parse import unquote

from . import limits

#: Why a referenced file was not read, as warnings say it.
OUTSIDE = "it is not inside the model's folder"
NOT_REGULAR = "it is not a regular file (a folder, a pipe or a device)"
MISSING = "it is missing"
UNREADABLE = "it cannot be read"


def too_large(limit):
    return f"it is larger than {limit >> 20} MiB"


class ReferencedFileError(OSError):
    """A file an input names that is not read; the message names it and says why."""

    def __str__(self):
        return str(self.strerror)


class InputFolder:
    """The folder of an input file, through which every file it names is looked up and read.

    Parameters
    ----------
    path : str or Path
        The input file.

    Attributes
    ----------
    used : set of Path
        Resolved paths of the files the input refers to that exist and were allowed (read or
        not): with the input itself, the files an output must never overwrite.
    problems : dict of str to str
        Each name that was not read, with the reason, in the order met.
    """

    def __init__(self, path):
        self.input = Path(path)
        self.root = self.input.parent.resolve()
        self.used = set()
        self.problems = {}
        self._read = {}  # name -> bytes: each file named is read once, however often it is named

    def files(self):
        """The input and every file it refers to that exists: what outputs must not overwrite."""
        return {self.input.resolve(), *self.used}

    def _candidates(self, name):
        name = name.strip()
        # the name as written, without a leading slash, and its last part: asset-store files name
        # textures by the absolute path (often a Windows one) on the author's machine
        yield name
        yield name.lstrip("/\\")
        yield re.split(r"[/\\]", name)[-1]

    def lookup(self, name, limit=None):
        """Where a name leads, when it may be read (and, given ``limit``, is no larger).

        Returns
        -------
        path : Path or None
            The resolved regular file inside the folder, or None.
        problem : str or None
            Why not, when path is None.
        """
        problem = None
        for candidate in self._candidates(str(name)):
            if not candidate or "\0" in candidate:
                continue
            try:
                resolved = (self.root / candidate).resolve()
            except (OSError, RuntimeError):  # a link loop
                problem = problem or UNREADABLE
                continue
            if not resolved.is_relative_to(self.root):
                problem = problem or OUTSIDE
                continue
            try:
                info = os.stat(resolved)
            except FileNotFoundError:
                continue
            except OSError:
                problem = problem or UNREADABLE
                continue
            if not stat.S_ISREG(info.st_mode):
                problem = problem or NOT_REGULAR
                continue
            self.used.add(resolved)
            if limit is not None and info.st_size > limit:
                return None, too_large(limit)
            return resolved, None
        return None, problem or MISSING

    def read(self, name, limit=limits.MAX_REFERENCED_BYTES):
        """The bytes of a file the input names.

        Raises
        ------
        ReferencedFileError
            When it is not read (missing, outside the folder, not a regular file, too large),
            its message "the file it names, NAME, ..."; the reason is kept in :attr:`problems`.
        """
        key = (str(name).strip(), limit)
        if key in self._read:
            return self._read[key]
        if str(name).strip() in self.problems:  # refused already: not looked up again
            return self._refuse(name, self.problems[str(name).strip()])
        data = self._read_once(name, limit)
        self._read[key] = data
        return data

    def _read_once(self, name, limit):
        path, problem = self.lookup(name)
        if path is None:
            return self._refuse(name, problem)
        try:
            # O_NONBLOCK: were the file swapped for a pipe since the check, opening must not hang
            handle = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
        except OSError:
            return self._refuse(name, UNREADABLE)
        with os.fdopen(handle, "rb") as stream:
            info = os.fstat(stream.fileno())
            if not stat.S_ISREG(info.st_mode):
                return self._refuse(name, NOT_REGULAR)
            if info.st_size > limit:
                return self._refuse(name, too_large(limit))
            data = stream.read(limit + 1)
        if len(data) > limit:
            return self._refuse(name, too_large(limit))
        pixels = image_size(data)
        if pixels is not None and pixels[0] * pixels[1] > limits.MAX_TEXTURE_PIXELS:
            return self._refuse(name, f"it is an image of {pixels[0]} x {pixels[1]} pixels, more than the "
                                      f"{limits.MAX_TEXTURE_PIXELS / 1e6:.0f} million a texture may have")
        return data

    def _refuse(self, name, problem):
        self.problems.setdefault(str(name).strip(), problem)
        raise ReferencedFileError(errno.ENOENT if problem == MISSING else errno.EACCES,
                                  f"the file it names, {str(name).strip()}, is not read: {problem}")


#: How image files start (PNG, JPEG, GIF, BMP, TIFF, WebP): only these are looked into.
_IMAGE_MAGIC = (b"\x89PNG", b"\xff\xd8\xff", b"GIF8", b"BM", b"II*\0", b"MM\0*", b"RIFF")


def image_size(data):
    """(width, height) in pixels of image bytes, from their header alone (nothing is decoded),
    or None when they are no image this can tell."""
    if not data.startswith(_IMAGE_MAGIC):
        return None

    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(io.BytesIO(data)) as image:
            return image.size
    except (UnidentifiedImageError, OSError, ValueError, Image.DecompressionBombError):
        return None


def trimesh_resolver(folder):
    """A trimesh resolver that reads only what :class:`InputFolder` allows."""
    return _safe_resolver_class()(folder)


def _safe_resolver_class():
    """The resolver class, made on first use (trimesh is imported only then). It is this module's
    ``SafeResolver`` (see :func:`__getattr__`), so a loaded scene, which keeps its resolver,
    still pickles for worker processes."""
    cls = globals().get("_SafeResolver")
    if cls is not None:
        return cls
    from trimesh.resolvers import FilePathResolver

    class SafeResolver(FilePathResolver):
        def __init__(self, folder, prefix=""):
            super().__init__(str(folder.input))
            self.folder = folder
            self.prefix = prefix

        def get(self, name):
            return self.folder.read(self.prefix + str(name))

        def namespaced(self, namespace):
            return type(self)(self.folder, f"{self.prefix}{namespace.strip('/')}/")

        def write(self, name, data):
            raise ReferencedFileError(errno.EACCES, f"reading {self.folder.input.name} writes nothing")

    SafeResolver.__module__ = __name__
    SafeResolver.__qualname__ = "SafeResolver"
    globals()["_SafeResolver"] = SafeResolver
    return SafeResolver


def __getattr__(name):
    if name == "SafeResolver":
        return _safe_resolver_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


_MTLLIB = re.compile(rb"^[ \t]*mtllib[ \t]+(.+?)[ \t]*\r?$", re.M)
_TEXTURE = re.compile(r"^[ \t]*map_\w+[ \t]+(?:-\S+[ \t]+\S+[ \t]+)*(.+?)[ \t]*$", re.M)


def obj_references(folder, data):
    """Check the MTL files and texture images an OBJ names, as warnings.

    Reads each MTL through ``folder`` (bounded); records every file found in ``folder.used``.

    Parameters
    ----------
    folder : InputFolder
    data : bytes
        The OBJ file's content.

    Returns
    -------
    list of str
        One line per file that is missing or skipped.
    """
    warnings = []
    # each MTL read once and each texture looked up once, however often they are named
    for mtl_name in dict.fromkeys(m.decode("utf-8", "replace") for m in _MTLLIB.findall(data)):
        try:
            mtl_text = folder.read(mtl_name, limits.MAX_MTL_BYTES).decode("utf-8", errors="replace")
        except ReferencedFileError:
            problem = folder.problems.get(mtl_name.strip(), MISSING)
            if problem == MISSING:
                warnings.append(f"material file {mtl_name} is missing: parts load without materials")
            else:
                warnings.append(f"material file {mtl_name} is skipped: {problem}; parts load without "
                                "materials")
            continue
        textures = []
        for image in dict.fromkeys(_TEXTURE.findall(mtl_text)):
            path, problem = folder.lookup(image, limits.MAX_REFERENCED_BYTES)
            if path is None:
                if problem == MISSING:
                    textures.append(f"texture {image} named in {mtl_name} is missing: geometry and UVs "
                                    "are still resized")
                else:
                    textures.append(f"texture {image} named in {mtl_name} is skipped: {problem}; "
                                    "geometry and UVs are still resized")
                folder.problems.setdefault(image.strip(), problem)
        warnings += textures[: limits.MAX_WARNINGS_A_KIND]
        if len(textures) > limits.MAX_WARNINGS_A_KIND:
            warnings.append(f"{len(textures) - limits.MAX_WARNINGS_A_KIND} more textures named in {mtl_name} are "
                            f"missing or skipped (the first {limits.MAX_WARNINGS_A_KIND} are named above)")
    return warnings


def gltf_references(folder, tree):
    """Look up the external buffers and images a glTF's JSON names (``uri`` not ``data:``)."""
    for key in ("buffers", "images"):
        for item in tree.get(key) or ():
            uri = item.get("uri") if isinstance(item, dict) else None
            if isinstance(uri, str) and not uri.startswith("data:"):
                folder.lookup(unquote(uri))


def input_files(path):
    """The input and every file it refers to that exists: what no output may overwrite.

    Cheap: names are looked up, not read (an OBJ's MTL files are read for their texture names,
    within the bounds). For formats that refer to no other file it is the input alone.

    Returns
    -------
    set of Path
        Resolved paths.
    """
    path = Path(path)
    folder = InputFolder(path)
    kind = path.suffix.lower().lstrip(".")
    try:
        if kind == "obj" and path.is_file():
            with open(path, "rb") as stream:
                obj_references(folder, stream.read())
        elif kind == "gltf" and path.is_file():
            with open(path, "rb") as stream:
                tree = json.loads(stream.read(limits.MAX_REFERENCED_BYTES).decode("utf-8", "replace"))
            if isinstance(tree, dict):
                gltf_references(folder, tree)
    except (OSError, ValueError, RecursionError):
        pass  # a broken input is refused when it is read; here it refers to nothing
    return folder.files()
