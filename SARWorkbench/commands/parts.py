"""`sar parts`: each part of a (resized) model as its own file, and its cut list."""

import argparse
import functools
import tempfile
from pathlib import Path

from .. import io  # its names load numpy on first use, after parsing
from ..io.names import READ_FORMATS
from .common import (AXIS_OF, add_analysis, add_unit, add_up, analysis_options, file_up, print_warnings,
                     progress, size_names, size_words)


def register(commands):
    p = commands.add_parser(
        "parts", help="write each part as its own file, with a cut list (cutlist.csv)",
        description="Split a model into its parts (the solids of a STEP, the connected pieces of "
        "each OBJ group, glTF node or 3MF object), resized first when you give sizes, and write "
        "each part as its own file (STEP for solids, STL or 3MF for meshes) and DIR/cutlist.csv: "
        "one row per distinct part with its name, material, quantity, its three dimensions "
        "sorted (length, width, thickness in mm), volume and whether it is a board.",
        epilog="examples:\n  sar parts cabinet.step --width 1200 -o out/cabinet-1200\n"
        "  sar parts bookcase.obj --up y --unit cm -o out/parts --format 3mf\n\n"
        "Part files and the cut list are in mm with Z up, whatever the input's unit and up axis.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", metavar="IN", help=f"model file ({', '.join(READ_FORMATS)})")
    p.add_argument("-o", "--output", metavar="DIR", required=True, help="folder for the parts and the cut list")
    p.add_argument("--format", choices=("stl", "3mf", "step"), default=None,
                   help="part files: step (default for a STEP input: the exact solids), stl "
                   "(default for meshes) or 3mf")
    from .mesh import _size

    for name in ("width", "depth", "height"):
        p.add_argument(f"--{name}", type=_size, metavar=name[0].upper(),
                       help=f"resize to this overall {name} first (omit to keep it)")
    p.add_argument("--anchor", choices=("min", "center", "max"), default="min",
                   help="what stays put on each resized axis (default min)")
    p.add_argument("--sheet", action="store_true",
                   help="also draw DIR/sheet.png: a picture of each distinct part with its quantity "
                   "and dimensions (mesh parts)")
    p.add_argument("--json", action="store_true", help="print the cut list as JSON")
    add_up(p)
    add_unit(p)
    add_analysis(p)
    p.set_defaults(run=run_parts)


def run_parts(args):
    from ..cli import UsageError, print_json
    from ..core import analyze, resize
    from ..io import representable, units
    from ..parts import mesh_parts, write_parts, write_solid_parts

    source = Path(args.input)
    kind = io.file_format(source, io.READ_FORMATS, "read")
    is_step = kind in ("step", "stp")
    fmt = args.format or ("step" if is_step else "stl")
    if args.sheet and fmt == "step":
        raise UsageError("--sheet draws mesh parts: add --format stl or 3mf")
    if fmt == "step" and not is_step:
        raise UsageError("STEP parts need a STEP input (exact solids); write stl or 3mf parts of a mesh")
    folder = Path(args.output)
    if folder.exists() and not folder.is_dir():
        raise UsageError(f"{folder} exists and is not a folder")
    if not (folder.parent if str(folder.parent) else Path(".")).is_dir():
        raise UsageError(f"cannot write {folder}: folder {folder.parent} does not exist")
    up = file_up(args, source)
    typed = [None] * 3
    for name, index in AXIS_OF[up].items():
        typed[index] = getattr(args, name)
    resizing = any(v is not None for v in typed)
    warnings = []
    with progress(f"reading {source.name}") as status:
        protect = io.referenced.input_files(source)
        if is_step and fmt == "step":
            rows = _step_parts(args, source, typed, up, folder, status,
                               functools.partial(write_solid_parts, protect=protect))
        else:
            asset = io.load(source)
            warnings += asset.warnings
            file_unit, size_unit, note = units.resolve_unit(asset.unit, args.unit)
            if note:
                warnings.append(note)
            mesh = asset.mesh
            if resizing:
                status("analysing")
                an = analyze(asset.mesh, groups=asset.part_masks(), up=up, **analysis_options(args))
                factor = units.scale_factor(size_unit, file_unit)
                size = [None if v is None else v * factor for v in typed]
                with size_words(up, size_unit, 1.0 / factor):
                    mesh = resize(asset.mesh, an, size, anchor=args.anchor)
                # part files are in mm with Z up, as a 3MF states it
                representable.refuse_unrepresentable(
                    an, asset.mesh, mesh, size, fmt, units.output_frame("3mf", file_unit, up)[0],
                    names=[f"the {name}" for name in size_names(up)], unit=size_unit,
                    per_file_unit=1.0 / factor)
            status("writing the parts")
            names = None
            if is_step:  # the solids' names from the product structure, in tessellation order
                from ..io.step import read_step_solids
                names = [(n, m) for n, m, _ in read_step_solids(source)]
            pieces = mesh_parts(asset, mesh, unit=file_unit, up=up, names=names)
            rows = write_parts(pieces, folder, fmt, protect=asset.sources | protect)
            if args.sheet:
                from ..parts import part_sheet_png

                status("drawing the part sheet")
                part_sheet_png(pieces, rows, folder / "sheet.png", protect=asset.sources | protect)
    if args.json:
        print_json({"input": str(source), "output": str(folder), "format": fmt, "unit": "mm",
                    "cutlist": str(folder / "cutlist.csv"), "warnings": warnings,
                    "parts": [{"name": r.name, "material": r.material, "quantity": r.quantity,
                               "dimensions_mm": list(r.dimensions_mm), "volume_mm3": r.volume_mm3,
                               "is_board": r.is_board, "files": r.files} for r in rows]})
        return 0
    print_warnings(warnings)
    total = sum(r.quantity for r in rows)
    print(f"{total} part(s), {len(rows)} distinct, in {folder} (cut list: {folder / 'cutlist.csv'})")
    for r in rows:
        length, width, thickness = r.dimensions_mm
        board = "board" if r.is_board else ""
        print(f"  {r.quantity:3d} x {r.name:24.24s} {length:9.1f} x {width:8.1f} x {thickness:7.1f} mm  {board:5s} "
              f"{r.material}".rstrip())
    return 0


def _step_parts(args, source, typed, up, folder, status, write_solid_parts):
    """Exact parts of a STEP: the solids, resized as B-rep first when sizes are given."""
    from ..io import units
    from ..io.step import read_step_solids

    solids = read_step_solids(source)
    if not any(v is not None for v in typed):
        status("writing the parts")
        return write_solid_parts(solids, folder)
    from ..brep.stepfile import resize_step_file

    factor = units.scale_factor(args.unit or "mm", "mm")
    size = [None if v is None else v * factor for v in typed]
    with tempfile.TemporaryDirectory(prefix="sar-parts-") as scratch:
        resized = Path(scratch) / "resized.step"
        status("resizing the solids")
        with size_words(up, args.unit or "mm", 1.0 / factor):
            resize_step_file(source, resized, size, anchor=args.anchor, **analysis_options(args))
        # the exact resize keeps one solid per solid, in order; it writes no product names
        solids = read_step_solids(resized, names=[(n, m) for n, m, _ in solids])
        status("writing the parts")
        return write_solid_parts(solids, folder)
