"""Each part of a (resized) model as its own file, and the cut list: the use case behind
``sar parts``. Part files and the cut list are in millimetres with Z up, whatever the input's.
"""

import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from .. import io
from ..core import ResizeError, analyze, defaults, resize
from ..core.pitch import pitch_layout
from ..core.resizing import axis_maps
from ..io import representable, units
from ..io.laidout import asset_with_copies
from ..io.names import CUTLIST_LAYOUTS, STEP_FORMATS, size_names
from ..io.step import read_step_solids
from .analyze import _quiet
from .parts import (
    band_visible_edges,
    cutlist_name,
    exact_box,
    measure_solid,
    mesh_parts,
    part_sheet_png,
    step_products,
    write_parts,
    write_solid_parts,
)
from .sizes import file_sizes


@dataclass
class PartsReport:
    """What :func:`parts_and_cutlist` wrote.

    Attributes
    ----------
    input, output : str
        The model and the folder.
    format : "stl", "3mf" or "step"
        The part files' format.
    rows : list of cutlist.CutListRow
        One per distinct part, with its quantity and files.
    cutlists : dict of str to str
        Layout (:data:`SARWorkbench.io.names.CUTLIST_LAYOUTS`) to the cut list's path.
    warnings : list of str
    """

    input: str
    output: str
    format: str
    rows: list
    cutlists: dict
    warnings: list = field(default_factory=list)

    @property
    def num_parts(self):
        return sum(r.quantity for r in self.rows)

    def to_dict(self):
        """What ``sar parts --json`` prints."""
        return {"input": self.input, "output": self.output, "format": self.format, "unit": "mm",
                "cutlist": self.cutlists["sar"], "warnings": self.warnings, "cutlists": self.cutlists,
                "parts": [{"section": r.section, "name": r.name, "label": r.label, "material": r.material,
                           "quantity": r.quantity, "dimensions_mm": list(r.dimensions_mm),
                           "grain": r.is_board and r.has_grain, "can_rotate": r.can_rotate,
                           "banding": list(r.banding), "volume_mm3": r.volume_mm3,
                           "is_board": r.is_board, "files": r.files} for r in self.rows]}


