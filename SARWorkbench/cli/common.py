"""What the subcommands share: axis names, units, progress on a terminal."""

import contextlib
import sys
import time
from pathlib import Path

from ..core import defaults
from ..io.names import AXIS_OF, UNITS, parse_length, size_names  # noqa: F401  (the subcommands take them from here)



def add_up(parser):
    parser.add_argument("--up", choices=("z", "y"), default=None,
                        help="the file's up axis: z (FreeCAD, STEP, 3MF) or y (glTF, most OBJ); "
                        "decides which of y and z is depth and which is height (default: what the "
                        "format fixes, y for glTF, else z)")


def add_unit(parser):
    parser.add_argument("--unit", choices=UNITS, default=None,
                        help="the unit of files that state none (OBJ, STL, PLY, OFF; default mm, "
                        "with a note) and of the sizes you give (default: the file's unit); "
                        "outputs are converted to what their format states (3MF and STEP mm, "
                        "glTF m)")


def file_up(args, path):
    """The input's up axis: ``--up``, else what its format fixes, else z."""
    from ..io.units import up_of

    return up_of(Path(path).suffix.lower().lstrip("."), getattr(args, "up", None))


def add_analysis(parser):
    group = parser.add_argument_group("analysis")
    group.add_argument("--epsilon", type=float, default=defaults.EPSILON, metavar="E",
                       help="a triangle whose normal leans more than this on an axis (|n.a| > E) "
                       f"is a feature that keeps its shape (default {defaults.EPSILON:g}, about 1.1 degrees)")
    group.add_argument("--short-run", type=float, default=defaults.SHORT_RUN, metavar="R",
                       help="slabs shorter than R times the longest on their axis keep their size "
                       f"(default {defaults.SHORT_RUN:g}; 0 stretches every slab, as the paper does)")
    group.add_argument("--frame", choices=("own", "natural"), default="own",
                       help="own: sizes along the file's x, y, z (default); natural: first turn "
                       "the part to line its faces up with the axes (for parts a file holds a few "
                       "degrees rotated); sizes then mean extents in that frame")
    group.add_argument("--patterns", choices=defaults.PATTERN_MODES, default=defaults.PATTERNS,
                       help="rows of congruent elements at one pitch (slats, spindles, shelves): "
                       "regular keeps them whole with equal gaps (default), pitch keeps their "
                       "spacing and adds or removes elements (meshes), stretch stretches them "
                       "with the rest (the paper's rule)")


def analysis_options(args):
    options = {"epsilon": args.epsilon, "short_run": args.short_run,
               "frame": "natural" if args.frame == "natural" else None}
    if getattr(args, "patterns", defaults.PATTERNS) != defaults.PATTERNS:  # the default is no option at all
        options["patterns"] = args.patterns
    return options


@contextlib.contextmanager
def progress(message, enabled=True):
    """A spinner with elapsed time on stderr while a step runs (terminals only).

    Yields a function that changes the message, for multi-step work.
    """
    if not (enabled and sys.stderr.isatty()):
        yield lambda text: None
        return
    from rich.console import Console

    console = Console(stderr=True)
    start = time.monotonic()
    with console.status(message) as status:
        yield lambda text: status.update(f"{text} ({time.monotonic() - start:.0f} s)")


def print_warnings(warnings):
    """Warnings go to stderr, one line each, so stdout stays the result (or the JSON)."""
    for warning in warnings:
        print(f"warning: {warning}", file=sys.stderr)


@contextlib.contextmanager
def size_words(up, unit, per_file_unit=1.0):
    """Re-word an unreachable size in the user's terms: "height 10 cm", not "y 10".

    ``per_file_unit`` is how many of the user's units make one of the file's (sizes typed in cm
    for a file in mm: 0.1), so the numbers come back in the unit the user typed.
    """
    from ..core import ResizeError

    try:
        yield
    except ResizeError as error:
        if not error.unreachable:
            raise
        raise error.worded(size_names(up), unit, per_file_unit) from None


KIND_CHOICES = ("seating", "bed", "table", "storage", "other")


def add_kind(parser):
    """--kind: what the model is for, instead of what its geometry says."""
    parser.add_argument("--kind", choices=KIND_CHOICES, default=None,
                        help="what the model is for, instead of what its geometry says: seating "
                        "and beds keep their seat, arm and sleeping height when the height changes "
                        "(default: found from the geometry; other keeps the plain rule)")


