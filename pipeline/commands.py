"""`sar families`, `sar generate`, `sar catalogue`: the parametric pipeline on the command line."""

import argparse
import contextlib
import sys
from pathlib import Path

EPILOG_GENERATE = """\
examples:
  sar generate sofa -D width=2100 -o sofa.step
  sar generate bookcase -D height=2000 -D shelves=5 -o bookcase.stl
  sar generate sofa -D 'width=2000+100;' -D 'label="Oslo"' -o sofa.glb
  sar generate sofa -p sofa.json -P compact -o compact.step

The format follows OUT's extension: step (or stp) and brep keep the exact solid; stl, 3mf,
obj and glb write its tessellation (watertight). Sizes are in mm; see sar families for each
family's parameters and ranges. -D takes OpenSCAD's syntax (numbers, "strings", true, false,
undef, [vectors], + - * / % ^ on numbers, a trailing ;); -p/-P an OpenSCAD parameter set.
A name that looks like a misspelt parameter ("widht") is refused with the one it resembles
(--ignore-unknown builds without it); other names the family does not have (design options it
lacks) are left out with a warning; label and OpenSCAD's $ variables are no parameters;
--strict refuses every unknown name.
"""

EPILOG_CATALOGUE = """\
examples:
  sar catalogue sofa -p sofa-sizes.json -o out/sofas --jobs 2
  sar catalogue sofa -p sofa-sizes.json -P compact -o out/sofas --formats stl,glb,step
  sar catalogue chair.obj --up y -p chair-sizes.json -o out/chairs

SETS.json is OpenSCAD's parameter-set format (the Customizer's file, as OpenSCAD writes it):
  {"fileFormatVersion": "1", "parameterSets": {"compact": {"width": "1800"}, ...}}
With a FAMILY the base is the family's build at its default sizes (with each set's other
parameters); with a model file, sets give only width, depth and height, in the file's units.
Every set is checked first: a set with a bad value or a misspelt name ("widht": did you mean
"width"?) is reported and skipped, the others are made. A name that is no parameter of the
source (a design option it lacks: legs, back_panel) makes the variant "approximate", with the
reason in the manifest; label and OpenSCAD's $ variables are no parameters. --ignore-unknown
makes misspelt names too (without them), --strict refuses every unknown name. Every variant is
the base resized, never rebuilt. Up-to-date variants are skipped on a rerun; folders of sets
that are gone are removed. Exit code 0 when every set was made, 3 when some sets were refused
or could not reach their size, 1 otherwise.
"""