def parts_and_cutlist(input, folder, *, format=None, width=None, depth=None, height=None,
                      anchor=defaults.ANCHOR, up=None, unit=None, layouts=(), flat=False, sheet=False,
                      epsilon=defaults.EPSILON, short_run=defaults.SHORT_RUN, frame=None, status=None,
                      patterns=defaults.PATTERNS):
    """Write each part of a model, resized first when sizes are given, and its cut list.

    Parameters
    ----------
    input : str or Path
        A STEP file (its solids are the parts) or a mesh file (the connected pieces of each OBJ
        group, glTF node or 3MF object).
    folder : str or Path
        Made if missing (its parent must exist).
    format : "stl", "3mf", "step" or None
        The part files: STEP needs a STEP input (the exact solids, its default); STL for meshes.
    width, depth, height : float or str, optional
        New overall sizes, as :func:`.resize_file` takes them.
    anchor, up, unit, epsilon, short_run, frame
        As :func:`.resize_file` takes them.
    layouts : sequence of str
        More cut-list layouts beside ``cutlist.csv`` (``cutlistoptimizer``, ``opencutlist``).
    flat : bool
        Also write each part laid flat for nesting into ``folder/flat/``.
    sheet : bool
        Also draw ``folder/sheet.png``, a picture of each distinct mesh part.
    patterns : "regular", "pitch" or "stretch"
        What a resize does to rows of repeated parts (:func:`SARWorkbench.core.resize`); by
        "pitch" a mesh's row gains or loses parts, and the cut list counts them (a STEP input
        is refused: its solids are listed as the exact resize gives them).
    status : callable or None

    Returns
    -------
    PartsReport
    """
    status = status or _quiet
    source, folder = Path(input), Path(folder)
    kind = io.file_format(source, io.READ_FORMATS, "read")
    is_step = kind in STEP_FORMATS
    fmt = format or ("step" if is_step else "stl")
    if sheet and fmt == "step":
        raise ResizeError("the part sheet draws mesh parts: write stl or 3mf parts")
    if fmt == "step" and not is_step:
        raise ResizeError("STEP parts need a STEP input (exact solids); write stl or 3mf parts of a mesh")
    unknown = sorted(set(layouts) - set(CUTLIST_LAYOUTS))
    if unknown:
        raise ResizeError(f"unknown cut list layout {unknown[0]!r} (use {', '.join(CUTLIST_LAYOUTS[1:])})")
    if folder.exists() and not folder.is_dir():
        raise ResizeError(f"{folder} exists and is not a folder")
    if not (folder.parent if str(folder.parent) else Path(".")).is_dir():
        raise ResizeError(f"cannot write {folder}: folder {folder.parent} does not exist")
    up = units.up_of(kind, up)
    requested = {"width": width, "depth": depth, "height": height}
    if patterns == "pitch" and is_step:
        raise ResizeError("--patterns pitch lays out rows of a mesh's parts; a STEP input's solids are listed "
                          "as they are resized: use --patterns regular or stretch")
    options = {"epsilon": epsilon, "short_run": short_run, "frame": frame, "patterns": patterns}
    warnings = []
    status(f"reading {source.name}")
    protect = io.referenced.input_files(source)
    if is_step and fmt == "step":
        solids = _exact_solids(source, requested, anchor, up, unit, options, status)
        status("writing the parts")
        rows = write_solid_parts([s[:3] for s in solids], folder, colors=[s[3] for s in solids],
                                 protect=protect, layouts=layouts, flat=flat)
    else:
        asset = io.load(source)
        warnings += asset.warnings
        file_unit, size_unit, note = units.resolve_unit(asset.unit, unit)
        if note:
            warnings.append(note)
        mesh = asset.mesh
        if any(v is not None for v in requested.values()):
            status("analysing")
            an = analyze(asset.mesh, groups=asset.part_masks(), up=up, **options)
            per_size_unit = 1.0 / units.scale_factor(size_unit, file_unit)
            size = file_sizes(requested, up, size_unit, file_unit,
                              an.extents if an.frame is None and unit is None else None)
            try:
                mesh = resize(asset.mesh, an, size, anchor=anchor)
                # part files are in mm with Z up, as a 3MF states it
                representable.refuse_unrepresentable(
                    an, asset.mesh, mesh, size, fmt, units.output_frame("3mf", file_unit, up)[0],
                    names=size_names(up), unit=size_unit, per_file_unit=per_size_unit)
            except ResizeError as error:
                raise error.worded(size_names(up), size_unit, per_size_unit) from None
            if patterns == "pitch":
                asset, mesh = _laid_out(asset, an, mesh, size, anchor)
        status("writing the parts")
        names = records = None
        if is_step:  # the solids: their names from the product structure, in tessellation
            # order, and their exact sizes for the cut list (resized as B-rep, as the mesh is)
            solids = _exact_solids(source, requested, anchor, up, unit, options, status)
            names = [(n, m) for n, m, _, _ in solids]
            records = [measure_solid(shape, n, m) for n, m, shape, _ in solids]
            boxes = [exact_box(shape) for _, _, shape, _ in solids]
            band_visible_edges(records, [lo for lo, _ in boxes], [hi for _, hi in boxes])
        pieces = mesh_parts(asset, mesh, unit=file_unit, up=up, names=names)
        rows = write_parts(pieces, folder, fmt, protect=asset.sources | protect, records=records,
                           layouts=layouts, flat=flat)
        if sheet:
            status("drawing the part sheet")
            part_sheet_png(pieces, rows, folder / "sheet.png", protect=asset.sources | protect)
    cutlists = {layout: str(folder / cutlist_name(layout)) for layout in ("sar", *layouts)}
    return PartsReport(str(source), str(folder), fmt, rows, cutlists, warnings)


def _laid_out(asset, analysis, mesh, size, anchor):
    """The asset and resized mesh with its rows of parts laid out at their pitch: the copies are
    parts of their own, so the cut list counts the row's new count."""
    laid, vertex_source, face_source = pitch_layout(analysis, mesh, axis_maps(analysis, size, anchor))
    if laid is mesh:
        return asset, mesh
    return asset_with_copies(asset, laid, vertex_source, face_source)


def _exact_solids(source, requested, anchor, up, unit, options, status):
    """The solids of a STEP with their names, resized as B-rep when sizes are given, and their
    colours from its product structure."""
    solids = _with_products(source, read_step_solids(source))
    if all(v is None for v in requested.values()):
        return solids
    from ..brep.stepfile import resize_step_file  # FreeCAD's Part: loaded only for exact solids

    size_unit = unit or "mm"
    size = file_sizes(requested, up, size_unit, "mm")
    with tempfile.TemporaryDirectory(prefix="sar-parts-") as scratch:
        resized = Path(scratch) / "resized.step"
        status("resizing the solids")
        try:
            resize_step_file(source, resized, size, anchor=anchor, **options)
        except ResizeError as error:
            raise error.worded(size_names(up), size_unit, 1.0 / units.scale_factor(size_unit, "mm")) from None
        # the exact resize keeps one solid per solid, in order, and their products
        return _with_products(resized, read_step_solids(resized, names=[(n, m) for n, m, _, _ in solids]))


def _with_products(path, solids):
    """(name, material, shape, colour) of each solid: the material and colour of its product."""
    return [(name, product_material or material, shape, color)
            for (name, material, shape), (color, product_material) in zip(solids, step_products(path, solids))]