def add_dimensions(parser):
    """--dim NAME=L and --range AXIS:LO:HI=L: lengths of named dimensions and of runs."""
    group = parser.add_argument_group("dimensions")
    group.add_argument("--dim", action="append", type=dimension_setting, default=[], metavar="NAME=L",
                       help="a named dimension's new length (see sar analyze: seat_height, arm_height, "
                       "back_height, arm_width, seat_depth, sleeping_height, headboard_height, leg_height, "
                       "top_thickness); its change goes inside it only; repeatable")
    group.add_argument("--range", action="append", type=range_setting, default=[], metavar="AXIS:LO:HI=L",
                       help="give the run of an axis (x, y or z of the file) between two coordinates a "
                       "new length, e.g. z:0:430=460; repeatable")


def dimension_setting(text):
    """"seat_height=480" -> ("seat_height", 480.0)."""
    import argparse

    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected NAME=LENGTH, got {text!r}")
    return name.strip(), _length(value)


def range_setting(text):
    """"z:0:430=460" -> ("z", 0.0, 430.0, 460.0)."""
    import argparse

    run, sep, value = text.partition("=")
    parts = run.split(":")
    if not sep or len(parts) != 3 or parts[0] not in ("x", "y", "z"):
        raise argparse.ArgumentTypeError(f"expected AXIS:LO:HI=LENGTH with AXIS x, y or z, got {text!r}")
    try:
        lo, hi = float(parts[1]), float(parts[2])
    except ValueError:
        raise argparse.ArgumentTypeError(f"the ends of a range are numbers, got {text!r}") from None
    if not lo < hi:
        raise argparse.ArgumentTypeError(f"a range needs LO < HI, got {text!r}")
    return parts[0], lo, hi, _length(value)


def _length(value):
    """A length as typed, with or without its unit (kept as typed: the file's unit decides)."""
    import argparse

    try:
        parse_length(value)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None
    return value.strip()


def function_lines(an, names, fmt):
    """Lines of `sar analyze` about what the model is for: kind, surfaces, named dimensions."""
    from ..core import AXES

    fn = an.function
    if fn is None:
        return []
    chosen = fn.kind if fn.kind == fn.found else f"{fn.kind} (the geometry says {fn.found})"
    lines = [f"\nkind: {chosen}"]
    for surface in fn.surfaces:
        lines.append(f"  {surface.name}: at {fmt(surface.level)} ({names[fn.up]})")
    if fn.keep is not None:
        lines.append(f"  a change of {names[fn.up]} goes above {fmt(fn.keep)} (below when nothing above can take it)")
    if fn.dimensions:
        lines.append("dimensions (sar resize --dim NAME=L):")
        for d in fn.dimensions:
            runs = ", ".join(f"{AXES[d.axis]} {a:.6g}..{b:.6g}" for a, b in d.ranges)
            lines.append(f"  {d.name:17s} {fmt(d.length):>14s}  along {names[d.axis]} ({runs})")
    return lines


def structure_lines(structure):
    """Lines of `sar analyze` about what a resize keeps whole: accessories, hardware, islands."""
    lines = []
    hardware = structure["hardware"]
    if structure["num_accessories"]:
        lines.append(f"\naccessories: {structure['num_accessories']} part(s) rest loose on the piece and never stretch "
                     f"across (parts {_listed(structure['accessories'])})")
    if hardware["count"]:
        lines.append(f"{'' if lines else chr(10)}hardware: {hardware['count']} part(s) on a panel keep their size and "
                     f"centres (parts {_listed(hardware['parts'])})")
    islands = structure["texture_islands"]
    if islands and (islands["atlas"] or islands["print"]):
        lines.append(f"{'' if lines else chr(10)}texture: {islands['atlas']} atlas region(s) and {islands['print']} "
                     f"print(s) of {islands['islands']} UV islands keep their UVs (the texture stretches there "
                     "instead of repeating)")
    return lines


def _listed(numbers, shown=12):
    text = ", ".join(str(n) for n in numbers[:shown])
    return text + (", ..." if len(numbers) > shown else "")
