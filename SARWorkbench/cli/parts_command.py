"""`sar parts`: each part of a (resized) model as its own file, and its cut list."""

import argparse
from pathlib import Path

from ..io.names import CUTLIST_LAYOUTS, READ_FORMATS
from .common import (add_analysis, add_unit, add_up, analysis_options, print_warnings,
                     progress)


def register(commands):
    p = commands.add_parser(
        "parts", help="write each part as its own file, with a cut list (cutlist.csv)",
        description="Split a model into its parts (the solids of a STEP, the connected pieces of "
        "each OBJ group, glTF node or 3MF object), resized first when you give sizes, and write "
        "each part as its own file (STEP for solids, STL or 3MF for meshes) and DIR/cutlist.csv: "
        "one row per distinct part (boards, then hardware) with its name, label, material, "
        "quantity, length along the grain, width and thickness in mm, grain or free to rotate, "
        "edge banding per side (L1, L2 the long edges, W1, W2 the short ones), volume and "
        "whether it is a board. Solids are measured exactly, meshes on their triangles.",
        epilog="examples:\n  sar parts cabinet.step --width 1200 -o out/cabinet-1200\n"
        "  sar parts bookcase.obj --up y --unit cm -o out/parts --format 3mf\n\n"
        "Part files and the cut list are in mm with Z up, whatever the input's unit and up axis.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", metavar="IN", help=f"model file ({', '.join(READ_FORMATS)})")
    p.add_argument("-o", "--output", metavar="DIR", required=True, help="folder for the parts and the cut list")
    p.add_argument("--format", choices=("stl", "3mf", "step"), default=None,
                   help="part files: step (default for a STEP input: the exact solids), stl "
                   "(default for meshes) or 3mf")
    from .mesh_commands import _size

    for name in ("width", "depth", "height"):
        p.add_argument(f"--{name}", type=_size, metavar=name[0].upper(),
                       help=f"resize to this overall {name} first (omit to keep it)")
    p.add_argument("--anchor", choices=("min", "center", "max"), default="min",
                   help="what stays put on each resized axis (default min)")
    p.add_argument("--sheet", action="store_true",
                   help="also draw DIR/sheet.png: a picture of each distinct part with its quantity "
                   "and dimensions (mesh parts; DIR/sheet.svg, the part sheet with sizes, material, "
                   "grain and banding, is always written)")
    p.add_argument("--json", action="store_true", help="print the cut list as JSON")
    add_cutlist_format(p)
    add_flat(p)
    add_up(p)
    add_unit(p)
    add_analysis(p)
    p.set_defaults(run=run_parts)


def add_flat(p):
    """``--flat``: each part also laid flat for nesting."""
    p.add_argument("--flat", action="store_true",
                   help="also write each part laid flat for nesting into DIR/flat/: its length (along "
                   "the grain) along x, width along y, thickness along z, from the origin")


def add_cutlist_format(p):
    """``--cutlist-format``: the cut list also in the CSV import of a cut-list optimiser."""
    p.add_argument("--cutlist-format", metavar="FORMAT", type=_layouts, default=(),
                   help="also write the cut list as a cut-list optimiser imports it: "
                   f"{', '.join(CUTLIST_LAYOUTS[1:])} (DIR/cutlist-FORMAT.csv; comma-separated for several)")


def _layouts(text):
    out = []
    for name in (t.strip().lower() for t in text.split(",")):
        if name not in CUTLIST_LAYOUTS:
            raise argparse.ArgumentTypeError(f"unknown cut list format {name!r} (use {', '.join(CUTLIST_LAYOUTS[1:])})")
        out.append(name)
    return tuple(dict.fromkeys(out))


def run_parts(args):
    from . import UsageError, print_json
    from ..ops.cutting import parts_and_cutlist

    if args.sheet and (args.format == "step" or (args.format is None and
                                                 Path(args.input).suffix.lower() in (".step", ".stp"))):
        raise UsageError("--sheet draws mesh parts: add --format stl or 3mf")
    with progress(f"reading {Path(args.input).name}") as status:
        report = parts_and_cutlist(
            args.input, args.output, format=args.format, width=args.width, depth=args.depth, height=args.height,
            anchor=args.anchor, up=args.up, unit=args.unit, layouts=args.cutlist_format, flat=args.flat,
            sheet=args.sheet, status=status, **analysis_options(args))
    if args.json:
        print_json(report.to_dict())
        return 0
    print_warnings(report.warnings)
    print(f"{report.num_parts} part(s), {len(report.rows)} distinct, in {report.output} "
          f"(cut list: {report.cutlists['sar']})")
    for r in report.rows:
        length, width, thickness = r.dimensions_mm
        board = "board" if r.is_board else ""
        print(f"  {r.quantity:3d} x {r.name:24.24s} {length:9.1f} x {width:8.1f} x {thickness:7.1f} mm  {board:5s} "
              f"{r.material}".rstrip())
    return 0
