"""Atomic writes: a temporary file beside the target, renamed into place, so a failure or a kill
leaves no half-written output; temporaries a killed writer left behind are removed later.

A temporary is named ``.NAME.sar-HOST-PID-XXXXXXXX.tmp``: hidden, after the file it becomes,
with the writer's host (a short hash of its name) and process id. Before a process makes a
temporary it records the name in its *marker* in that folder, ``.sar-HOST-PID.tmp``, and it
removes the marker when its writes there are done. The next write into the folder reads the
markers whose writer is gone (same host, that process id) or that are older than a day, removes
the temporaries listed in them, then the marker: only names this tool recorded are ever removed,
never a file because its name looks like one of ours.
"""

import contextlib
import hashlib
import os
import re
import secrets
import socket
import stat
import threading
import time
from pathlib import Path

from . import limits
from .errors import FileError


def _file_error(message):
    return FileError(message)


#: This machine, as temporary names carry it (8 hex digits of its name's hash).
HOST_TAG = hashlib.sha1(socket.gethostname().encode("utf-8", "replace")).hexdigest()[:8]

#: Our temporaries: ``.NAME.sar-HOST-PID-RANDOM.tmp``.
TEMP_NAME = re.compile(r"^\..+\.sar-(?P<host>[0-9a-f]{8})-(?P<pid>\d+)-[a-z0-9_]+\.tmp$")

#: A writer's marker, ``.sar-HOST-PID.tmp``: the first line is :data:`MARKER_HEADER`, then the
#: name of each temporary the writer made in that folder, one a line.
MARKER_NAME = re.compile(r"^\.sar-(?P<host>[0-9a-f]{8})-(?P<pid>\d+)\.tmp$")
MARKER_HEADER = b"# SARWorkbench: temporaries of an atomic write (removed once they are renamed)\n"

#: Folders whose stale temporaries this process has removed already (once per folder is enough:
#: only a killed writer leaves any).
_CLEANED = set()

#: This process' markers: folder -> names of its temporaries there not yet renamed or removed.
_OPEN = {}
_LOCK = threading.Lock()


def temp_prefix(path):
    """The start of a temporary name for ``path`` (a random part and ``.tmp`` follow)."""
    name = Path(path).name[: limits.TEMP_NAME_CHARS]
    return f".{name}.sar-{HOST_TAG}-{os.getpid()}-"


def marker_path(folder):
    """This process' marker in ``folder``."""
    return Path(folder) / f".sar-{HOST_TAG}-{os.getpid()}.tmp"


def writer_is_gone(pid):
    """Whether process ``pid`` (of this host) has ended: no such process, or a zombie (a killed
    writer whose parent died too stays one where nothing reaps orphans, as in some containers)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:  # alive, another user's (PermissionError), or not ours to ask
        return False
    try:
        with open(f"/proc/{pid}/stat", "rb") as stream:
            state = stream.read().rsplit(b")", 1)[1].split()[0]
    except (OSError, IndexError):  # no /proc (macOS): kill(0) said it runs
        return False
    return state in (b"Z", b"X")


def make_temp(path):
    """Create an empty temporary for ``path`` in its folder, recorded in this process' marker
    there first (so a kill at any moment leaves nothing the next write cannot find).

    Returns
    -------
    handle : int
        An open file descriptor, for writing; permissions 0666 less the umask.
    temp : Path
    """
    folder = Path(path).parent
    with _LOCK:
        names = _OPEN.setdefault(folder, set())
        try:
            for _ in range(100):
                temp = folder / f"{temp_prefix(path)}{secrets.token_hex(4)}.tmp"
                if temp.name in names or os.path.lexists(temp):
                    continue
                _record(folder, temp.name, first=not names)
                names.add(temp.name)
                flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
                return os.open(temp, flags, 0o666), temp
            raise FileExistsError(f"no free temporary name for {path}")
        except BaseException:
            if not names:
                _OPEN.pop(folder, None)
                with contextlib.suppress(OSError):
                    os.unlink(marker_path(folder))
            raise


def _record(folder, name, first):
    marker = marker_path(folder)
    flags = os.O_WRONLY | os.O_CREAT | os.O_APPEND | getattr(os, "O_CLOEXEC", 0)
    handle = os.open(marker, flags, 0o666)
    try:
        if first and os.fstat(handle).st_size == 0:
            os.write(handle, MARKER_HEADER)
        os.write(handle, name.encode("utf-8", "surrogateescape") + b"\n")
    finally:
        os.close(handle)


def release_temp(temp):
    """The temporary ``temp`` was renamed into place or removed: forget it, and remove this
    process' marker in its folder once nothing there is left to record."""
    temp = Path(temp)
    with _LOCK:
        names = _OPEN.get(temp.parent)
        if names is None:
            return
        names.discard(temp.name)
        if not names:
            del _OPEN[temp.parent]
            with contextlib.suppress(OSError):
                os.unlink(marker_path(temp.parent))


def _stale_marker(name, age_seconds):
    match = MARKER_NAME.match(name)
    if match is None:
        return False
    pid = int(match["pid"])
    if match["host"] == HOST_TAG and pid != os.getpid() and writer_is_gone(pid):
        return True
    return pid != os.getpid() and age_seconds > limits.STALE_TEMP_SECONDS