def register(commands):
    p = commands.add_parser(
        "families", help="list the parametric furniture families and their parameters",
        description="The parametric families the pipeline builds (cadquery), with each "
        "parameter's default, unit, range and meaning (OpenSCAD Customizer style).",
        epilog="example: sar families --json > families.json")
    p.add_argument("--json", action="store_true", help="print JSON for scripts instead of a table")
    p.set_defaults(run=run_families)

    p = commands.add_parser(
        "generate", help="build a parametric family and write it (STEP, BREP, STL, 3MF, OBJ, GLB)",
        description="Build a family with some parameters set (the others at their defaults) and "
        "write it; the format follows the output's extension.",
        epilog=EPILOG_GENERATE, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("family", metavar="FAMILY", help="a family name (see sar families)")
    p.add_argument("-D", dest="define", action="append", default=[], metavar="NAME=VALUE",
                   help="set a parameter, e.g. -D width=1500 (repeat for more; OpenSCAD's syntax)")
    p.add_argument("-p", dest="sets", metavar="SETS.json",
                   help="take the parameters from a set of this OpenSCAD parameter file")
    p.add_argument("-P", dest="set_name", metavar="NAME",
                   help="the set of -p to use (needed when the file has more than one)")
    p.add_argument("-o", "--output", metavar="OUT", required=True, help="file to write")
    add_strict(p)
    add_ignore_unknown(p)
    p.set_defaults(run=run_generate)

    p = commands.add_parser(
        "catalogue", help="make every size of a catalogue from one base model",
        description="Resize one base model (a family's build or a model file) to every "
        "parameter set of SETS.json, check each variant and write DIR/manifest.json and "
        "DIR/index.html.",
        epilog=EPILOG_CATALOGUE, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("source", metavar="FAMILY|IN", help="a family name or a model file (mesh or STEP)")
    p.add_argument("-p", dest="sets", metavar="SETS.json", required=True,
                   help="parameter sets in OpenSCAD's format")
    p.add_argument("-P", dest="set_name", metavar="NAME", help="make only this parameter set")
    p.add_argument("-o", "--output", metavar="DIR", required=True, help="folder for the catalogue")
    p.add_argument("--formats", default="stl,glb", metavar="LIST",
                   help="comma-separated: stl, glb, obj, 3mf, ply, step (default stl,glb)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (default 1)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask distributed scheduler (e.g. tcp://10.0.0.5:8786) instead")
    p.add_argument("--truth", choices=("sample", "all", "none"), default="sample",
                   help="for a family, which variants are measured against the family rebuilt at "
                   "their size: sample (default: the 2 farthest from the base size, at least one "
                   "per base; the manifest names them), all, or none")
    p.add_argument("--no-truth", dest="truth", action="store_const", const="none",
                   help="the same as --truth none")
    p.add_argument("--force", action="store_true", help="remake variants even when up to date")
    p.add_argument("--parts", action="store_true",
                   help="also write each variant's parts (STL, or 3MF when 3mf is a format) and its "
                   "cut list into VARIANT/parts/; the manifest links each cutlist.csv")
    p.add_argument("--json", action="store_true", help="print the manifest as JSON when done")
    add_strict(p)
    add_ignore_unknown(p)
    from SARWorkbench.cli.common import add_analysis, add_unit, add_up

    add_up(p)
    add_unit(p)
    add_analysis(p)
    p.set_defaults(run=run_catalogue)


def add_strict(parser):
    parser.add_argument("--strict", action="store_true",
                        help="refuse every name the family (or model file) has no parameter for, "
                        "but label and OpenSCAD's $ variables")


def add_ignore_unknown(parser):
    parser.add_argument("--ignore-unknown", action="store_true",
                        help="make sets with a name that looks like a misspelt parameter anyway, "
                        "without it (marked approximate); by default such a set is refused")


def lacking_warning(names, family=None):
    """One warning line naming the design options the sets ask for that the source lacks."""
    names = sorted(names)
    listed = ", ".join(names)
    owner = family or "a model file (it takes width, depth and height)"
    return f"{owner} has no {listed}: those variants are made without, marked approximate"


def _usage(error):
    from SARWorkbench.cli import UsageError

    return UsageError(str(error))


def run_families(args):
    from SARWorkbench.cli import print_json

    from .families import FAMILIES

    if args.json:
        print_json({name: family.to_dict() for name, family in FAMILIES.items()})
        return 0
    for name, family in FAMILIES.items():
        print(f"{name}: {family.description}")
        for p in family.parameters:
            unit = "" if p.is_integer else p.unit
            default = f"{p.default:g} {unit}".rstrip()
            print(f"  {p.name:20s} {default:>10s}   {p.range_text():18s} {p.description}")
        print()
    print("Set parameters with sar generate FAMILY -D name=value; width, depth and height are the "
          "overall extents along x, y and z.")
    return 0


def run_generate(args):
    from SARWorkbench.cli.common import progress

    from .build import MESH_FORMATS, build, export, get_family, output_format, tessellate
    from .params import ParameterError, classify_names

    try:
        family = get_family(args.family)
        given = _generate_values(args)
        lacking = classify_names([p.name for p in family.parameters], given, family.name, args.strict,
                                 args.ignore_unknown)
        values = family.resolve(given)
        kind = output_format(args.output)
    except ParameterError as error:
        raise _usage(error) from None
    if lacking:
        from SARWorkbench.cli.common import print_warnings

        print_warnings([f"{family.name} has no {', '.join(sorted(lacking))}: made without, so the model is "
                        "approximate"])
    out = Path(args.output)
    if not (out.parent if str(out.parent) else Path(".")).is_dir():
        raise _usage(f"cannot write {out}: folder {out.parent} does not exist")
    with progress(f"building {family.name}") as status:
        solid = build(family, values)
        if kind in MESH_FORMATS:
            from SARWorkbench.ops.watertight import check_mesh

            status("tessellating")
            mesh = tessellate(solid)
            report = check_mesh(mesh)
            if not report["is_watertight"]:
                raise RuntimeError(f"the tessellation of {family.name} is not watertight "
                                   f"({report['status']}); nothing written")
            status(f"writing {out.name}")
            export(solid, out, mesh=mesh)
            what = f"{mesh.num_faces:,} triangles, watertight"
        else:
            status(f"writing {out.name}")
            export(solid, out, parts=family.parts(values) if family.is_assembly else None, colors=family.colors)
            count = len(solid.Solids())
            what = ("NOT valid" if not solid.isValid() else "one valid solid" if count == 1
                    else f"{count} valid solids (its parts)")
    size = " x ".join(f"{values[n]:g}" for n in ("width", "depth", "height"))
    print(f"wrote {out}: {family.name} {size} mm, {what}")
    return 0


def _generate_values(args):
    """The values of ``sar generate``: a set of ``-p``/``-P``, with ``-D`` for other names."""
    from .catalogue import CatalogueError, read_parameter_sets
    from .params import parse_assignments

    defined = parse_assignments(args.define)
    if args.sets is None:
        if args.set_name is not None:
            raise CatalogueError("-P names a set of a parameter file: give the file with -p")
        return defined
    sets = read_parameter_sets(args.sets, args.set_name)
    if len(sets) > 1:
        raise CatalogueError(f"{Path(args.sets).name} has {len(sets)} parameter sets: pick one with "
                             f"-P (sets: {', '.join(sets)})")
    (name, values), = sets.items()
    both = [key for key in defined if key in values]
    if both:
        raise CatalogueError(f"{both[0]} is given by -D and by set {name!r} (OpenSCAD would take the "
                             "set's value): give it once")
    return {**values, **defined}


def run_catalogue(args):
    from SARWorkbench.cli import print_json
    from SARWorkbench.cli.common import analysis_options

    from .catalogue import MADE, plan_catalogue, read_parameter_sets, run_catalogue as run
    from .params import ParameterError

    if args.jobs < 1:
        raise _usage(f"--jobs must be at least 1, got {args.jobs}")
    args.jobs = _capped_jobs(args)
    try:
        sets = read_parameter_sets(args.sets, args.set_name)
        options = analysis_options(args)
        if options.get("patterns") == "pitch":
            raise ParameterError("--patterns pitch adds or removes elements, and a catalogue's variants are "
                                 "its base resized as it is: use --patterns regular (the default) or stretch")
        plan = plan_catalogue(args.source, sets, args.formats, args.up, args.truth, options, args.unit,
                              args.parts, args.strict, args.ignore_unknown)  # all checks first
    except ParameterError as error:
        raise _usage(error) from None
    from SARWorkbench.cli.common import print_warnings

    print_warnings([f"{error}: skipped" for error in plan.rejected.values()])
    if plan.ignored:
        print_warnings([lacking_warning(plan.ignored, args.source if plan.kind == "family" else None)])
    reporter = _Reporter(enabled=sys.stderr.isatty())
    with reporter, _catalogue_errors():
        manifest = run(args.source, sets, args.output, formats=args.formats, jobs=args.jobs,
                       scheduler=args.scheduler, up=args.up, truth=args.truth, force=args.force,
                       analysis_options=options, progress=reporter, keep_others=bool(args.set_name),
                       unit=args.unit, parts=args.parts, strict=args.strict, ignore_unknown=args.ignore_unknown)
    if args.json:
        print_json(manifest)
    else:
        run = [v for v in manifest["variants"] if v["name"] in sets]
        ok = sum(v["status"] in MADE for v in run)
        extra = f", {manifest['num_skipped']} up to date" if manifest["num_skipped"] else ""
        if manifest["num_approximate"]:
            extra += f", {manifest['num_approximate']} approximate"
        if plan.rejected:
            extra += f"; {len(plan.rejected)} set(s) refused: {', '.join(plan.rejected)}"
        if manifest["removed"]:
            extra += f"; removed {len(manifest['removed'])} folder(s) of sets no longer there"
        deviations = [max(d for d in (v.get("deviation_mm"), v.get("step_deviation_mm")) if d is not None)
                      for v in run if v.get("deviation_mm") is not None or v.get("step_deviation_mm") is not None]
        worst = (f"; largest deviation from the rebuilt truth {max(deviations):.4f} mm "
                 f"({len(deviations)} checked)" if deviations else "")
        print(f"{ok} of {len(run) + len(plan.rejected)} variant(s) in {args.output}{extra}{worst}")
        print(f"open {Path(args.output) / 'index.html'} to see them")
    failed = [v for v in manifest["variants"] if v["status"] not in MADE and v["name"] in sets]
    if not failed:
        return 3 if plan.rejected else 0
    return 3 if all(v.get("error_kind") == "unreachable" for v in failed) else 1


def _capped_jobs(args):
    """--jobs, at most the cores this process may use (more only add memory and switching)."""
    from .catalogue import available_cores

    cores = available_cores()
    if args.jobs > cores and not args.scheduler:
        print(f"warning: --jobs {args.jobs} is more than the {cores} core(s) here: running {cores} "
              "worker process(es)", file=sys.stderr)
        return cores
    return args.jobs


@contextlib.contextmanager
def _catalogue_errors():
    """What the run itself refuses (its output folder, the base model's files) is bad input; a
    Dask scheduler that cannot be reached is a bad address, one lost during the run a fault."""
    from SARWorkbench.cli import CommandFailed

    from .catalogue import SchedulerError, WorkerLost
    from .params import ParameterError

    try:
        yield
    except ParameterError as error:
        raise _usage(error) from None
    except WorkerLost as error:
        raise CommandFailed(str(error)) from None
    except SchedulerError as error:
        if error.unreachable:
            raise _usage(error) from None
        raise CommandFailed(str(error)) from None


class _Reporter:
    """Progress of a catalogue: a rich progress bar on a terminal, failures as lines on stderr."""

    def __init__(self, enabled):
        self.enabled = enabled
        self.bar = None
        self.task = None

    def __enter__(self):
        if self.enabled:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                TimeRemainingColumn(), console=Console(stderr=True), transient=True)
            self.bar.__enter__()
        return self

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.__exit__(*exc)
        return False

    def __call__(self, event, **data):
        if event == "start" and self.bar is not None:
            self.task = self.bar.add_task("variants", total=data["total"])
        elif event == "stage" and self.bar is not None and self.task is not None:
            self.bar.update(self.task, description=data["text"])
        elif event == "variant":
            record = data["record"]
            if self.bar is not None:
                self.bar.update(self.task, advance=1, description=record["name"])
            if record["status"] not in ("ok", "approximate"):  # approximate ones were warned of
                message = f"variant {record['name']}: failed: {record['error']}"
                if self.bar is not None:
                    self.bar.console.print(message, markup=False, highlight=False)
                else:
                    print(message, file=sys.stderr)
