"""The `sar` command line (also `python -m SARWorkbench`).

Exit codes: 0 done, 2 bad input or usage, 3 target not reachable, 1 internal fault.
Errors are one line on stderr, never a traceback.
"""

import argparse
import contextlib
import importlib
import json
import sys

from . import parsing as cli_parsing

EXIT_OK, EXIT_FAULT, EXIT_BAD_INPUT, EXIT_UNREACHABLE = 0, 1, 2, 3

#: Modules that add subcommands: each has ``register(subparsers)``; a parser it adds sets
#: ``run=function(args) -> exit code``. Imported lazily, so `sar --help` stays fast.
COMMAND_MODULES = (
    "SARWorkbench.cli.mesh_commands",       # analyze, resize, check
    "SARWorkbench.cli.runtime_command",    # export-runtime
    "SARWorkbench.cli.parts_command",      # parts
    "pipeline.commands",                # families, generate, catalogue
    "SARWorkbench.cli.completion", # completion (of all the above)
)

EPILOG = """\
examples:
  sar generate sofa -D width=2100 -o sofa.step        build a parametric sofa (mm)
  sar analyze sofa.step                               what stretches, what stays, per axis
  sar resize sofa.step -o sofa-2600.step --width 2600 --anchor center
  sar resize sofa.step -o sofa-2600.stl --width 2600  (a mesh output: any of stl obj glb 3mf ...)
  sar check sofa-2600.stl                             watertight? volume, genus, parts
  sar parts cabinet.step --width 1200 -o parts/       each part as a file, and cutlist.csv
  sar resize couch.obj -o wide.obj --up y --width 260 (a Y-up OBJ in cm: width x, height y)
  sar families                                        parametric furniture you can build
  sar catalogue sofa -p sizes.json -o catalogue/      one variant per parameter set
  source <(sar completion bash)                       complete commands and options (or zsh)

Width is x, depth is y, height is z (FreeCAD's frame); --up y is for Y-up assets (glTF, most
OBJ from asset stores): width x, height y, depth z. Sizes are in the file's unit (mm for STEP,
3MF and FreeCAD, m for glTF; --unit for OBJ, STL, PLY, OFF, which state none: default mm).
Outputs are converted to the unit and up axis their format states (3MF, STEP: mm, Z up; glTF:
m, Y up). Exit codes: 0 done, 2 bad input, 3 size not reachable, 1 internal fault.
"""


class UsageError(Exception):
    """Bad arguments found after parsing (exit 2)."""


class CommandFailed(Exception):
    """A fault outside the program (a cluster that went away): exit 1, its one line as it is,
    not reported as a bug."""


