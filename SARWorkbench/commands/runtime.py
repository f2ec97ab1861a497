"""`sar export-runtime`: a GLB that a web or game-engine configurator resizes at run time."""

import argparse
from pathlib import Path

from .. import io  # its names load numpy on first use, after parsing
from ..io.names import READ_FORMATS, UNITS
from .common import (add_analysis, add_unit, add_up, analysis_options, file_up, print_warnings, progress,
                     size_names, unit_label)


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
    from ..cli import UsageError, print_json
    from ..core import analyze
    from ..io import units
    from ..runtime import export_runtime

    output = Path(args.output)
    if output.suffix.lower() != ".glb":
        raise UsageError(f"the run-time format is GLB: name the output *.glb, got {output.name}")
    io.check_output(output, args.input)
    with progress("reading") as status:
        status(f"reading {Path(args.input).name}")
        asset = io.load(args.input)
        note = _state_unit(asset, args.unit)
        status(f"analysing {asset.mesh.num_faces:,} triangles")
        an = analyze(asset.mesh, groups=asset.part_masks(), up=file_up(args, args.input), **analysis_options(args))
        status(f"writing {output.name}")
        data, layout = export_runtime(asset, an, up=file_up(args, args.input), uv=args.uv)
        io.atomic_write(output, data, protect=asset.sources)
    from ..runtime import read_glb
    recipe = read_glb(data)[0]["scenes"][0]["extras"]["sar"]
    names = size_names(file_up(args, args.input))
    if args.json:
        print_json({"input": str(args.input), "output": str(output), "bytes": len(data),
                    "num_parts": len(layout), "num_textured_parts": sum(e["textured"] for e in layout),
                    "num_parts_with_uv_shares": sum(e["uv_shares"] for e in layout),
                    "sizes": {names[i]: a for i, a in enumerate(("x", "y", "z"))},
                    "recipe": recipe, "warnings": asset.warnings + ([note] if note else [])})
        return 0
    print_warnings(asset.warnings + ([note] if note else []))
    unit = unit_label(asset.unit)
    for i, axis in enumerate(an.axes):
        print(f"{names[i]:6s} {axis.extent:.6g} {unit}".rstrip() +
              f", min {axis.min_extent:.6g}, {len(axis.active_slabs)} active slab(s), strategy {axis.strategy}")
    extra = " (rigid parts carried in _SAR_SAMPLE)" if "sample" in recipe else ""
    with_shares = sum(e["uv_shares"] for e in layout)
    print(f"wrote {output}  ({len(data):,} bytes, {len(layout)} part(s), {with_shares} with UV shares){extra}")
    return 0


def _state_unit(asset, given):
    """Put the user's --unit on a file that states none (the recipe then says it); a note when
    the recipe will state no unit, or when --unit differs from what the file states."""
    from ..cli import UsageError
    from ..io import units

    stated = units.unit_name(asset.unit)
    if stated is None:
        if given is None:
            return "the file states no unit, so neither does the recipe (give --unit)"
        asset.unit = given
        return None
    if given is not None and given != stated:
        raise UsageError(f"{Path(asset.path).name} states its unit ({stated}); --unit {given} is for files "
                         "that state none")
    return None
