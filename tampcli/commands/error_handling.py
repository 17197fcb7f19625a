"""How every command ends: its exit code, and one screen for the user when something goes wrong
(an input error, a bug, Ctrl-C or SIGTERM); tampcli/exitcodes.py has the codes."""
from __future__ import annotations

import os
import signal
import sys

from .. import exitcodes
from ..console import echo


def _terminate_as_interrupt(signum, frame):
    raise KeyboardInterrupt


def run_to_exit(command, argv: list[str]) -> None:
    """Run `command()` (for the command line `argv`) and exit with its code: an int it returns (0 otherwise), the error code of
    a TampError it raises (tampcli/lang/errors.py), 130 on Ctrl-C or SIGTERM, 30 on a bug. With
    --debug (or TAMP_DEBUG set) errors are raised with their traceback instead."""
    # SIGTERM (`timeout`, a batch system, a CI runner) ends a command as Ctrl-C does: an anytime
    # search stops with its best plan and writes its outputs; nothing is left half-written
    try:
        previous = signal.signal(signal.SIGTERM, _terminate_as_interrupt)
    except ValueError:              # not the main thread: signals are not ours to handle
        previous = None
    try:
        code = _run(command, argv)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    sys.exit(code)


def _run(command, argv) -> int:
    from ..lang.errors import TampError

    debug = "--debug" in argv or bool(os.environ.get("TAMP_DEBUG"))
    try:
        code = command()
    except KeyboardInterrupt:
        echo("interrupted", err=True)
        return exitcodes.INTERRUPTED
    except TampError as exc:
        if debug:
            raise
        echo(exc.render(), err=True)
        return exc.exit_code
    except Exception:
        if debug:
            raise
        import traceback

        last = traceback.extract_tb(sys.exc_info()[2])[-1]
        echo(f"internal error: {sys.exc_info()[1]!r} at {os.path.basename(last.filename)}:{last.lineno}\n"
             "this is a bug in tamp; rerun with --debug for the traceback and report it", err=True)
        return exitcodes.CRITICAL_ERROR
    return code if isinstance(code, int) else 0
