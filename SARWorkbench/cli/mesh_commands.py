"""`sar analyze`, `sar resize`, `sar check`: the engine on files."""

import argparse
import math
from pathlib import Path

from ..io.names import READ_FORMATS, WRITE_FORMATS, parse_length
from .common import (add_analysis, add_dimensions, add_kind, add_unit, add_up, analysis_options, function_lines,
                     structure_lines,
                     print_warnings, progress)


def register(commands):
    p = commands.add_parser(
        "analyze", help="show what stretches and what keeps its shape, per axis",
        description="Find the protected ranges (features that keep their shape) and the slabs "
        "(straight runs that stretch) of a model along width, depth and height.",
        epilog="example: sar analyze sofa.obj --up y --json > sofa-analysis.json")
    p.add_argument("input", metavar="IN", help=f"model file ({', '.join(READ_FORMATS)})")
    p.add_argument("--json", action="store_true", help="print JSON for scripts instead of a table")
    p.add_argument("--picture", metavar="PNG",
                   help="also draw the model with its functional surfaces (seat, arms, top...) and "
                   "named dimensions (measuring rods, labelled) as a PNG")
    add_up(p)
    add_unit(p)
    add_analysis(p)
    add_kind(p)
    p.set_defaults(run=run_analyze)

    p = commands.add_parser(
        "resize", help="resize a model, keeping its features' shape",
        description="Resize a model to new overall sizes. Only the slabs stretch; rounded edges, "
        "legs, knobs and fillets move without changing shape, and textures repeat.",
        epilog="examples:\n  sar resize sofa.obj -o sofa-260.obj --up y --width 260 --anchor center\n"
        "  sar resize cabinet.step -o cabinet-900.step --width 900 --height 720\n\n"
        "Sizes are overall extents in the file's unit (mm for STEP and 3MF, m for glTF; OBJ, STL, "
        "PLY and OFF state none: --unit, else mm), or in --unit. The output is converted to the "
        "unit and up axis its format states (3MF and STEP: mm, Z up; glTF: m, Y up). A size at "
        "or below an axis' minimum (see sar analyze) is refused with exit code 3.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("input", metavar="IN", help=f"model file ({', '.join(READ_FORMATS)})")
    p.add_argument("-o", "--output", metavar="OUT", required=True,
                   help=f"where to write; format from the extension ({', '.join(WRITE_FORMATS)}, "
                   "or step for a STEP input)")
    for name in ("width", "depth", "height"):
        p.add_argument(f"--{name}", type=_size, metavar=name[0].upper(),
                       help=f"new overall {name} (omit to keep it)")
    p.add_argument("--anchor", choices=("min", "center", "max"), default="min",
                   help="what stays put on each resized axis (default min)")
    p.add_argument("--uv", choices=("gradient", "paper", "off"), default="gradient",
                   help="texture correction: gradient (default, per UV island), paper (the "
                   "paper's rule) or off")
    p.add_argument("--json", action="store_true", help="print a JSON report")
    add_up(p)
    add_unit(p)
    add_analysis(p)
    add_kind(p)
    add_dimensions(p)
    p.set_defaults(run=run_resize)

    p = commands.add_parser(
        "check", help="is a mesh watertight for every reader? volume, genus, parts",
        description="Check a mesh: watertight (closed and consistently oriented for manifold3d, "
        "and no triangle with a repeated corner, no duplicate triangle and every edge used by "
        "exactly two triangles, as trimesh and FreeCAD count), volume, genus and number of "
        "separate parts. Where the readers would disagree it says what each would say.",
        epilog="exit code 0 whether or not it is watertight; read the report")
    p.add_argument("input", metavar="IN")
    p.add_argument("--json", action="store_true", help="print JSON")
    add_union(p)
    add_unit(p)
    p.set_defaults(run=run_check)


def add_union(p):
    """``sar check --union OUT``: the shells joined into one solid."""
    p.add_argument("--union", metavar="OUT",
                   help="also write the separate parts joined into one solid where they touch or "
                   "overlap (manifold3d's union), for printers and OpenSCAD's CGAL; the format "
                   "from OUT's extension")


def _size(text):
    """A size as typed: a positive number, or one with its unit (2600mm, 2.6m, 102in); kept as
    typed for :func:`SARWorkbench.ops.file_sizes`, which knows the file's unit."""
    try:
        parse_length(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None
    return text


def _requested(args, names=("width", "depth", "height")):
    return {name: getattr(args, name) for name in names}


def _file_options(args):
    return {"up": getattr(args, "up", None), "unit": args.unit, "kind": getattr(args, "kind", None),
            **analysis_options(args)}


def run_analyze(args):
    from . import print_json
    from ..ops import analyze_file

    with progress("reading") as status:
        found = analyze_file(args.input, status=status, **_file_options(args))
    asset, an, up, names, unit = found.asset, found.analysis, found.up, found.names, found.unit
    if args.picture:
        from ..ops.function_picture import function_png

        with progress("drawing") as status:
            status(f"drawing {Path(args.picture).name}")
            function_png(found, args.picture)
    if args.json:
        data = found.to_dict()
        if args.picture:
            data["picture"] = str(args.picture)
        print_json(data)
        return 0
    stated = "as the file states" if asset.unit else ("as given" if args.unit else "assumed: the file states none")
    print(f"{Path(args.input).name}: {asset.mesh.num_faces:,} triangles, {asset.num_parts or 1} part(s), "
          f"unit {unit} ({stated}), {up} up")
    print_warnings(asset.warnings)
    if an.frame is not None:
        from ..core.frame import rotation_deg
        print(f"natural frame: turned {rotation_deg(an.frame):.2f} degrees from the file's axes")
    for i, axis in enumerate(an.axes):
        top = "" if math.isinf(axis.max_extent) else f", max {_fmt(axis.max_extent, unit)}"
        print(f"\n{names[i]} ({axis.name}): {_fmt(axis.extent, unit)}, min {_fmt(axis.min_extent, unit)}{top}")
        print(f"  grows by: {axis.strategy}; shrinks by: {axis.shrink_strategy}"
              + (f", then {axis.deep_strategy} beyond {_fmt(axis.extent + axis.deep_from, unit)}"
                 if axis.deep_from is not None else "")
              + (" (mirror-symmetric)" if axis.symmetric else ""))
        if axis.distortion_deg or axis.shrink_distortion_deg:
            print(f"  predicted mean normal change: {axis.distortion_deg:.2f} deg at "
                  f"{an.parameters['reference_growth']:g}x, {axis.shrink_distortion_deg:.2f} deg at "
                  f"{an.parameters['reference_shrink']:g}x")
        if axis.can_resize:
            print(f"  where it stretches  |{density_strip(axis)}|  (denser = takes more of a growth)")
        for pattern in axis.patterns:
            print(f"  pattern: {pattern_line(pattern, lambda v: _fmt(v, unit), an.parameters['patterns'])}")
        print(f"  {len(axis.protected)} protected range(s), {axis.num_slabs} run(s):")
        shown = axis.slabs if len(axis.slabs) <= RUNS_SHOWN else axis.slabs[:RUNS_SHOWN]
        for k, slab in enumerate(shown):
            if slab.active:
                state = f"{slab.kind}, grow {slab.ratio:5.3f}"
                if slab.shrinks_otherwise or slab.deep_ratio:
                    state += f", shrink {slab.shrink_share:5.3f}"
                if slab.deep_ratio:
                    state += f", deep {slab.deep_ratio:5.3f}"
            else:
                state = "short, keeps its size"
            hand = ", by hand" if slab.manual else ""
            print(f"    {k:3d}  {slab.lo:12.4f} .. {slab.hi:<12.4f} length {slab.length:10.4f}  {state}{hand}")
        if len(axis.slabs) > RUNS_SHOWN:
            print(f"    ... {len(axis.slabs) - RUNS_SHOWN} more run(s): --json lists them all")
        for note in axis.notes:
            print(f"  note: {note}")
    for line in function_lines(an, names, lambda v: _fmt(v, unit)):
        print(line)
    for line in structure_lines(an.structure()):
        print(line)
    if args.picture:
        print(f"wrote {args.picture}  (functional surfaces and named dimensions drawn on the model)")
    return 0


def pattern_line(pattern, length, mode):
    """One line of ``sar analyze`` on a row of congruent elements (``mode``: the analysis' patterns)."""
    what = "parts" if pattern.source == "parts" else "protected ranges"
    kept = ("kept regular (whole, gaps alike)" + ("" if pattern.regular_shrink else
                                                  " when growing; shrinking keeps the plan's shares")
            + (", laid out at its pitch by a resize" if mode == "pitch" and pattern.source == "parts" else "")
            if pattern.regular else "stretched with the rest (--patterns stretch)" if mode == "stretch" else
            "left as the distribution has it (what one gap protects another would stretch)")
    return (f"{pattern.count} congruent {what} at a pitch of {length(pattern.pitch)} (each {length(pattern.element_length)}, "
            f"gaps {length(float(pattern.gaps.mean()))}) from {pattern.lo:.6g} to {pattern.hi:.6g}: {kept}")


#: Runs listed per axis in the text output (a graded distribution can hold a hundred).
RUNS_SHOWN = 12

#: Characters of the stretch strip, from none to the densest.
STRIP_LEVELS = " .:-=+*#"


def density_strip(axis, width=48, direction="grow"):
    """A line of characters along the axis: how much of a change each stretch of it takes."""
    import numpy as np

    edges = np.linspace(axis.lo, axis.hi, width + 1)
    share = np.diff(axis.share_coordinate(edges, direction))
    if not share.max() > 0:
        return " " * width
    level = np.ceil(share / share.max() * (len(STRIP_LEVELS) - 1)).astype(int)
    return "".join(STRIP_LEVELS[k] for k in level)


def run_resize(args):
    from . import UsageError, print_json
    from ..ops import resize_file

    requested = _requested(args)
    if all(v is None for v in requested.values()) and not (args.dim or args.range):
        raise UsageError("give at least one of --width, --depth, --height, --dim, --range")
    step_out = Path(args.output).suffix.lower() in (".step", ".stp")
    if step_out and (args.dim or args.range):
        raise UsageError("--dim and --range resize meshes: a STEP output is the solid resized by "
                         "--width, --depth, --height")
    with progress("resizing the solid" if step_out else "reading") as status:
        report = resize_file(args.input, args.output, anchor=args.anchor, uv=args.uv, dims=dict(args.dim),
                             ranges=args.range, status=status, **requested, **_file_options(args))
    if args.json:
        print_json(report.to_dict())
        return 0
    if report.exact:
        print(f"wrote {args.output}  (exact solid, {report.step['summary']})")
        return 0
    print_warnings(report.warnings)
    for i, name in enumerate(report.names):
        if not report.resized[i]:
            continue
        axis = report.axes[name]
        print(f"{name:6s} {_fmt(report.size_before[i], report.unit)} -> {_fmt(report.size_after[i], report.unit)}  "
              f"({axis['num_active_slabs']} slab(s) stretched, strategy {axis['strategy']})")
        print_warnings(f"{name}: {note}" for note in axis["notes"])
    for name, change in report.dimensions.items():
        print(f"{name} {_fmt(change['before'], report.unit)} -> {_fmt(change['after'], report.unit)}  (inside it only)")
    for run in report.ranges:
        print(f"{run['axis']} {run['lo']:.6g}..{run['hi']:.6g}: {_fmt(run['hi'] - run['lo'], report.unit)} -> "
              f"{_fmt(run['length'], report.unit)}")
    converted = ""
    if report.converted:
        kind = Path(args.output).suffix.lstrip(".").upper()
        if report.format_states_unit:
            converted = f", written in {report.output_unit} with {report.output_up} up as {kind} states"
        else:  # a format that states no unit: say what its numbers are
            converted = (f", written in {report.output_unit} (the input is in {report.unit}; {kind} "
                         f"states no unit) with {report.output_up} up")
    print(f"wrote {args.output}  (mean normal change {report.normal_change_deg:.3f} deg{converted})")
    return 0


def run_check(args):
    from . import print_json
    from ..ops import check_file

    with progress("reading") as status:
        report = check_file(args.input, unit=args.unit, union=args.union, status=status)
    unit = report["unit"]
    if args.json:
        print_json(report)
        return 0
    if report["is_watertight"]:
        volume = f"{report['volume']:.6g}" + (f" {unit}^3" if unit else "")
        print(f"{Path(args.input).name}: watertight, volume {volume}, genus {report['genus']}, "
              f"{report['num_parts']} part(s), {report['num_triangles']:,} triangles")
    else:
        print(f"{Path(args.input).name}: NOT watertight ({report['status']}), {report['num_parts']} part(s), "
              f"{report['num_triangles']:,} triangles")
    for note in report["notes"]:
        print(f"  note: {note}")
    contacts = report.get("contacts")
    if contacts and (contacts["touching"] or contacts["overlapping"]):
        print(f"  note: {len(contacts['touching'])} pair(s) of parts touch, {len(contacts['overlapping'])} "
              "overlap: a union (OpenSCAD's CGAL, a slicer) has to join them; --union OUT joins them here")
    if "union" in report:
        union = report["union"]
        state = "watertight" if union["is_watertight"] else "NOT watertight"
        print(f"wrote {union['output']}: the parts joined, {union['num_parts']} part(s), {state}")
    return 0


def _fmt(value, unit):
    return f"{value:.6g} {unit}".rstrip()
