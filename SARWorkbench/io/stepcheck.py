"""A STEP file's data section checked before OCC or FreeCAD parses it.

Their readers trust what they read: a coordinate ``NAN`` sent OCC into a loop that never ended,
200 000 nested parentheses overflowed its parser's stack, an entity that refers to itself (a
``FACE_BOUND`` bounding itself, an ``AXIS2_PLACEMENT_3D`` placed by itself) or a cycle of
duplicated instance names crashed the process. Here the file is read once, in bounded memory,
and refused with a line naming what is wrong and where when:

- a number is not finite (``NAN``, ``INF``, an exponent past what a double holds);
- parentheses nest deeper than :data:`.limits.MAX_STEP_NESTING` or do not balance;
- an instance name (``#12 = ...``) is defined twice;
- entities refer to each other in a cycle, or through chains deeper than
  :data:`.limits.MAX_STEP_REFERENCE_DEPTH`.
"""

import re

import numpy as np

from . import limits
from .errors import FileError

#: Strings ('...' with '' inside) and comments: their content is no syntax.
_STRING_OR_COMMENT = re.compile(rb"'(?:[^']|'')*'|/\*.*?\*/", re.S)
#: A bare word that is no keyword (keywords open a parenthesis) and no enumeration (.T.).
_NOT_FINITE = re.compile(rb"(?<![\w.#])[+-]?(?:NAN|INF|INFINITY|1\.#\w+)(?![\w.])(?!\s*\()", re.I)
#: A real number's exponent.
_EXPONENT = re.compile(rb"(?<![\w#])[+-]?\d+\.\d*E([+-]?\d+)", re.I)
#: Instance names: defined (followed by =) or referred to.
_INSTANCE = re.compile(rb"#(\d+)(\s*=)?")


def _refuse(path, what):
    return FileError(f"cannot read {path.name} as STEP: {what}")


def _line_of(data, offset):
    return data.count(b"\n", 0, offset) + 1


def check_step_data(path, data):
    """Refuse a STEP file's content that would hang or crash a STEP reader.

    Parameters
    ----------
    path : Path
        For the messages.
    data : bytes
        The whole file.

    Raises
    ------
    FileError
        Naming the line (and the instance) and what is wrong.
    """
    start = data.find(b"DATA;")
    if start < 0:
        raise _refuse(path, "it has no DATA section")
    # strings and comments blanked out, same length: offsets still give lines
    body = _STRING_OR_COMMENT.sub(lambda m: b"'" + b" " * (len(m.group()) - 2) + b"'"
                                  if m.group().startswith(b"'") else b" " * len(m.group()), data[start:])
    bad = _NOT_FINITE.search(body)
    if bad is not None:
        raise _refuse(path, f"line {_line_of(data, start + bad.start())} holds the number "
                      f"{bad.group().decode('ascii', 'replace')}, which is not a finite number")
    for match in _EXPONENT.finditer(body):
        if abs(int(match.group(1))) > limits.MAX_STEP_EXPONENT:
            raise _refuse(path, f"line {_line_of(data, start + match.start())} holds the number "
                          f"{match.group().decode('ascii', 'replace')}, beyond what a double holds")
    _check_nesting(path, data, start, body)
    _check_references(path, data, start, body)


def _check_nesting(path, data, start, body):
    depth = 0
    for first in range(0, len(body), limits.STEP_SCAN_BYTES):
        chunk = np.frombuffer(body, np.uint8, min(limits.STEP_SCAN_BYTES, len(body) - first), first)
        step = (chunk == ord("(")).astype(np.int32) - (chunk == ord(")"))
        level = np.cumsum(step) + depth
        if len(level) and (level.max() > limits.MAX_STEP_NESTING or level.min() < 0):
            at = int(np.flatnonzero((level > limits.MAX_STEP_NESTING) | (level < 0))[0])
            where = f"line {_line_of(data, start + first + at)}"
            if level[at] < 0:
                raise _refuse(path, f"{where} closes a parenthesis that was never opened")
            raise _refuse(path, f"{where} nests parentheses more than {limits.MAX_STEP_NESTING} deep")
        depth = int(level[-1]) if len(level) else depth


