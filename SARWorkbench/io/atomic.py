"""Atomic writes: a temporary file beside the target, renamed into place, so a failure or a kill
leaves no half-written output; temporaries a killed writer left behind are removed later.

A temporary is named ``.NAME.sar-HOST-PID-XXXXXXXX.tmp``: hidden, after the file it becomes,
with the writer's host (a short hash of its name) and process id, so the next write into that
folder can tell a temporary whose writer is gone (removed) from one being written (kept).
"""

import contextlib
import hashlib
import os
import re
import socket
import stat
import tempfile
import time
from pathlib import Path

from . import limits
from .errors import FileError


def _file_error(message):
    return FileError(message)


def _read_umask():
    # reading the umask means setting it; do it once, at import, before any threads write
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_UMASK = _read_umask()

#: This machine, as temporary names carry it (8 hex digits of its name's hash).
HOST_TAG = hashlib.sha1(socket.gethostname().encode("utf-8", "replace")).hexdigest()[:8]

#: Our temporaries: ``.NAME.sar-HOST-PID-RANDOM.tmp``, and those of earlier versions, named by
#: mkstemp alone: ``.NAME.RANDOM.tmp`` (8 characters of its alphabet).
TEMP_NAME = re.compile(r"^\..+\.sar-(?P<host>[0-9a-f]{8})-(?P<pid>\d+)-[a-z0-9_]+\.tmp$")
LEGACY_TEMP_NAME = re.compile(r"^\..+\.[a-z0-9_]{8}\.tmp$")

#: Folders whose stale temporaries this process has removed already (once per folder is enough:
#: only a killed writer leaves any).
_CLEANED = set()


def temp_prefix(path):
    """The start of a temporary name for ``path`` (mkstemp adds the random part and ``.tmp``)."""
    name = Path(path).name[: limits.TEMP_NAME_CHARS]
    return f".{name}.sar-{HOST_TAG}-{os.getpid()}-"


def _writer_is_gone(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # alive, another user's
        return False
    except OSError:
        return False
    return False


def is_stale_temp(name, age_seconds):
    """Whether a file in a folder is a temporary of ours that nobody will finish.

    Parameters
    ----------
    name : str
        The file's name.
    age_seconds : float
        Time since it was last modified.
    """
    match = TEMP_NAME.match(name)
    if match is not None:
        if match["host"] == HOST_TAG and int(match["pid"]) != os.getpid() and _writer_is_gone(int(match["pid"])):
            return True
        return age_seconds > limits.STALE_TEMP_SECONDS
    return LEGACY_TEMP_NAME.match(name) is not None and age_seconds > limits.STALE_TEMP_SECONDS


def remove_stale_temps(folder):
    """Remove the temporaries of ours in ``folder`` whose writers were killed.

    Returns
    -------
    list of str
        The names removed (nothing else is touched: only regular files named as ours).
    """
    removed = []
    now = time.time()
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        if not entry.name.endswith(".tmp") or not entry.name.startswith("."):
            continue
        try:
            info = entry.stat(follow_symlinks=False)
        except OSError:
            continue
        if stat.S_ISREG(info.st_mode) and is_stale_temp(entry.name, now - info.st_mtime):
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(entry.name)
    return removed


def _clean_once(folder):
    key = os.path.abspath(folder)
    if key not in _CLEANED:
        _CLEANED.add(key)
        remove_stale_temps(folder)


def file_identities(paths):
    """(device, inode) of each existing path (links followed): the same file under any name."""
    out = set()
    for path in paths or ():
        with contextlib.suppress(OSError, ValueError):
            info = os.stat(path)
            out.add((info.st_dev, info.st_ino))
    return out


def refuse_protected(targets, protect, why="it is one of the input's files"):
    """Raise FileError when a target is (a name of) one of the protected files.

    Parameters
    ----------
    targets : iterable of str or Path
    protect : iterable of str or Path
        Files that must not change (an input and every file it refers to).
    why : str
        Said after the file's name.
    """
    protected = file_identities(protect)
    if not protected:
        return
    for target in targets:
        if file_identities([target]) & protected:
            raise _file_error(f"refusing to overwrite {target}: {why} (choose another output)")


def atomic_write_all(files, protect=None):
    """Write several files so that a failure leaves none of them half-written or new.

    Every file goes to a temporary name first; only when all are written are they renamed into
    place, in the order given (put the main file last). They get the usual permissions (0666
    less the umask), not mkstemp's private 0600. Temporaries that killed writers left in these
    folders are removed first.

    Parameters
    ----------
    files : dict of Path to bytes, or to a function that writes the file's bytes to a stream
    protect : iterable of Path, optional
        Files that must not be written over (the input and the files it uses): a target that is
        one of them is refused before anything is written.

    Raises
    ------
    FileError
        When a folder cannot take a file, or a target is protected; nothing is left behind then.
    """
    files = {Path(p): d for p, d in files.items()}
    refuse_protected(files, protect)
    for folder in {p.parent for p in files}:
        _clean_once(folder)
    temps = []
    try:
        for path, data in files.items():
            handle, temp = tempfile.mkstemp(prefix=temp_prefix(path), suffix=".tmp", dir=path.parent)
            temps.append((temp, path))
            with os.fdopen(handle, "wb") as stream:
                if callable(data):  # writes itself, a piece at a time (a large STL)
                    data(stream)
                else:
                    stream.write(data)
            os.chmod(temp, 0o666 & ~_UMASK)
        for temp, path in temps:
            os.replace(temp, path)
    except OSError as error:
        failed = next((p for t, p in temps if os.path.exists(t)), next(iter(files), ""))
        raise _file_error(f"cannot write {failed}: {error.strerror or error}") from None
    finally:
        for temp, _ in temps:
            with contextlib.suppress(OSError):  # gone already, or a folder that refuses both
                os.unlink(temp)


def atomic_write(path, data, protect=None):
    """Write bytes to a temporary file in the same folder, then rename it over path.

    The file gets the usual permissions (0666 less the umask), not mkstemp's private 0600.
    Raises FileError when the folder cannot take it or ``path`` is one of ``protect``.
    """
    atomic_write_all({Path(path): data}, protect)
