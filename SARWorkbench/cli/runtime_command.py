"""`sar export-runtime`: a GLB that a web or game-engine configurator resizes at run time."""

import argparse

from ..io.names import READ_FORMATS, UNITS
from .common import add_analysis, add_up, analysis_options, print_warnings, progress


def register(commands):
    p = commands.add_parser(
        "export-runtime", help="write a GLB that carries its own analysis, for run-time resizing",
        description="Write a GLB for run-time resizing (web/sar-runtime.js): node transforms "
        "baked into the vertices, the recipe (each axis' runs and their shares of a size change) "
        "in scenes[0].extras.sar and, for textured parts, the texture correction's shares as "
        "_SAR_UVSHARE_* vertex attributes. Materials, textures, names and parts are kept.",
        epilog="example:\n  sar export-runtime sofa.obj -o sofa.glb --up y --unit cm\n\n"
        "The GLB keeps the analysed file's unit and up axis (they are not converted to glTF's "
        "metres and Y up) and says which in the recipe (unit, up): sizes at run time are in that "
        "unit along the analysed x, y, z. For OBJ, STL, PLY and OFF, which state no unit, give "
        "--unit so the recipe can say it.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", metavar="IN", help=f"model file ({', '.join(READ_FORMATS)})")
    p.add_argument("-o", "--output", metavar="OUT.glb", required=True, help="the GLB to write")
    p.add_argument("--uv", choices=("gradient", "paper", "off"), default="gradient",
                   help="which texture correction's rates to store (default gradient; off stores none)")
    p.add_argument("--json", action="store_true", help="print the recipe and a summary as JSON")
    add_up(p)
    p.add_argument("--unit", choices=UNITS, default=None,
                   help="the unit of a file that states none (OBJ, STL, PLY, OFF), written into the "
                   "recipe; without it such a recipe states no unit")
    add_analysis(p)
    p.set_defaults(run=run_export_runtime)


def run_export_runtime(args):
    from . import print_json
    from ..ops import export_runtime_file

    with progress("reading") as status:
        report = export_runtime_file(args.input, args.output, up=args.up, unit=args.unit, uv=args.uv,
                                     status=status, **analysis_options(args))
    if args.json:
        print_json(report.to_dict())
        return 0
    print_warnings(report.warnings)
    for name, axis in zip(report.names, report.analysis.axes):
        print(f"{name:6s} {axis.extent:.6g} {report.unit}".rstrip() +
              f", min {axis.min_extent:.6g}, {len(axis.active_slabs)} active slab(s), strategy {axis.strategy}")
    extra = " (rigid parts carried in _SAR_SAMPLE)" if "sample" in report.recipe else ""
    with_shares = sum(e["uv_shares"] for e in report.layout)
    print(f"wrote {report.output}  ({report.num_bytes:,} bytes, {len(report.layout)} part(s), "
          f"{with_shares} with UV shares){extra}")
    return 0
