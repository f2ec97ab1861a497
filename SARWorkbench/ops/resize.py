"""Resize a model file and write the result: the use case behind ``sar resize``.

Load, analyse, resize, check the result can be written as asked, write it atomically. A STEP
input written as STEP is resized as an exact solid (FreeCAD's Part); every other pair goes
through the mesh engine.
"""

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import io
from ..core import ResizeError, defaults, resize
from ..core.metrics import resize_normal_change
from ..core.pitch import pitch_layout
from ..core.resizing import axis_maps
from ..io import representable, units
from ..io.laidout import asset_with_copies
from ..io.names import STEP_FORMATS, parse_length, size_names
from .analyze import _quiet, analyze_file
from .sizes import file_sizes, scale_hint


@dataclass
class ResizeReport:
    """What :func:`resize_file` did.

    Sizes are in the input file's unit (``unit``), along its x, y, z, named by ``names``.

    Attributes
    ----------
    input, output : str
    unit, size_unit : str
        The file's unit and the unit sizes were given in.
    up : "y" or "z"
    output_unit, output_up : str
        What the written file states (a format may fix them: 3MF and STEP mm, Z up; glTF m, Y up).
    size_before, size_after : tuple of 3 float
    axes : dict
        Per size name: ``axis``, ``strategy``, ``min_extent``, ``max_extent`` (None when
        unbounded), ``num_active_slabs``, ``notes`` (mesh) or the exact resize's figures (STEP).
    resized : tuple of 3 bool
        Which axes were asked to change.
    normal_change_deg, max_normal_change_deg : float or None
        Area-weighted mean and largest turn of the triangles' normals (mesh resizes).
    converted : bool
        The written file's numbers are in another unit or up axis than the input's.
    format_states_unit : bool
        The output's format states its unit (3MF, STEP, glTF); STL, OBJ, PLY and OFF do not.
    exact : bool
        The result is the exact solid (STEP to STEP).
    step : dict or None
        The exact resize's own report (:func:`SARWorkbench.brep.stepfile.resize_step_file`).
    kind : str or None
        What the model is for (:mod:`SARWorkbench.core.function`), as the analysis took it.
    dimensions : dict
        Each named dimension set: ``{"before": length, "after": length}`` (file unit).
    ranges : list of dict
        Each run given a new length: ``axis``, ``lo``, ``hi``, ``length`` (file unit).
    warnings : list of str
    """

    input: str
    output: str
    unit: str
    size_unit: str
    up: str
    output_unit: str
    output_up: str
    size_before: tuple
    size_after: tuple
    axes: dict
    resized: tuple
    normal_change_deg: float = None
    max_normal_change_deg: float = None
    converted: bool = False
    format_states_unit: bool = True
    exact: bool = False
    step: dict = None
    kind: str = None
    dimensions: dict = field(default_factory=dict)
    ranges: list = field(default_factory=list)
    warnings: list = field(default_factory=list)

    @property
    def names(self):
        return size_names(self.up)

    def to_dict(self):
        """What ``sar resize --json`` prints."""
        names = self.names
        if self.exact:
            return {**self.step, "unit": "mm", "size_unit": self.size_unit, "up": self.up,
                    "size_before": dict(zip(names, self.step["size_before"])),
                    "size_after": dict(zip(names, self.step["size_after"])),
                    "axes": self.axes}
        return {
            "input": self.input, "output": self.output, "unit": self.unit, "size_unit": self.size_unit,
            "up": self.up, "output_unit": self.output_unit, "output_up": self.output_up,
            "size_before": dict(zip(names, self.size_before)), "size_after": dict(zip(names, self.size_after)),
            "axes": self.axes, "normal_change_deg": self.normal_change_deg,
            "max_normal_change_deg": self.max_normal_change_deg, "kind": self.kind,
            "dimensions": self.dimensions, "ranges": self.ranges, "warnings": self.warnings,
        }


