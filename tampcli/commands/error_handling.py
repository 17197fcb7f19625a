"""How every command ends: its exit code, and one screen for the user when something goes wrong
(an input error, a bug, Ctrl-C or SIGTERM); tampcli/exitcodes.py has the codes."""
from __future__ import annotations

import contextlib
import os
import signal
import sys

from .. import exitcodes
from ..console import echo

# Every pass over a formula recurses, a few frames per level of nesting: room for the deepest
# text the parser accepts (tampcli/lang/parser.py MAX_NESTING), whatever the pass
RECURSION_LIMIT = 20_000

_interrupted_frames: list = []      # what a signal interrupted, kept alive until the process ends
_held: list = []                    # the signals that arrived inside held_signals(), while it lasts


@contextlib.contextmanager
def held_signals():
    """Ctrl-C and SIGTERM wait until the block ends: the outputs of a plan that was found (and
    printed) are written whole. Returns the list of signals that arrived meanwhile."""
    _held.append([])
    try:
        yield _held[-1]
    finally:
        _held.pop()


def _terminate_as_interrupt(signum, frame):
    if _held:                       # outputs being written: they finish first, then the process ends
        _held[-1].append(signum)
        _interrupted_frames.append(frame)
        return
    # The interrupted frames hold the search's open list and closed set (GBs in a long run).
    # Kept, they are not freed object by object (seconds) while the exception unwinds; the
    # process ends with os._exit once its outputs are written (run_to_exit). No garbage
    # collection either: each would walk all of it again, for the little work that is left.
    import gc

    gc.disable()
    _interrupted_frames.append(frame)
    raise KeyboardInterrupt


def run_to_exit(command, argv: list[str]) -> None:
    """Run `command()` (for the command line `argv`) and exit with its code: an int it returns (0 otherwise), the error code of
    a TampError it raises (tampcli/lang/errors.py), 130 on Ctrl-C or SIGTERM, 30 on a bug. With
    --debug (or TAMP_DEBUG set) errors are raised with their traceback instead."""
    # SIGTERM (`timeout`, a batch system, a CI runner) ends a command as Ctrl-C does: an anytime
    # search stops with its best plan and writes its outputs; nothing is left half-written
    previous = {}
    for signum in (signal.SIGTERM, signal.SIGINT):
        try:
            previous[signum] = signal.signal(signum, _terminate_as_interrupt)
        except ValueError:          # not the main thread: signals are not ours to handle
            break
    recursion_limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(recursion_limit, RECURSION_LIMIT))
    try:
        code = _run(command, argv)
    finally:
        sys.setrecursionlimit(recursion_limit)
        for signum, handler in previous.items():
            signal.signal(signum, handler)
    if _interrupted_frames:         # the outputs are written: end now, without freeing memory
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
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
