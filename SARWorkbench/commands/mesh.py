"""`sar analyze`, `sar resize`, `sar check`: the engine on files."""

import argparse
import math
from pathlib import Path

from ..io.names import READ_FORMATS, WRITE_FORMATS
from .common import (AXIS_OF, add_analysis, add_dimensions, add_kind, add_unit, add_up, analysis_options,
                     dimension_words, file_up, function_lines, print_warnings, progress, size_names, size_words)


def register(commands):
    p = commands.add_parser(
        "analyze", help="show what stretches and what keeps its shape, per axis",
        description="Find the protected ranges (features that keep their shape) and the slabs "
        "(straight runs that stretch) of a model along width, depth and height.",
        epilog="example: sar analyze sofa.obj --up y --json > sofa-analysis.json")
    p.add_argument("input", metavar="IN", help=f"model file ({', '.join(READ_FORMATS)})")
    p.add_argument("--json", action="store_true", help="print JSON for scripts instead of a table")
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
    add_unit(p)
    p.set_defaults(run=run_check)


def _size(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive size, got {text}")
    return value


def _load_and_analyze(args, status, output_kind=None):
    from .. import io
    from ..core import analyze

    status(f"reading {Path(args.input).name}")
    asset = io.load(args.input, output_kind=output_kind)
    status(f"analysing {asset.mesh.num_faces:,} triangles")
    # the file's objects and nodes are parts too: two of them whose corners meet stay two (one
    # part needs no groups: 8 bytes a vertex saved, and the weld's work)
    groups = asset.part_masks() if asset.num_parts > 1 else None
    return asset, analyze(asset.mesh, groups=groups, up=file_up(args, args.input), kind=getattr(args, "kind", None),
                          **analysis_options(args))


def run_analyze(args):
    from ..cli import print_json
    from ..core import AXES
    from ..io import units

    with progress("reading") as status:
        asset, an = _load_and_analyze(args, status)
    up = file_up(args, args.input)
    names = size_names(up)
    file_unit, _, note = units.resolve_unit(asset.unit, args.unit)
    unit = file_unit
    if args.json:
        data = an.to_dict()
        data["input"] = str(args.input)
        data["unit"] = file_unit
        data["unit_stated"] = asset.unit is not None
        data["up"] = up
        data["sizes"] = {names[i]: AXES[i] for i in range(3)}
        data["warnings"] = asset.warnings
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
        print(f"  {len(axis.protected)} protected range(s), {axis.num_slabs} run(s):")
        shown = axis.slabs if len(axis.slabs) <= RUNS_SHOWN else axis.slabs[:RUNS_SHOWN]
        for k, slab in enumerate(shown):
            if slab.active:
                state = f"{slab.kind}, grow {slab.ratio:5.3f}"
                if abs(slab.shrink_share - slab.ratio) > 1e-9 or slab.deep_ratio:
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
    return 0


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
    import numpy as np

    from .. import io
    from ..cli import UsageError, print_json
    from ..core import resize
    from ..core.metrics import resize_normal_change
    from ..io import representable, units

    up = file_up(args, args.input)
    axis_of = AXIS_OF[up]
    requested = {name: getattr(args, name) for name in axis_of}
    if all(v is None for v in requested.values()) and not (args.dim or args.range):
        raise UsageError("give at least one of --width, --depth, --height, --dim, --range")
    typed = [None] * 3
    for name, value in requested.items():
        typed[axis_of[name]] = value
    out_kind = Path(args.output).suffix.lower().lstrip(".")
    if out_kind not in ("step", "stp"):
        io.file_format(args.output, io.WRITE_FORMATS, "write")
    io.check_output(args.output, args.input)  # before any work: a bad output fails fast
    if out_kind in ("step", "stp"):
        if args.dim or args.range:
            raise UsageError("--dim and --range resize meshes: a STEP output is the solid resized by "
                             "--width, --depth, --height")
        return _resize_step(args, typed, up)
    with progress("reading") as status:
        asset, an = _load_and_analyze(args, status, output_kind=out_kind)
        file_unit, size_unit, note = units.resolve_unit(asset.unit, args.unit)
        factor = units.scale_factor(size_unit, file_unit)
        size = [None if v is None else v * factor for v in typed]
        status("resizing")
        dims = {name: value * factor for name, value in args.dim}
        ranges = [(axis, lo * factor, hi * factor, length * factor) for axis, lo, hi, length in args.range]
        with size_words(up, size_unit, 1.0 / factor), dimension_words(size_unit, 1.0 / factor):
            out = resize(asset.mesh, an, size, anchor=args.anchor, uv=args.uv, dims=dims, ranges=ranges)
        representable.refuse_unrepresentable(
            an, asset.mesh, out, size, out_kind, units.output_frame(out_kind, file_unit, up)[0],
            names=[f"the {name}" for name in size_names(up)], unit=size_unit, per_file_unit=1.0 / factor)
        status(f"writing {Path(args.output).name}")
        written = io.save(asset, out, args.output, unit=file_unit, up=up)
        # the figures it prints, from the analysis and the triangles that turn (not the full report)
        # (a dimension's map is not the sizes' one: then every triangle's normal is computed)
        report = resize_normal_change(asset.mesh, out, an, None if dims or ranges else size)
    names = size_names(up)
    unit = file_unit
    notes = list(asset.warnings)
    if note and (size_unit != file_unit or out_kind in units.FORMAT_UNIT):
        notes.append(note)
    if args.json:
        print_json({
            "input": str(args.input), "output": str(args.output), "unit": file_unit,
            "size_unit": size_unit, "up": up, "output_unit": written["unit"], "output_up": written["up"],
            "size_before": dict(zip(names, report["extents_before"])),
            "size_after": dict(zip(names, report["extents_after"])),
            "axes": {names[i]: {"axis": a.name, "strategy": a.strategy, "min_extent": a.min_extent,
                                "max_extent": None if math.isinf(a.max_extent) else a.max_extent,
                                "num_active_slabs": len(a.active_slabs), "notes": list(a.notes)}
                     for i, a in enumerate(an.axes)},
            "normal_change_deg": report["normal_change_deg"],
            "max_normal_change_deg": report["max_normal_change_deg"],
            "kind": an.kind,
            "dimensions": {name: {"before": an.dimension(name).length, "after": value} for name, value in dims.items()},
            "ranges": [{"axis": axis, "lo": lo, "hi": hi, "length": length} for axis, lo, hi, length in ranges],
            "warnings": notes,
        })
        return 0
    print_warnings(notes)
    for i, name in enumerate(names):
        before, after = report["extents_before"][i], report["extents_after"][i]
        if size[i] is None:
            continue
        axis = an.axes[i]
        print(f"{name:6s} {_fmt(before, unit)} -> {_fmt(after, unit)}  "
              f"({len(axis.active_slabs)} slab(s) stretched, strategy {axis.strategy})")
        print_warnings(f"{name}: {note}" for note in axis.notes)
    for name, value in dims.items():
        print(f"{name} {_fmt(an.dimension(name).length, unit)} -> {_fmt(value, unit)}  (inside it only)")
    for axis, lo, hi, length in ranges:
        print(f"{axis} {lo:.6g}..{hi:.6g}: {_fmt(hi - lo, unit)} -> {_fmt(length, unit)}")
    converted = ""
    if not np.array_equal(written["matrix"], np.eye(4)):
        converted = f", written in {written['unit']} with {written['up']} up as {out_kind.upper()} states"
    print(f"wrote {args.output}  (mean normal change {report['normal_change_deg']:.3f} deg{converted})")
    return 0


def _resize_step(args, typed, up):
    from ..cli import UsageError, print_json
    from ..core import AXES
    from ..io import units

    factor = units.scale_factor(args.unit or "mm", "mm")
    size = [None if v is None else v * factor for v in typed]

    if Path(args.input).suffix.lower() not in (".step", ".stp"):
        raise UsageError("STEP output needs a STEP input (the exact solid is resized, not a mesh)")
    from ..brep.stepfile import resize_step_file
    with progress("resizing the solid"), size_words(up, args.unit or "mm", 1.0 / factor):
        result = resize_step_file(args.input, args.output, size, anchor=args.anchor,
                                  **analysis_options(args))
    if args.json:
        names = size_names(up)
        print_json({**result, "unit": "mm", "size_unit": args.unit or "mm", "up": up,
                    "size_before": dict(zip(names, result["size_before"])),
                    "size_after": dict(zip(names, result["size_after"])),
                    "axes": {names[i]: result["axes"][a] for i, a in enumerate(AXES)}})
        return 0
    print(f"wrote {args.output}  (exact solid, {result['summary']})")
    return 0


def run_check(args):
    from .. import io
    from ..cli import print_json
    from ..io import units
    from ..watertight import check_mesh

    with progress("reading") as status:
        asset = io.load(args.input)
        status("checking with manifold3d")
        report = check_mesh(asset.mesh)
    report["input"] = str(args.input)
    unit = units.resolve_unit(asset.unit, args.unit)[0]
    report["unit"] = unit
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
    return 0


def _fmt(value, unit):
    return f"{value:.6g} {unit}".rstrip()