def resize_file(input, output, *, width=None, depth=None, height=None, dims=None, ranges=None, kind=None,
                anchor=defaults.ANCHOR, uv=defaults.UV_MODE, up=None, unit=None, epsilon=defaults.EPSILON,
                short_run=defaults.SHORT_RUN, frame=None, status=None, patterns=defaults.PATTERNS):
    """Resize a model file to new overall sizes and write it.

    Parameters
    ----------
    input, output : str or Path
        The output's format follows its extension (STEP only from a STEP input: the exact solid).
    width, depth, height : float or str, optional
        New overall extents: a number in ``unit`` (else the file's unit) or a string naming its
        unit ("2600mm", "2.6m", "102in"). None keeps a size; at least one size, dimension or range
        is needed.
    dims : dict of str to (float or str), optional
        Named dimensions (``analysis.dimensions``: seat_height, arm_width...) to new lengths, in the
        same units as sizes; each change goes inside its dimension only.
    ranges : sequence of (axis, lo, hi, length), optional
        Runs of an axis ("x", "y", "z" of the file) between two coordinates (in the sizes' unit) to
        new lengths.
    kind : "seating", "bed", "table", "storage", "other" or None
        What the model is for, instead of what its geometry says.
    anchor : "min", "center" or "max"
        What stays put on each resized axis.
    uv : "gradient", "paper" or "off"
        The texture correction.
    up : "y", "z" or None
        The input's up axis (which of y and z is height); None takes what its format fixes.
    unit : str or None
        The unit of a file that states none, and of bare sizes.
    epsilon, short_run, frame
        As in :func:`.analyze_file`.
    patterns : "regular", "pitch" or "stretch"
        Rows of congruent elements (slats, spindles): kept whole with equal gaps, kept at their
        pitch with elements added or removed (meshes only: an exact solid's output refuses it),
        or stretched with the rest (:func:`SARWorkbench.core.resize`).
    status : callable or None
        Called with a short line before each step.

    Returns
    -------
    ResizeReport

    Raises
    ------
    ResizeError
        A size the model cannot reach (``unreachable``: exit code 3), worded in the user's size
        names and unit; or bad sizes (exit code 2).
    FileError
        A file that cannot be read or written as asked; the output is checked before any work.
    """
    requested = {"width": width, "depth": depth, "height": height}
    dims, ranges = dict(dims or {}), list(ranges or [])
    if all(v is None for v in requested.values()) and not (dims or ranges):
        raise ResizeError("give at least one of width, depth, height, a dimension or a range")
    input, output, status = Path(input), Path(output), status or _quiet
    out_kind = output.suffix.lower().lstrip(".")
    if out_kind not in STEP_FORMATS:
        io.file_format(output, io.WRITE_FORMATS, "write")
    io.check_output(output, input)  # before any work: a bad output fails fast
    if patterns not in defaults.PATTERN_MODES:
        raise ResizeError(f"unknown patterns mode {patterns!r}; use {', '.join(defaults.PATTERN_MODES)}")
    options = {"epsilon": epsilon, "short_run": short_run, "frame": frame, "patterns": patterns}
    if out_kind in STEP_FORMATS:
        if patterns == "pitch":
            raise ResizeError("--patterns pitch adds or removes elements of meshes; a STEP output is the exact "
                              "solid resized, its features kept: use --patterns regular or stretch")
        if dims or ranges:
            raise ResizeError("named dimensions and ranges resize meshes: a STEP output is the solid resized "
                              "by its width, depth and height")
        return _resize_step(input, output, requested, anchor, up, unit, options, status)
    if patterns == "pitch" and input.suffix.lower().lstrip(".") in STEP_FORMATS:
        raise ResizeError("--patterns pitch copies elements of meshes; a STEP input's solids are written as "
                          "they are: use --patterns regular or stretch")
    # by pitch a row may gain triangles: written through a scene, not a GLB's own arrays
    found = analyze_file(input, up=up, unit=unit, kind=kind, output_kind=None if patterns == "pitch" else out_kind,
                         status=status, **options)
    asset, an, up = found.asset, found.analysis, found.up
    names = size_names(up)
    # a bare number is checked against the model's scale unless the user chose its unit
    scale_check = an.extents if an.frame is None and unit is None else None
    size = file_sizes(requested, up, found.size_unit, found.unit, scale_check)
    per_size_unit = 1.0 / units.scale_factor(found.size_unit, found.unit)
    per_file_unit = units.scale_factor(found.size_unit, found.unit)
    dims = {name: _file_length(name, value, found.size_unit, found.unit) for name, value in dims.items()}
    ranges = [(axis, float(lo) * per_file_unit, float(hi) * per_file_unit,
               _file_length(f"the range {axis} {lo}..{hi}", length, found.size_unit, found.unit))
              for axis, lo, hi, length in ranges]
    status("resizing")
    try:
        out = resized_mesh(asset.mesh, an, size, [out_kind], found.unit, up, anchor=anchor, uv=uv, dims=dims,
                           ranges=ranges, names=names, size_unit=found.size_unit, per_size_unit=per_size_unit)
    except ResizeError as error:
        worded = error.worded(names, found.size_unit, per_size_unit)
        hint = _hint(worded, requested, names, found.unit, scale_check)
        raise (ResizeError(f"{worded}; {hint}", worded.axis, worded.minimum, worded.maximum, worded.target,
                           reason=worded.reason, detail=worded.detail) if hint else worded) from None
    saved_asset, saved = asset, out
    if patterns == "pitch" and not (dims or ranges):
        laid, vertex_source, face_source = pitch_layout(an, out, axis_maps(an, size, anchor))
        if laid is not out:
            saved_asset, saved = asset_with_copies(asset, laid, vertex_source, face_source)
    status(f"writing {output.name}")
    written = io.save(saved_asset, saved, output, unit=found.unit, up=up)
    # the figures it reports, from the analysis and the triangles that turn (not the full report)
    # (a dimension's map is not the sizes' one: then every triangle's normal is computed)
    figures = resize_normal_change(asset.mesh, out, an, None if dims or ranges else size)
    warnings = list(found.warnings)
    if found.unit_note and (found.size_unit != found.unit or out_kind in units.FORMAT_UNIT):
        warnings.append(found.unit_note)
    axes = {names[i]: {"axis": a.name, "strategy": a.strategy, "min_extent": a.min_extent,
                       "max_extent": None if math.isinf(a.max_extent) else a.max_extent,
                       "num_active_slabs": len(a.active_slabs), "notes": list(a.notes)}
            for i, a in enumerate(an.axes)}
    return ResizeReport(
        str(input), str(output), found.unit, found.size_unit, up, written["unit"], written["up"],
        tuple(figures["extents_before"]), tuple(figures["extents_after"]), axes,
        tuple(s is not None for s in size), figures["normal_change_deg"], figures["max_normal_change_deg"],
        converted=not np.array_equal(written["matrix"], np.eye(4)), format_states_unit=out_kind in units.FORMAT_UNIT,
        kind=an.kind, dimensions={name: {"before": an.dimension(name).length, "after": value}
                                  for name, value in dims.items()},
        ranges=[{"axis": axis, "lo": lo, "hi": hi, "length": length} for axis, lo, hi, length in ranges],
        warnings=warnings)


