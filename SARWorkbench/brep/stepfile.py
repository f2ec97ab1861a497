"""STEP in, exact STEP out: what ``sar resize in.step -o out.step`` runs."""

import tempfile
from pathlib import Path

from ..core import AXES, ResizeError
from ..core.resize import axis_maps
from ..io import FileError, atomic_write, check_output
from .analysis import (ANGULAR_DEFLECTION_DEG, LINEAR_DEFLECTION_MM, Part, analyze_shape,
                       exact_bounds, to_frame)
from .resize import resize_shape

STEP_SUFFIXES = (".step", ".stp")


def read_step(path):
    """The shape of a STEP file (mm). A ResizeError when it cannot be read or holds no solid."""
    path = Path(path)
    if not path.is_file():
        raise FileError(f"no such file: {path}")
    if path.suffix.lower() not in STEP_SUFFIXES:
        raise FileError(f"{path.name} is not a STEP file (.step or .stp)")
    try:
        shape = Part.read(str(path))
    except Part.OCCError as error:
        raise FileError(f"cannot read {path.name} as STEP: {error}") from None
    if shape.isNull() or not shape.Solids:
        raise ResizeError(f"{path.name} holds no solid (exact resizing needs closed solids)")
    return shape


def write_step(shape, path, source=None):
    """Write a shape as STEP, atomically (:func:`SARWorkbench.io.atomic_write`).

    Parameters
    ----------
    shape : Part.Shape
    path : str or Path
    source : str or Path, optional
        The file the shape came from: writing over it is refused.

    Raises
    ------
    FileError
        The path is the source, or its folder is missing or not writable.
    """
    path = Path(path)
    check_output(path, source)
    atomic_write(path, step_bytes(shape, path.stem))  # ordinary permissions; a FileError when refused


def step_bytes(shape, name):
    """A shape as the bytes of a STEP file whose header names ``name``.

    OCC writes to a file name only: it writes under that name in a scratch folder, and the
    bytes are read back (callers write them atomically where they belong).
    """
    with tempfile.TemporaryDirectory(prefix="sar-step-") as scratch:
        temp = Path(scratch) / (name + ".step")
        shape.exportStep(str(temp))
        if not temp.is_file():
            raise RuntimeError(f"OCC wrote no STEP file for {name}")
        return temp.read_bytes()


def resize_step_file(in_path, out_path, size, anchor="min", epsilon=0.02, short_run=0.2,
                     frame=None, linear_deflection=LINEAR_DEFLECTION_MM,
                     angular_deflection_deg=ANGULAR_DEFLECTION_DEG):
    """Resize the solids of a STEP file exactly and write them as STEP.

    Parameters
    ----------
    in_path, out_path : str or Path
        The output may not be the input.
    size : sequence of 3 (float or None)
        Target extents along x, y, z in mm; None keeps an axis.
    anchor : "min", "center" or "max"
    epsilon, short_run : float
        As in :func:`SARWorkbench.core.analyze`.
    frame : None or "natural"
    linear_deflection, angular_deflection_deg : float
        Tessellation for the analysis (mm, degrees).

    Returns
    -------
    dict
        ``input``, ``output`` (str); ``anchor``; ``frame`` (None, or the 3 x 3 rotation whose
        rows are the axes the sizes are measured along); ``size_before``, ``size_after``
        (3 floats, mm: the B-rep's exact extents along those axes); ``axes`` ({"x": {...},
        "y": ..., "z": ...}, each with ``strategy``, ``resized`` (bool), ``num_slabs``,
        ``num_active_slabs``, ``min_extent`` (mm)); ``volume_before``, ``volume_after``
        (mm^3); ``is_valid`` (OCC's check of the result); ``num_solids``; ``num_faces_before``,
        ``num_faces``; ``summary`` (one line for a person).

    Raises
    ------
    FileError
        A file that cannot be read, or an output that is the input or cannot be written.
    ResizeError
        A size that cannot be reached, or a shape that cannot be resized exactly.
    RuntimeError
        A valid input whose result is not a valid solid (an internal fault).
    """
    check_output(out_path, in_path)  # before the work, not after it
    shape = read_step(in_path)
    shape_analysis = analyze_shape(shape, epsilon, short_run, linear_deflection=linear_deflection,
                                   angular_deflection_deg=angular_deflection_deg, frame=frame)
    result = resize_shape(shape, shape_analysis, size, anchor)
    write_step(result, out_path, source=in_path)
    analysis = shape_analysis.analysis
    bounds = exact_bounds(to_frame(result, analysis.frame))
    after = [float(hi - lo) for lo, hi in zip(bounds[0], bounds[1])]
    before = [float(axis.extent) for axis in analysis.axes]
    maps = axis_maps(analysis, size, anchor)
    axes, changes = {}, []
    for i, axis in enumerate(analysis.axes):
        resized = not maps[i].is_identity
        axes[AXES[i]] = {"strategy": axis.strategy, "resized": resized,
                         "num_slabs": axis.num_slabs, "num_active_slabs": len(axis.active_slabs),
                         "min_extent": float(max(axis.min_extent, 0.0))}
        if resized:
            changes.append(f"{AXES[i]} {axis.extent:.6g} -> {size[i]:.6g} mm "
                           f"({len(axis.active_slabs)} slab(s))")
    num_solids = len(result.Solids)
    summary = (f"{', '.join(changes) or 'same size'}; {num_solids} solid(s), volume "
               f"{shape.Volume:.6g} -> {result.Volume:.6g} mm^3")
    return {
        "input": str(in_path), "output": str(out_path),
        "anchor": anchor if isinstance(anchor, str) else list(anchor),
        "frame": None if analysis.frame is None else analysis.frame.tolist(),
        "size_before": before, "size_after": after, "axes": axes,
        "volume_before": float(shape.Volume), "volume_after": float(result.Volume),
        "is_valid": bool(result.isValid()), "num_solids": num_solids,
        "num_faces_before": len(shape.Faces), "num_faces": len(result.Faces),
        "summary": summary,
    }
