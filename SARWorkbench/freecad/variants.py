"""Size variants of a Resizable: from a spreadsheet table or an OpenSCAD parameter-set file.

A parameter-set file is OpenSCAD's Customizer JSON (``{"fileFormatVersion": "1",
"parameterSets": {"name": {"width": "1500", ...}}}``), the format the catalogue uses. A
spreadsheet table has a header row with ``name`` and any of ``width``, ``depth``, ``height``
(any case, any column order) and one set per row below it, until the first empty name.
A size a set leaves out keeps the Resizable's own.
"""

import json
import re
from pathlib import Path

import numpy as np

import FreeCAD

from ..core import ResizeError
from .keys import sources_of
from .names import ANALYSIS_PROPERTIES, SIZE_NAMES

#: Parameter names (lower case) that set each size, in x, y, z order.
SIZE_KEYS = ("width", "depth", "height")


def sets_from_openscad(path):
    """Size sets from an OpenSCAD Customizer parameter-set file.

    Returns
    -------
    dict of str to tuple of 3 (float or None)
        Set name -> (width, depth, height), None where the set does not give one.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ResizeError(f"cannot read {path.name} as a parameter-set file: {error}") from None
    sets = data.get("parameterSets") if isinstance(data, dict) else None
    if not isinstance(sets, dict) or not sets:
        raise ResizeError(f"{path.name} has no parameterSets (OpenSCAD Customizer JSON expected)")
    return {str(name): _sizes(values, f"set {name!r} in {path.name}") for name, values in sets.items()}


def sets_from_spreadsheet(sheet):
    """Size sets from a spreadsheet table (header row with name, width, depth, height).

    Returns
    -------
    dict of str to tuple of 3 (float or None)
    """
    header_row, header = None, {}
    for row in range(1, MAX_HEADER_ROW + 1):
        names = {_text(sheet, f"{c}{row}").lower(): c for c in COLUMNS}
        if "name" in names:
            header_row, header = row, {k: c for k, c in names.items() if k}
            break
    if header_row is None or not any(k in header for k in SIZE_KEYS):
        raise ResizeError(f"spreadsheet {sheet.Label}: no header row naming the columns 'name' and "
                          f"any of {', '.join(SIZE_KEYS)} (looked in rows 1 to {MAX_HEADER_ROW})")
    out = {}
    row = header_row + 1
    while _text(sheet, f"{header['name']}{row}"):
        name = _text(sheet, f"{header['name']}{row}")
        values = {k: _value(sheet, f"{header[k]}{row}") for k in SIZE_KEYS if k in header}
        out[name] = _sizes(values, f"row {row} of {sheet.Label}")
        row += 1
    if not out:
        raise ResizeError(f"spreadsheet {sheet.Label} has a header but no rows below it")
    return out


#: Where a spreadsheet table is looked for: its header in the first rows, columns A to Z.
MAX_HEADER_ROW = 20
COLUMNS = tuple(chr(c) for c in range(ord("A"), ord("Z") + 1))


def _text(sheet, address):
    """What a cell shows as text ("" when empty)."""
    if not sheet.getContents(address):
        return ""
    return str(sheet.get(address)).strip()


def _value(sheet, address):
    """A cell's computed value (a number, a quantity or text), None when empty."""
    return sheet.get(address) if sheet.getContents(address) else None


def _sizes(values, where):
    if not isinstance(values, dict):
        raise ResizeError(f"{where}: expected parameter names and values")
    lowered = {str(k).lower(): v for k, v in values.items()}
    sizes = []
    for key in SIZE_KEYS:
        value = lowered.get(key)
        if value is None or value == "":
            sizes.append(None)
            continue
        value = getattr(value, "Value", value)  # spreadsheet cells may hold quantities
        try:
            sizes.append(float(value))
        except (TypeError, ValueError):
            raise ResizeError(f"{where}: {key} must be a number, got {value!r}") from None
    if all(s is None for s in sizes):
        raise ResizeError(f"{where} sets none of {', '.join(SIZE_KEYS)}")
    return tuple(sizes)


#: Gap between variants placed side by side, as a share of the source's width.
VARIANT_GAP_SHARE = 0.1


