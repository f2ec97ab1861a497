import os
import signal
import sys


def _stop(signum, frame):
    # a signal before the command's own handlers are in place (while it imports): one line
    sys.stderr.write("sar: terminated\n" if signum == signal.SIGTERM else "sar: interrupted\n")
    os._exit(1)


signal.signal(signal.SIGTERM, _stop)
signal.signal(signal.SIGINT, _stop)

from .cli import main  # noqa: E402  (after the handlers: its imports take a while)

sys.exit(main())
