"""STEP in, exact STEP out: what ``sar resize in.step -o out.step`` runs."""

from io import BytesIO
from pathlib import Path

import numpy as np

from ..core import AXES, ResizeError
from ..core.defaults import ANCHOR, EPSILON, PATTERNS, SHORT_RUN
from ..core.resizing import axis_maps
from ..io import FileError, atomic_write, check_output, stepxcaf
from ..io.scratch import written_bytes
from ..io.step import check_step
from . import tol
from .analysis import ANGULAR_DEFLECTION_DEG, LINEAR_DEFLECTION_MM, Part, analyze_shape, exact_bounds, to_frame
from .cells import CellResizer
from .resize import ShapeResizer, resize_shape

STEP_SUFFIXES = (".step", ".stp")


def read_step(path):
    """The shape of a STEP file (mm). A ResizeError when it cannot be read or holds no solid."""
    path = Path(path)
    if not path.is_file():
        raise FileError(f"no such file: {path}")
    if path.suffix.lower() not in STEP_SUFFIXES:
        raise FileError(f"{path.name} is not a STEP file (.step or .stp)")
    check_step(path, reader="freecad")
    try:
        shape = Part.read(str(path))
    except MemoryError:
        raise
    except Exception as error:  # Part.OCCError, or FreeCAD's base exception for what OCC refuses
        reason = " ".join(str(error).split()) or type(error).__name__
        if reason in ("FreeCAD exception", "Unknown C++ exception", type(error).__name__):
            reason = "OCC cannot read it (not a valid STEP file)"
        raise FileError(f"cannot read {path.name} as STEP: {reason}") from None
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

    OCC writes to a file name only (:func:`SARWorkbench.io.scratch.written_bytes`).
    """
    return written_bytes(shape.exportStep, name + ".step", prefix="sar-step-")


def check_exact_sizes(analysis, size, anchor="min"):
    """Refuse sizes an exact solid cannot take, before any cutting.

    Beyond the engine's limits (:func:`SARWorkbench.core.resizing.axis_maps`): every run must keep
    at least :data:`.tol.MIN_PRISM_MM` (a shorter prism is a sliver whose faces OCC merges), and
    no coordinate may pass :data:`.tol.MAX_COORDINATE_MM`.

    Raises
    ------
    ResizeError
        With ``axis``, ``target`` and ``minimum`` or ``maximum`` (exit code 3).
    """
    maps = axis_maps(analysis, size, anchor)
    for i, axis_map in enumerate(maps):
        if axis_map.is_identity:
            continue
        target = float(size[i])
        axis = axis_map.axis
        ends = np.abs([axis_map(axis.lo), axis_map(axis.hi)])
        if not np.all(ends <= tol.MAX_COORDINATE_MM):
            most = tol.MAX_COORDINATE_MM - max(abs(axis.lo), abs(axis.hi)) + 0.0
            raise ResizeError(axis=i, maximum=most, target=target, reason="coordinate_limit",
                              detail=f"an exact solid's coordinates stay within {tol.MAX_COORDINATE_MM:.0e} mm")
        if _shortest_run(axis_map) < tol.MIN_PRISM_MM:
            low, high = axis.min_extent, axis.extent  # the shortest run grows with the target
            for _ in range(80):
                middle = 0.5 * (low + high)
                trial = type(axis_map)(axis, middle - axis.extent, axis_map.anchor)
                low, high = (middle, high) if _shortest_run(trial) < tol.MIN_PRISM_MM else (low, middle)
            raise ResizeError(axis=i, minimum=high, target=target, reason="min_prism",
                              detail=f"each run keeps at least {tol.MIN_PRISM_MM:g} mm in an exact solid")


def _shortest_run(axis_map):
    lengths = [axis_map.slab_length(s) for s in axis_map.axis.slabs if s.active]
    return min(lengths) if lengths else np.inf


def resize_step_file(in_path, out_path, size, anchor=ANCHOR, epsilon=EPSILON, short_run=SHORT_RUN,
                     frame=None, linear_deflection=LINEAR_DEFLECTION_MM,
                     angular_deflection_deg=ANGULAR_DEFLECTION_DEG, patterns=PATTERNS):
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
    patterns : "regular" or "stretch"
        Rows of congruent elements kept regular or stretched ("pitch" is refused: an exact solid
        gets no copies of a feature).

    Returns
    -------
    dict
        ``input``, ``output`` (str); ``anchor``; ``frame`` (None, or the 3 x 3 rotation whose
        rows are the axes the sizes are measured along); ``size_before``, ``size_after``
        (3 floats, mm: the B-rep's exact extents along those axes); ``axes`` ({"x": {...},
        "y": ..., "z": ...}, each with ``strategy``, ``resized`` (bool), ``num_slabs``,
        ``num_active_slabs``, ``min_extent`` (mm)); ``volume_before``, ``volume_after``
        (mm^3); ``is_valid`` (OCC's check of the result); ``is_closed`` (every shell closed);
        ``num_solids``; ``num_faces_before``, ``num_faces``; ``summary`` (one line for a person).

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
                                   angular_deflection_deg=angular_deflection_deg, frame=frame, patterns=patterns)
    check_exact_sizes(shape_analysis.analysis, size, anchor)
    result = resize_shape(shape, shape_analysis, size, anchor)
    products = solid_products(in_path, shape)
    if products is not None and len(result.Solids) == len(products):
        # the resize keeps one solid per solid, in order: each keeps its product's name and colour
        check_output(out_path, in_path)
        atomic_write(out_path, products_step_bytes(result, products, Path(out_path).stem))
    else:
        write_step(result, out_path, source=in_path)
    report = resize_report(shape, result, shape_analysis.analysis, size, anchor)
    report["products"] = [name for name, _, _ in products] if products is not None else []
    return {"input": str(in_path), "output": str(out_path), **report}


def solid_products(path, shape):
    """The name, colour and material of each solid of ``shape`` (FreeCAD's read of the STEP at
    ``path``) from the file's product structure, in ``shape.Solids``' order; None when it has none or a
    solid is in none (or cadquery, which reads it, is not here)."""
    products = stepxcaf.read_products(path)
    if not products:
        return None
    keys = [stepxcaf.fingerprint(s.Volume, s.CenterOfMass) for s in shape.Solids]
    return stepxcaf.match_products(products, keys, shape.BoundBox.DiagonalLength)


def products_step_bytes(shape, products, name):
    """STEP bytes of a FreeCAD shape's solids as products: ``products`` gives (name, rgba,
    material) per solid in order (:func:`solid_products`), ``name`` the assembly's."""
    import cadquery as cq

    parts = []
    for solid, (part_name, color, material) in zip(shape.Solids, products):
        # FreeCAD's OCC and cadquery's are separate libraries: the solid goes across as BREP text
        brep = written_bytes(solid.exportBrep, "solid.brep", prefix="sar-brep-")
        parts.append((part_name, color, material, cq.Shape.importBrep(BytesIO(brep)).wrapped))
    return stepxcaf.step_bytes(parts, assembly_name=name)