def make_variants(resizable, sets, gap_share=VARIANT_GAP_SHARE):
    """One new Resizable per set, of the same source with the same analysis settings, placed
    side by side along the Resizable's own x.

    Parameters
    ----------
    resizable : App.DocumentObject
        The Resizable to copy.
    sets : dict of str to tuple of 3 (float or None)
        From :func:`sets_from_openscad` or :func:`sets_from_spreadsheet`.
    gap_share : float
        Gap between neighbours, as a share of the source's width.

    Returns
    -------
    list of App.DocumentObject
        Labelled ``<label>_<set name>``, each next to the one before (the first next to the
        Resizable), with the Resizable's rotation. A set whose sizes are unreachable gets none:
        one line in the Report view says why ("Table_tiny: cannot make the Width 100 mm: ...;
        not made").
    """
    from . import make_resizable
    from .wording import refusal

    out = []
    doc = resizable.Document
    cursor = own_x_range(resizable)[1]  # where the row of parts ends, along the own x
    gap = gap_share * float(resizable.SourceSize.x)
    x_axis = resizable.Placement.Rotation.multVec(FreeCAD.Vector(1, 0, 0))
    cache = resizable.Proxy.analysis(resizable)
    for name, sizes in sets.items():
        try:
            cache.steps(resizable, sizes)  # a refused set makes no object at the source's size
        except ResizeError as error:
            FreeCAD.Console.PrintWarning(f"{resizable.Label}_{name}: "
                                         f"{refusal(error, float(max(resizable.SourceSize)))}; not made\n")
            continue
        variant = make_resizable(sources_of(resizable), name="Variant")
        for prop in ("Anchor",) + ANALYSIS_PROPERTIES:
            if hasattr(resizable, prop) and hasattr(variant, prop):
                setattr(variant, prop, getattr(resizable, prop))
        for prop, size, own in zip(SIZE_NAMES, sizes, (resizable.Width, resizable.Depth, resizable.Height)):
            setattr(variant, prop, own if size is None else size)
        variant.Label = f"{resizable.Label}_{name}"
        lo, hi = expected_x_range(variant)
        shift = cursor + gap - lo
        placement = FreeCAD.Placement(resizable.Placement)
        placement.Base = resizable.Placement.Base + x_axis * shift
        variant.Placement = placement
        container = getattr(variant, "PartsContainer", None)
        if container is not None:  # its parts stand where it stands
            container.Placement = placement
        cursor = shift + hi
        out.append(variant)
    doc.recompute()
    return out


def own_x_range(obj):
    """(lo, hi) of an object's geometry along its own x (placement reset), mm."""
    geometry = (obj.Mesh if obj.isDerivedFrom("Mesh::Feature") else obj.Shape).copy()
    geometry.Placement = FreeCAD.Placement()
    box = geometry.BoundBox
    return box.XMin, box.XMax


def expected_x_range(variant):
    """(lo, hi) along its own x that a Resizable will take at its sizes, before it recomputes:
    the analysis' box through the maps (the box it keeps when the sizes are refused)."""
    from .display import frame_placement, mapped_bounds

    try:
        cache = variant.Proxy.analysis(variant)
        _, _, deltas, offsets = cache.steps(variant)
    except ResizeError:
        return own_x_range(variant)  # refused: it keeps the result it has
    analysis = cache.analysis
    box = np.array([[a.lo for a in analysis.axes], [a.hi for a in analysis.axes]])
    box = mapped_bounds(analysis.axes, deltas, offsets, box)
    if analysis.frame is None:
        return float(box[0, 0]), float(box[1, 0])
    # the box's corners turned back into the part's own frame
    turn = frame_placement(analysis.frame).Rotation
    xs = [turn.multVec(FreeCAD.Vector(*(box[(k >> j) & 1, j] for j in range(3)))).x for k in range(8)]
    return min(xs), max(xs)


def export_variants(resizable, sets, folder, extension="step"):
    """Write one file per set, named after it, without adding objects to the document.

    Parameters
    ----------
    resizable : App.DocumentObject
    sets : dict of str to tuple of 3 (float or None)
    folder : str or Path
        Created when missing.
    extension : str
        step, stl, 3mf or obj.

    Returns
    -------
    list of dict
        Per set: ``name``, ``sizes``, and either the export report (:func:`.export.export_result`)
        or ``error`` (the refusal, for sets whose sizes are unreachable).
    """
    from ..io import atomic_write_all
    from .export import FORMATS, _encode
    from .wording import refusal

    extension = extension.lower().lstrip(".")
    if extension not in FORMATS:
        raise ResizeError(f"unknown format {extension!r}; use one of {', '.join(FORMATS)}")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    cache = resizable.Proxy.analysis(resizable)
    reports = []
    for name, sizes in sets.items():
        path = folder / f"{_file_name(name)}.{extension}"
        entry = {"name": name, "sizes": list(sizes), "path": str(path)}
        try:
            result = cache.resize(resizable, sizes)
        except ResizeError as error:
            entry["error"] = refusal(error, float(max(resizable.SourceSize)))
            reports.append(entry)
            continue
        shape, mesh = result.shape, result.mesh_object()
        for geometry in (shape, mesh):
            if geometry is not None:
                geometry.Placement = resizable.Placement
        geometry = (shape, mesh) if shape is not None and mesh is not None else shape or mesh
        data, report = _encode(resizable, geometry, extension, path)
        atomic_write_all({path: data})
        entry.update(report)
        reports.append(entry)
    return reports


def _file_name(name):
    """A set name made safe as a file name."""
    return re.sub(r"[^\w.-]+", "_", name).strip("._") or "variant"
