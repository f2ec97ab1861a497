"""Whether a resized mesh can be written in 32-bit floats, the precision of mesh formats.

A size can be fine for the engine (float64) and still not survive the file: ``--width 1e300``
overflows to infinity, ``--width 1e-300`` on a box whose width can shrink to nothing rounds to
0, and a tiny part resized a million-fold loses its features to rounding. Such sizes are refused
before anything is written (:data:`.limits.FLOAT32_EXTENT`, :data:`.limits.FLOAT32_FEATURE`).
"""

from dataclasses import dataclass

import numpy as np

from ..core import ResizeError
from . import limits, units

#: Formats whose readers hold 32-bit floats (OBJ and OFF are text, but every reader we check them
#: with, and the GPU they end on, uses 32-bit floats too; one rule for every mesh output).
FLOAT32_FORMATS = ("stl", "glb", "gltf", "3mf", "ply", "obj", "off")


@dataclass
class Unrepresentable:
    """A resized axis that 32-bit floats cannot hold.

    axis : int
        In the analysis frame.
    target : float
        The size asked (file units).
    achieved : float
        The extent it would come out as (may be inf or 0), file units.
    error : float
        The largest rounding of a coordinate along the axis, file units.
    allowed : float
        What rounding is allowed there.
    overflow : bool
        Coordinates beyond the largest 32-bit float.
    """

    axis: int
    target: float
    achieved: float
    error: float
    allowed: float
    overflow: bool

    @property
    def loses_features(self):
        return not self.overflow and self.error > self.allowed


def _round_trip(points, matrix):
    """Points written through a similarity in 32-bit floats and read back (float64)."""
    with np.errstate(over="ignore", invalid="ignore"):
        written = units.apply(matrix, points).astype(np.float32).astype(np.float64)
        return units.apply(np.linalg.inv(matrix), written)


class _Columns:
    """Columns of points written in 32-bit floats and read back, made when asked for (the
    round trip of an identity frame, one axis at a time)."""

    def __init__(self, points):
        self.points = points

    def __getitem__(self, key):
        rows, column = key
        with np.errstate(over="ignore", invalid="ignore"):
            return self.points[rows, column].astype(np.float32).astype(np.float64)


def float32_problems(analysis, before, after, size, matrix=None):
    """The resized axes whose size a 32-bit-float file cannot hold.

    Parameters
    ----------
    analysis : core Analysis
        Of the input (for its frame).
    before, after : (n, 3) float
        The input's and the resized vertices (file frame and unit; only those faces use).
    size : sequence of 3 (float or None)
        Target extents along the analysis frame's axes, file units; None for axes kept.
    matrix : (4, 4) float, optional
        The output's unit and up conversion (:func:`.units.output_frame`).

    Returns
    -------
    list of Unrepresentable
        Empty when every resized axis survives: its extent within
        :data:`.limits.FLOAT32_EXTENT` of the target (relative) and no coordinate moved by more
        than :data:`.limits.FLOAT32_FEATURE` of the model's largest extent (where the input
        itself is coarser in 32-bit floats, twice its own rounding is allowed, relative to its
        extent and absolute for coordinates).
    """
    matrix = np.eye(4) if matrix is None else np.asarray(matrix, dtype=np.float64)
    before_file = np.asarray(before, dtype=np.float64)
    after_file = np.asarray(after, dtype=np.float64)
    if analysis.frame is None and np.array_equal(matrix, np.eye(4)):
        # written as they are: each resized axis' column alone, no matrix products
        before, after = before_file, after_file
        back_before, back_after = _Columns(before_file), _Columns(after_file)
    else:
        with np.errstate(over="ignore", invalid="ignore"):
            before = analysis.frame_vertices(before_file)
            after = analysis.frame_vertices(after_file)
            back_before = analysis.frame_vertices(_round_trip(before_file, matrix))
            back_after = analysis.frame_vertices(_round_trip(after_file, matrix))
    model_size = max(float(np.ptp(before[:, i])) for i in range(3)) if len(before) else 0.0
    problems = []
    for i, target in enumerate(size):
        if target is None:
            continue
        target = float(target)
        with np.errstate(over="ignore", invalid="ignore"):
            achieved = float(np.ptp(back_after[:, i])) if len(after) else 0.0
            error = float(np.max(np.abs(back_after[:, i] - after[:, i]))) if len(after) else 0.0
            own_error = float(np.max(np.abs(back_before[:, i] - before[:, i]))) if len(before) else 0.0
            own_extent = float(np.ptp(before[:, i])) if len(before) else 0.0
            own_relative = abs(float(np.ptp(back_before[:, i])) - own_extent) / own_extent if own_extent else 0.0
        overflow = not (np.isfinite(achieved) and np.isfinite(error))
        allowed = max(limits.FLOAT32_FEATURE * model_size, 2 * own_error)
        extent_ok = abs(achieved - target) <= max(limits.FLOAT32_EXTENT, 2 * own_relative) * target
        if overflow or not extent_ok or error > allowed:
            problems.append(Unrepresentable(i, target, achieved, error, allowed, overflow))
    return problems


def describe(problem, kind, unit="", per_file_unit=1.0):
    """Why the size of an axis cannot be written as ``kind``, in words ("an STL file holds 32-bit
    floats, and coordinates that large overflow them").

    Parameters
    ----------
    problem : Unrepresentable
    kind : str
        The output format.
    unit : str
        The unit the user typed sizes in; ``per_file_unit`` of them make one file unit.
    """
    unit = f" {unit}" if unit else ""
    article = "an" if kind in ("stl", "obj", "off") else "a"
    where = f"{article} {kind.upper()} file holds 32-bit floats"
    if problem.overflow:
        return f"{where}, and coordinates that large overflow them"
    if problem.loses_features:
        return (f"{where}, in which coordinates that large are off by "
                f"{problem.error * per_file_unit:.3g}{unit}, and the features would lose their shape")
    return f"{where}, in which it would come out as {problem.achieved * per_file_unit:.6g}{unit}"


def refuse_unrepresentable(analysis, mesh, resized, size, kind, matrix=None, names=("x", "y", "z"),
                           unit="", per_file_unit=1.0):
    """Raise when a resized mesh cannot be written as ``kind`` at the sizes asked.

    Parameters
    ----------
    analysis : core Analysis
    mesh, resized : core Mesh
        The input and its resized copy (same faces).
    size : sequence of 3 (float or None)
        Targets in file units along the analysis frame's axes.
    kind : str
        The output format; formats not in :data:`FLOAT32_FORMATS` are not checked here.
    names : sequence of 3 str
        How the user calls the axes.
    unit, per_file_unit
        See :func:`describe`.

    Raises
    ------
    ResizeError
        With ``axis`` set (a size that cannot be reached: exit code 3), the message from
        :func:`describe`.
    """
    if kind not in FLOAT32_FORMATS or all(s is None for s in size):
        return
    used = np.zeros(mesh.num_vertices, dtype=bool)  # a mask, not np.unique: no sort of every corner
    used[mesh.faces.ravel()] = True
    if used.all():  # no copies
        problems = float32_problems(analysis, mesh.vertices, resized.vertices, size, matrix)
    else:
        problems = float32_problems(analysis, mesh.vertices[used], resized.vertices[used], size, matrix)
    if problems:
        first = problems[0]
        raise ResizeError(axis=first.axis, target=first.target, reason="float32",
                          detail=describe(first, kind, unit, per_file_unit)).worded(names, unit, per_file_unit)