class ArgumentParser(argparse.ArgumentParser):
    """argparse made strict and helpful (see :mod:`SARWorkbench.cli.parsing`): errors on one
    line (exit 2) pointing at the command's help, the closest command, choice or option
    suggested, no abbreviated long options, no option given twice."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        cli_parsing.register_once_actions(self)

    def error(self, message):
        print(f"{self.prog}: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)

    def _check_value(self, action, value):
        # argparse's own check, with the closest choice suggested ("resise": resize)
        if action.choices is not None and value not in action.choices:
            is_command = isinstance(action, argparse._SubParsersAction)
            raise argparse.ArgumentError(None if is_command else action, cli_parsing.invalid_choice(action, value))

    def parse_args(self, args=None, namespace=None):
        args = sys.argv[1:] if args is None else list(args)
        unknown = cli_parsing.first_unknown_long_option(self, args)
        if unknown:
            parser, message = unknown
            parser.error(message)
        args, extras = self.parse_known_args(args, namespace)
        if extras:
            command = getattr(args, "command", None)
            parser = cli_parsing.subparser(self, command) or self
            parser.error(cli_parsing.unrecognized(self, parser, command, extras))
        cli_parsing.forget_given(args)
        return args


def build_parser():
    parser = ArgumentParser(
        prog="sar", description="Structure-aware resizing of furniture models: stretch the "
        "straight runs, keep rounded edges, legs, knobs and textures as they are.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    from .. import __version__
    parser.add_argument("--version", action="version", version=f"sar {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgumentParser)
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as error:
            if error.name and name.startswith(error.name):
                continue  # that part of the product is not installed here
            raise
        module.register(commands)
    return parser


#: The signals that arrived during this command ("terminated", "interrupted"): whatever exception
#: one became on its way up (inside an import, a C extension reports it as "ImportError:
#: initialization failed"), the command ends with the one line that names it.
_SIGNALLED = []


def _unwinds_on_signals(main):
    """SIGTERM and Ctrl-C unwind the command from its first instruction (handlers installed
    before anything is imported or any worker starts), and end it with one line, exit 1."""
    import functools
    import signal

    def interrupt(signum, frame):
        if _SIGNALLED or _sent_again_later(frame, signum):
            return  # unwinding already: a second exception would cut its clean-up short
        _SIGNALLED.append("interrupted")
        raise KeyboardInterrupt

    @functools.wraps(main)
    def run(argv=None):
        del _SIGNALLED[:]
        previous = {}
        with contextlib.suppress(ValueError):  # not the main thread: leave signals alone
            previous = {signal.SIGTERM: signal.signal(signal.SIGTERM, _terminate),
                        signal.SIGINT: signal.signal(signal.SIGINT, interrupt)}
        try:
            code = main(argv)
        except (KeyboardInterrupt, Terminated):  # before the command's own handling
            code = fail("sar: interrupted", EXIT_FAULT)
        finally:
            for number, handler in previous.items():
                signal.signal(number, handler)
        if _SIGNALLED and argv is None:  # the process' own command line (not a caller's call)
            _exit_without_teardown(code)
        return code
    return run


def _exit_without_teardown(code):
    """End a signalled process without the interpreter's teardown: a library interrupted in
    its import or its work (OCC, VTK) can crash in it (a segfault instead of the one line).
    multiprocessing's own exit work runs first (its semaphores, its finished workers)."""
    import os

    with contextlib.suppress(Exception):
        import multiprocessing
        from multiprocessing import util

        # ended before this one, a worker never finds its pipe closed (and says so in a traceback)
        for child in multiprocessing.active_children():
            child.kill()
        util._exit_function()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


@_unwinds_on_signals
def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help(sys.stderr)
        return EXIT_BAD_INPUT
    from ..core import ResizeError  # numpy: not needed to parse, print help or complete
    from ..core.errors import out_of_memory
    from ..io import FileError

    big_arrays_from_the_system()
    try:
        with quiet_run():
            return int(args.run(args) or EXIT_OK)
    except UsageError as error:
        return fail(f"sar {args.command}: {error}", EXIT_BAD_INPUT)
    except CommandFailed as error:
        return fail(f"sar {args.command}: {error}", EXIT_FAULT)
    except FileError as error:
        return fail(f"sar {args.command}: {error}", EXIT_BAD_INPUT)
    except ResizeError as error:
        return fail(f"sar {args.command}: {error}",
                    EXIT_UNREACHABLE if error.unreachable else EXIT_BAD_INPUT)
    except Terminated:
        return fail("sar: terminated", EXIT_FAULT)
    except ModuleNotFoundError as error:  # an optional part of the product not installed
        from .extras import missing_message

        message = missing_message(error)
        if message is None:
            return fail(f"sar {args.command}: internal error: {type(error).__name__}: {error} "
                        "(please report it with the input file)", EXIT_FAULT)
        return fail(f"sar {args.command}: {message}", EXIT_BAD_INPUT)
    except KeyboardInterrupt:
        return fail("sar: interrupted", EXIT_FAULT)
    except MemoryError as error:  # before Exception: the machine's limit, not the input's fault
        return fail(f"sar {args.command}: {out_of_memory(error)}", EXIT_FAULT)
    except BrokenPipeError:
        return EXIT_OK
    except Exception as error:  # the last line of defence: one line, never a traceback
        return fail(f"sar {args.command}: internal error: {type(error).__name__}: {error} "
                    "(please report it with the input file)", EXIT_FAULT)


class Terminated(BaseException):
    """SIGTERM arrived: unwind (temporary files are removed, workers stopped), then exit."""