def _check_references(path, data, start, body):
    tokens = _INSTANCE.findall(body)
    if not tokens:
        return
    ids = np.array([t[0] for t in tokens]).astype(np.int64) if len(tokens) else np.empty(0, np.int64)
    is_definition = np.array([bool(t[1]) for t in tokens])
    defined = ids[is_definition]
    names, counts = np.unique(defined, return_counts=True)
    if (counts > 1).any():
        twice = int(names[counts > 1][0])
        at = _definitions(body, twice)[1]
        raise _refuse(path, f"line {_line_of(data, start + at)} defines #{twice} a second time (each instance "
                      "name is defined once)")
    # each reference belongs to the last definition before it
    owner = np.cumsum(is_definition) - 1
    refers = ~is_definition & (owner >= 0)
    source = owner[refers]
    target = np.searchsorted(names, ids[refers])
    known = (target < len(names)) & (names[np.minimum(target, len(names) - 1)] == ids[refers])
    node_of_definition = np.searchsorted(names, defined)  # definition order -> sorted node
    source, target = node_of_definition[source[known]], target[known]
    self_loop = source == target
    if self_loop.any():
        name = int(names[source[self_loop][0]])
        at = _definitions(body, name)[0]
        raise _refuse(path, f"line {_line_of(data, start + at)}: #{name} refers to itself")
    cycle = _a_cycle(path, names, source, target)
    if cycle:
        at = _definitions(body, cycle[0])[0]
        shown = ", ".join(f"#{c}" for c in cycle[:6]) + (", ..." if len(cycle) > 6 else "")
        raise _refuse(path, f"line {_line_of(data, start + at)}: #{cycle[0]} refers to itself through "
                      f"{len(cycle) - 1} other entit{'y' if len(cycle) == 2 else 'ies'} ({shown}, #{cycle[0]})")


def _definitions(body, name):
    return [m.start() for m in re.finditer(rb"#%d\s*=" % name, body)]


def _a_cycle(path, names, source, target):
    """The names of a cycle of references, in order, or [] when there is none.

    Entities that refer to nothing left are peeled off level by level; what stays refers to a
    cycle, which a walk along what stays then finds."""
    n = len(names)
    remaining = np.bincount(source, minlength=n)  # references each entity still has
    order = np.argsort(target, kind="stable")
    by_target, first = source[order], np.searchsorted(target[order], np.arange(n + 1))
    frontier = np.flatnonzero(remaining == 0)
    done = len(frontier)
    for _ in range(limits.MAX_STEP_REFERENCE_DEPTH):
        if not len(frontier):
            break
        counts = first[frontier + 1] - first[frontier]
        runs = np.repeat(first[frontier], counts) + (np.arange(int(counts.sum()))
                                                     - np.repeat(np.cumsum(counts) - counts, counts))
        referrers = by_target[runs]
        np.subtract.at(remaining, referrers, 1)
        frontier = np.unique(referrers[remaining[referrers] == 0])
        done += len(frontier)
    else:
        if len(frontier):
            raise _refuse(path, f"its entities refer to each other in chains more than "
                          f"{limits.MAX_STEP_REFERENCE_DEPTH} deep")
    if done == n:
        return []
    stuck = remaining > 0
    inside = stuck[source] & stuck[target]
    step = np.full(n, -1, np.int64)
    step[source[inside][::-1]] = target[inside][::-1]  # each one's first reference that stays
    node, seen = int(np.flatnonzero(stuck)[0]), {}
    while node not in seen:  # every node that stays refers to one that stays: a cycle is ahead
        seen[node] = len(seen)
        node = int(step[node])
    walk = list(seen)[seen[node]:]
    return [int(names[k]) for k in walk]