def resized_mesh(mesh, analysis, size, formats, unit, up, *, anchor=defaults.ANCHOR, uv=defaults.UV_MODE,
                 dims=None, ranges=None, names=("x", "y", "z"), size_unit="", per_size_unit=1.0):
    """The in-memory half of resizing a file (what :func:`resize_file` and a catalogue's variants
    share): the mesh resized, and refused when a format it is written in cannot hold it.

    Parameters
    ----------
    mesh : core Mesh
    analysis : core Analysis
        The mesh's analysis.
    size : sequence of 3 (float or None)
        Targets along the analysis frame's axes, in the file's unit.
    formats : sequence of str
        The output formats (``"stl"``, ``"glb"``...); 32-bit float ones are checked.
    unit : str
        The file's unit.
    up : "y" or "z"
        The file's up axis (a format may write another: glTF is Y up, 3MF Z up).
    anchor, uv, dims, ranges
        As :func:`SARWorkbench.core.resize` takes them.
    names, size_unit, per_size_unit
        How a refusal words the axes and lengths (:func:`SARWorkbench.io.representable.describe`).

    Returns
    -------
    core Mesh

    Raises
    ------
    ResizeError
        The size cannot be reached, or cannot be held by one of ``formats``.
    """
    out = resize(mesh, analysis, size, anchor=anchor, uv=uv, dims=dims, ranges=ranges)
    for fmt in formats:
        representable.refuse_unrepresentable(analysis, mesh, out, size, fmt, units.output_frame(fmt, unit, up)[0],
                                             names=names, unit=size_unit, per_file_unit=per_size_unit)
    return out


def _file_length(name, value, size_unit, file_unit):
    """A length as given (a number in the sizes' unit, or a string naming its unit) in the file's unit."""
    try:
        number, unit = parse_length(value)
    except ValueError as error:
        raise ResizeError(f"{name}: {error}") from None
    return number * units.scale_factor(unit or size_unit, file_unit)


def _hint(refusal, requested, names, file_unit, extents):
    """The unit a refused bare size probably meant (:func:`.sizes.scale_hint`), or None."""
    if extents is None or refusal.axis is None or refusal.together:
        return None
    name = names[refusal.axis]
    if refusal.dimension or requested[name] is None:  # a dimension's refusal, or an axis not asked for
        return None
    number, unit = parse_length(requested[name])
    return None if unit else scale_hint(name, number, file_unit, float(extents[refusal.axis]))


def _resize_step(input, output, requested, anchor, up, unit, options, status):
    """A STEP input written as STEP: the exact solid, resized as B-rep (sizes in mm)."""
    if input.suffix.lower().lstrip(".") not in STEP_FORMATS:
        raise ResizeError("STEP output needs a STEP input (the exact solid is resized, not a mesh)")
    from ..brep.stepfile import resize_step_file  # FreeCAD's Part: loaded only for exact solids

    up = units.up_of("step", up)
    names = size_names(up)
    size_unit = unit or "mm"
    size = file_sizes(requested, up, size_unit, "mm")
    status("resizing the solid")
    try:
        result = resize_step_file(input, output, size, anchor=anchor, **options)
    except ResizeError as error:
        raise error.worded(names, size_unit, 1.0 / units.scale_factor(size_unit, "mm")) from None
    return ResizeReport(
        str(input), str(output), "mm", size_unit, up, "mm", "z", tuple(result["size_before"]),
        tuple(result["size_after"]), {names[i]: result["axes"][a] for i, a in enumerate("xyz")},
        tuple(s is not None for s in size), exact=True, step=result)
