"""STEP in, exact STEP out: what ``sar resize in.step -o out.step`` runs."""

import os
import tempfile
from pathlib import Path

from ..core import AXES, ResizeError
from .analysis import ANGULAR_DEFLECTION_DEG, LINEAR_DEFLECTION_MM, Part, analyze_shape
from .resize import resize_shape

STEP_SUFFIXES = (".step", ".stp")


def read_step(path):
    """The shape of a STEP file (mm). A ResizeError when it cannot be read or holds no solid."""
    path = Path(path)
    if not path.is_file():
        raise ResizeError(f"no such file: {path}")
    if path.suffix.lower() not in STEP_SUFFIXES:
        raise ResizeError(f"{path.name} is not a STEP file (.step or .stp)")
    try:
        shape = Part.read(str(path))
    except Part.OCCError as error:
        raise ResizeError(f"cannot read {path.name} as STEP: {error}") from None
    if shape.isNull() or not shape.Solids:
        raise ResizeError(f"{path.name} holds no solid (exact resizing needs closed solids)")
    return shape


def write_step(shape, path):
    """Write a shape as STEP atomically (a temporary file in the same folder, then a rename)."""
    path = Path(path)
    handle, temp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".step", dir=path.parent)
    os.close(handle)
    try:
        shape.exportStep(temp)
        os.replace(temp, path)
    except BaseException:
        if os.path.exists(temp):
            os.unlink(temp)
        raise


def resize_step_file(in_path, out_path, size, anchor="min", epsilon=0.02, short_run=0.2,
                     frame=None, linear_deflection=LINEAR_DEFLECTION_MM,
                     angular_deflection_deg=ANGULAR_DEFLECTION_DEG):
    """Resize the solids of a STEP file exactly and write them as STEP.

    Parameters
    ----------
    in_path, out_path : str or Path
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
    str
        A short description: sizes before and after, slabs stretched, volumes.
    """
    shape = read_step(in_path)
    shape_analysis = analyze_shape(shape, epsilon, short_run, linear_deflection=linear_deflection,
                                   angular_deflection_deg=angular_deflection_deg, frame=frame)
    result = resize_shape(shape, shape_analysis, size, anchor)
    write_step(result, out_path)
    changes = []
    for i, axis in enumerate(shape_analysis.axes):
        if size[i] is not None and abs(size[i] - axis.extent) > 0:
            changes.append(f"{AXES[i]} {axis.extent:.6g} -> {size[i]:.6g} mm "
                           f"({len(axis.active_slabs)} slab(s))")
    num_solids = len(result.Solids)
    return (f"{', '.join(changes) or 'same size'}; {num_solids} solid(s), volume "
            f"{shape.Volume:.6g} -> {result.Volume:.6g} mm^3")