def remove_stale_temps(folder):
    """Remove the temporaries that killed writers recorded in their markers in ``folder``.

    Returns
    -------
    list of str
        The names removed: the recorded temporaries still there (regular files named as ours,
        of that writer) and their markers; nothing else is touched.
    """
    removed = []
    now = time.time()
    try:
        entries = [e for e in os.scandir(folder) if e.name.startswith(".sar-") and e.name.endswith(".tmp")]
    except OSError:
        return removed
    for entry in entries:
        try:
            info = entry.stat(follow_symlinks=False)
        except OSError:
            continue
        if not stat.S_ISREG(info.st_mode) or not _stale_marker(entry.name, now - info.st_mtime):
            continue
        if info.st_size > limits.MAX_MARKER_BYTES:
            continue
        try:
            with open(entry.path, "rb") as stream:
                lines = stream.read(limits.MAX_MARKER_BYTES).split(b"\n")
        except OSError:
            continue
        if lines[0] + b"\n" != MARKER_HEADER:
            continue  # not a marker of ours, whatever its name
        writer = MARKER_NAME.match(entry.name)
        for line in lines[1:]:
            name = line.decode("utf-8", "surrogateescape")
            match = TEMP_NAME.match(name)
            if (match is None or "/" in name or match["host"] != writer["host"]
                    or match["pid"] != writer["pid"]):
                continue
            path = os.path.join(folder, name)
            with contextlib.suppress(OSError):
                if stat.S_ISREG(os.lstat(path).st_mode):
                    os.unlink(path)
                    removed.append(name)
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


def refuse_long_name(path):
    """Raise FileError when a file name is longer than file systems take."""
    name = Path(path).name
    if len(os.fsencode(name)) > limits.MAX_NAME_BYTES:
        raise _file_error(f"cannot write {path}: its name is {len(os.fsencode(name))} bytes long, longer than "
                          f"{limits.MAX_NAME_BYTES} bytes (the most a file system takes)")


def refuse_unwritable_targets(targets):
    """Raise FileError, before anything is written, when a target cannot be renamed onto: a
    folder stands at its name, its name is too long, or two targets are one file."""
    seen = {}
    for target in targets:
        target = Path(target)
        refuse_long_name(target)
        try:
            info = os.lstat(target)
        except OSError:
            info = None
        if info is not None and stat.S_ISDIR(info.st_mode):
            raise _file_error(f"cannot write {target}: a folder of that name is in the way")
        same = file_identities([target])  # an existing file under two names is one file
        key = next(iter(same)) if same else (os.path.abspath(target.parent), target.name)
        if key in seen:
            raise _file_error(f"cannot write {target}: it is the same file as {seen[key]}, another "
                              "file of this output")
        seen[key] = target


def atomic_write_all(files, protect=None):
    """Write several files so that a failure leaves none of them half-written, new or changed.

    Every file goes to a temporary name first; only when all are written are they renamed into
    place, in the order given (put the main file last). A rename that fails after others
    succeeded puts the files back as they were (the ones replaced are kept under a second name
    until all are in place). They get the usual permissions (0666 less the umask). Temporaries
    that killed writers recorded in these folders are removed first.

    Parameters
    ----------
    files : dict of Path to bytes, or to a function that writes the file's bytes to a stream
    protect : iterable of Path, optional
        Files that must not be written over (the input and the files it uses): a target that is
        one of them is refused before anything is written.

    Raises
    ------
    FileError
        When a folder cannot take a file, a target is protected, a folder stands at a target's
        name or two targets are one file; nothing is left behind and nothing changed then.
    """
    files = {Path(p): d for p, d in files.items()}
    refuse_protected(files, protect)
    refuse_unwritable_targets(files)
    for folder in {p.parent for p in files}:
        _clean_once(folder)
    temps, backups, placed = [], {}, []
    current = next(iter(files), "")
    try:
        for path, data in files.items():
            current = path
            handle, temp = make_temp(path)
            temps.append((temp, path))
            with os.fdopen(handle, "wb") as stream:
                if callable(data):  # writes itself, a piece at a time (a large STL)
                    data(stream)
                else:
                    stream.write(data)
        for temp, path in temps:
            current = path
            backups[path] = _keep_old(path)
            os.replace(temp, path)
            placed.append(path)
    except OSError as error:
        _put_back(placed, backups)
        raise _file_error(f"cannot write {current}: {error.strerror or error}") from None
    except BaseException:
        _put_back(placed, backups)
        raise
    finally:
        for temp in [t for t, _ in temps] + [b for b in backups.values() if b is not None]:
            with contextlib.suppress(OSError):  # gone already, or a folder that refuses both
                os.unlink(temp)
            release_temp(temp)


def _keep_old(path):
    """A second name (a recorded temporary) for the file at ``path``, when there is one, so that
    it can be put back; None when there is none or the file system links no names."""
    if not os.path.lexists(path):
        return None
    handle, backup = make_temp(path)
    os.close(handle)
    try:
        os.unlink(backup)
        os.link(path, backup, follow_symlinks=False)
    except OSError:
        release_temp(backup)
        return None
    return backup


def _put_back(placed, backups):
    for path in reversed(placed):
        with contextlib.suppress(OSError):
            if backups.get(path) is not None:
                os.replace(backups[path], path)
            else:
                os.unlink(path)


def atomic_write(path, data, protect=None):
    """Write bytes to a temporary file in the same folder, then rename it over path.

    The file gets the usual permissions (0666 less the umask), not mkstemp's private 0600.
    Raises FileError when the folder cannot take it or ``path`` is one of ``protect``.
    """
    atomic_write_all({Path(path): data}, protect)
