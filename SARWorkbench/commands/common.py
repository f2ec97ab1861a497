"""What the subcommands share: axis names, units, progress on a terminal."""

import contextlib
import sys
import time

from ..core import ResizeError

#: Axis index of each size name, per up axis. Width is x; depth and height follow the up axis.
AXIS_OF = {
    "z": {"width": 0, "depth": 1, "height": 2},
    "y": {"width": 0, "height": 1, "depth": 2},
}

UNIT_NAMES = {"millimeters": "mm", "millimeter": "mm", "mm": "mm", "centimeters": "cm",
              "meters": "m", "inches": "in"}


def size_names(up):
    """Names of the x, y, z extents for an up axis, e.g. ("width", "depth", "height")."""
    names = [None] * 3
    for name, index in AXIS_OF[up].items():
        names[index] = name
    return tuple(names)


def unit_label(unit):
    """Short unit for messages ("mm"), or "" when the file does not say."""
    return UNIT_NAMES.get((unit or "").lower(), unit or "")


def add_up(parser):
    parser.add_argument("--up", choices=("z", "y"), default="z",
                        help="the file's up axis: z (FreeCAD, STEP; default) or y (glTF, most OBJ); "
                        "decides which of y and z is depth and which is height")


def add_analysis(parser):
    group = parser.add_argument_group("analysis")
    group.add_argument("--epsilon", type=float, default=0.02, metavar="E",
                       help="a triangle whose normal leans more than this on an axis (|n.a| > E) "
                       "is a feature that keeps its shape (default 0.02, about 1.1 degrees)")
    group.add_argument("--short-run", type=float, default=0.2, metavar="R",
                       help="slabs shorter than R times the longest on their axis keep their size "
                       "(default 0.2; 0 stretches every slab, as the paper does)")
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
def size_words(up, unit):
    """Re-word an unreachable size in the user's terms: "height 10 cm", not "y 10"."""
    try:
        yield
    except ResizeError as error:
        if error.axis is None or getattr(error, "target", None) is None:
            raise
        name = size_names(up)[error.axis]
        unit = f" {unit}" if unit else ""
        if error.minimum is not None:
            limit = f"it must stay above {error.minimum:.6g}{unit}"
        elif error.maximum is not None:
            limit = f"it must stay below {error.maximum:.6g}{unit}"
        else:
            limit = "nothing along it can stretch"
        why = str(error).split("(", 1)[1].rstrip(")") if "(" in str(error) else ""
        raise ResizeError(f"cannot make the {name} {error.target:.6g}{unit}: {limit}"
                          + (f" ({why})" if why else ""), axis=error.axis,
                          minimum=error.minimum, maximum=error.maximum) from None
