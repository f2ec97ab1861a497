"""What the subcommands share: axis names, units, progress on a terminal."""

import contextlib
import sys
import time
from pathlib import Path

from ..core import defaults
from ..io.names import AXIS_OF, UNITS, size_names  # noqa: F401  (the subcommands take them from here)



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


def analysis_options(args):
    return {"epsilon": args.epsilon, "short_run": args.short_run,
            "frame": "natural" if args.frame == "natural" else None}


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