def resize_report(shape, result, analysis, size, anchor="min", source=None, is_valid=None):
    """What a resize did, measured on the result: the fields of :func:`resize_step_file`'s report
    after ``input`` and ``output`` (``source``: the source's ``volume`` and ``num_faces``, when
    known already; ``is_valid``: OCC's check of the result, when the resize made it already)."""
    source = source or {"volume": float(shape.Volume), "num_faces": len(shape.Faces)}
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
    volume_before, volume_after = source["volume"], float(result.Volume)
    summary = (f"{', '.join(changes) or 'same size'}; {num_solids} solid(s), volume "
               f"{volume_before:.6g} -> {volume_after:.6g} mm^3")
    return {
        "anchor": anchor if isinstance(anchor, str) else list(anchor),
        "frame": None if analysis.frame is None else analysis.frame.tolist(),
        "size_before": before, "size_after": after, "axes": axes,
        "volume_before": volume_before, "volume_after": volume_after,
        "is_valid": bool(result.isValid()) if is_valid is None else bool(is_valid),
        "is_closed": all(shell.isClosed() for shell in result.Shells), "num_solids": num_solids,
        "num_faces_before": source["num_faces"], "num_faces": len(result.Faces),
        "summary": summary,
    }


class StepVariants:
    """One STEP solid, read and analysed once, resized exactly to many sizes (a catalogue's STEP
    variants).

    Each size is rebuilt on the source's own faces (:class:`~.resize.ShapeResizer`: per axis the
    faces only move or stretch, no cut; the plans read from the source once serve every axis and
    every size). Once a size needs a cut anywhere (a solid that way does not cover), the sizes
    after it are cut once into cells instead (:class:`~.cells.CellResizer`: cheaper than cutting
    at each axis of each size); either way the solid is the same, exactly.

    Parameters
    ----------
    path : str or Path
        The base STEP file.
    epsilon, short_run, frame, linear_deflection, angular_deflection_deg, patterns
        As in :func:`resize_step_file`.
    """

    def __init__(self, path, epsilon=EPSILON, short_run=SHORT_RUN, frame=None,
                 linear_deflection=LINEAR_DEFLECTION_MM, angular_deflection_deg=ANGULAR_DEFLECTION_DEG,
                 patterns=PATTERNS):
        self.shape = read_step(path)
        self.shape_analysis = analyze_shape(self.shape, epsilon, short_run, linear_deflection=linear_deflection,
                                            angular_deflection_deg=angular_deflection_deg, frame=frame, patterns=patterns)
        self.resizer = ShapeResizer(self.shape, self.shape_analysis)
        self._cells = None  # the cut-once way, once the own-faces way has cut
        self._source = {"volume": float(self.shape.Volume), "num_faces": len(self.shape.Faces)}

    @property
    def is_cut(self):
        """Whether the sizes are now made by cutting (some solid is not covered by its own faces)."""
        return self._cells is not None

    def resize(self, size, name, anchor="min"):
        """One variant: its STEP bytes (the header names ``name``) and its report.

        Raises
        ------
        ResizeError
            A size that cannot be reached exactly.
        """
        analysis = self.shape_analysis.analysis
        check_exact_sizes(analysis, size, anchor)
        if self._cells is not None:
            result = self._cells.resize(size, anchor)
        else:
            glued = self.resizer.num_glued
            result = self.resizer.resize(size, anchor)
            if self.resizer.num_glued > glued:
                self._cells = CellResizer(self.shape, self.shape_analysis, keep_face_order=False)
        # the resizers return only results OCC's check passed (or raise)
        report = resize_report(self.shape, result, analysis, size, anchor, self._source, is_valid=True)
        return step_bytes(result, name), report