def _terminate(signum, frame):
    if _SIGNALLED or _sent_again_later(frame, signum):
        return  # unwinding already: a second exception would cut its clean-up short
    _SIGNALLED.append("terminated")
    raise Terminated()


#: How long a signal that came at a moment it cannot unwind waits before it is sent again (s).
SIGNAL_RETRY_SECONDS = 0.05

#: Where a signal cannot unwind the process (code files, by how their names begin or end).
_UNINTERRUPTIBLE = (("<frozen importlib", ""), ("", "multiprocessing/popen_spawn_posix.py"),
                    ("", "SARWorkbench/io/atomic.py"))


def _sent_again_later(frame, signum):
    """Whether a signal came where unwinding would do harm; then it is sent again shortly.

    - In an import, the exception unwinds through a C extension's initialisation (VTK, which
      cadquery's OCP imports too): the process then segfaults in VTK, or the extension turns it
      into "ImportError: initialization failed", which a library takes for an optional module
      being absent, and the signal is lost while the run goes on to the end.
    - While a worker process is being started, the worker is not yet listed anywhere to be
      ended: it finds its pipe closed and prints a traceback to the user's terminal.
    - While files are written (:mod:`SARWorkbench.io.atomic`): cut short between its steps, a
      write could leave its temporary or its marker behind; it finishes, or puts back, first.
    Sent again until the process is past such a moment, it unwinds it as anywhere else.
    """
    import os
    import threading

    while frame is not None:
        name = frame.f_code.co_filename
        if any(name.startswith(head) and name.endswith(tail) for head, tail in _UNINTERRUPTIBLE):
            timer = threading.Timer(SIGNAL_RETRY_SECONDS, os.kill, (os.getpid(), signum))
            timer.daemon = True
            timer.start()
            return True
        frame = frame.f_back
    return False


#: Arrays at least this big (bytes) are mapped from the system and given back when freed.
BIG_ARRAY_BYTES = 2 << 20


def big_arrays_from_the_system():
    """Have glibc map every array of :data:`BIG_ARRAY_BYTES` or more on its own.

    By default glibc raises that threshold (up to 32 MiB) each time a mapped block is freed, so
    the analysis' later (n,)-sized temporaries come from the heap, where the holes the earlier
    ones left do not fit them: a 1M-triangle GLB resize peaked at 320 MB of which 80 MB were
    such holes, against 245 MB with a fixed threshold (for some 0.3 s more of page faults).
    Elsewhere than glibc, nothing changes.
    """
    import ctypes

    M_MMAP_THRESHOLD = -3  # malloc.h; setting it also stops glibc from moving it
    with contextlib.suppress(OSError, AttributeError, TypeError):
        ctypes.CDLL("libc.so.6").mallopt(M_MMAP_THRESHOLD, BIG_ARRAY_BYTES)


@contextlib.contextmanager
def quiet_run():
    """The terminal belongs to the command: no library warnings or numpy floating-point notes
    before a one-line error, SIGTERM unwinding like Ctrl-C instead of killing mid-write."""
    import logging
    import signal
    import warnings

    previous = None
    with contextlib.suppress(ValueError):  # not the main thread: leave signals alone
        previous = signal.signal(signal.SIGTERM, _terminate)
    root = logging.getLogger()
    silent = logging.NullHandler()  # instead of logging's last resort, which prints warnings bare
    root.addHandler(silent)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import numpy as np

            with np.errstate(all="ignore"):
                yield
    finally:
        root.removeHandler(silent)
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def fail(message, code):
    if _SIGNALLED:  # the signal is the reason, whatever it was raised as
        message, code = f"sar: {_SIGNALLED[0]}", EXIT_FAULT
    print(message.splitlines()[0] if message else "sar: error", file=sys.stderr)
    return code


def print_json(data):
    json.dump(data, sys.stdout, indent=2, allow_nan=False, default=_jsonable)
    sys.stdout.write("\n")


def _jsonable(value):
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"cannot write {type(value).__name__} as JSON")


if __name__ == "__main__":
    sys.exit(main())
