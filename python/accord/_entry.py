"""The ``accord`` console script's entry point (and ``python -m accord``'s).

Python turns Ctrl-C into ``KeyboardInterrupt``, which :func:`accord.cli.main` reports as one
line and exit code 130. Before ``main`` runs, though, the command imports its modules, and a
``KeyboardInterrupt`` there would print a traceback from the console script. So this module,
the first of the command's own, installs a SIGINT handler that prints the same line and exits
at once (nothing has been written or opened yet), and hands Ctrl-C back to Python just before
``main`` takes over. Importing :mod:`accord.cli` from a program of one's own (which is what
tests and embedders do) does not go through here and leaves the program's handler alone.
"""

from __future__ import annotations

import os
import signal
import sys
from types import FrameType

EXIT_INTERRUPTED = 130  # as accord.cli.EXIT_INTERRUPTED


def _quit(signum: int, frame: FrameType | None) -> None:
    os.write(2, b"accord: interrupted\n")
    os._exit(EXIT_INTERRUPTED)


def main() -> int:
    """Import the command line (a Ctrl-C meanwhile: one line, exit 130), then run it."""
    previous = signal.signal(signal.SIGINT, _quit)
    try:
        from accord import cli
    except KeyboardInterrupt:  # raised by an import hook, not by the signal
        print("accord: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        signal.signal(signal.SIGINT, previous)
    return cli.main()
