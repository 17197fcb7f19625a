"""How every command ends: its exit code, and one screen for the user when something goes wrong
(an input error, a bug, Ctrl-C or SIGTERM, a limit reached inside compiled code);
tampcli/exitcodes.py has the codes."""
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
_own_process: list = []             # [True] while run_to_exit runs this process's own command line
_supervisor: list = []              # in a supervised command: the pipe it answers its supervisor on

# Seconds a supervised command has, past its time limit or a signal, to end by itself before its
# supervisor ends it: a call into compiled code (pybullet loading a large mesh, an OMPL query)
# holds back the alarm and the signal handlers until it returns
GRACE = 1.0


@contextlib.contextmanager
def held_signals():
    """Ctrl-C and SIGTERM wait until the block ends: the outputs of a plan that was found (and
    printed) are written whole. Returns the list of signals that arrived meanwhile."""
    _held.append([])
    _answer(b"o")                   # the supervisor waits: the outputs are written whole
    try:
        yield _held[-1]
    finally:
        _held.pop()


def _terminate_as_interrupt(signum, frame):
    _answer(b"s")
    if _held:                       # outputs being written: they finish first, then the process ends
        _held[-1].append(signum)
        _interrupted_frames.append(frame)
        return
    if _interrupted_frames:         # a second one (from the process group and the supervisor): ending already
        return
    # The interrupted frames hold the search's open list and closed set (GBs in a long run).
    # Kept, they are not freed object by object (seconds) while the exception unwinds; the
    # process ends with os._exit once its outputs are written (run_to_exit). No garbage
    # collection either: each would walk all of it again, for the little work that is left.
    import gc

    gc.disable()
    _interrupted_frames.append(frame)
    raise KeyboardInterrupt


def run_to_exit(command, argv: list[str], own_process: bool = False) -> None:
    """Run `command()` (for the command line `argv`) and exit with its code: an int it returns (0
    otherwise), the error code of a TampError it raises (tampcli/lang/errors.py), 22 on
    MemoryError, 130 on Ctrl-C or SIGTERM, 30 on a bug. With --debug (or TAMP_DEBUG set) errors
    are raised with their traceback instead. `own_process`: `argv` is this process's command line
    (not a command run in-process, as tests do), which `supervise` may then run in a child process."""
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
    if own_process:
        _own_process.append(True)
    try:
        code = _run(command, argv)
    finally:
        _own_process.clear()
        sys.setrecursionlimit(recursion_limit)
        for signum, handler in previous.items():
            signal.signal(signum, handler)
    if _interrupted_frames:         # the outputs are written: end now, without freeing memory
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    if own_process and "ompl" not in sys.modules:
        # The command is over and its files are written and closed (tampcli/atomic.py; stdout and
        # stderr are flushed by the interpreter's end, which still runs atexit and frees modules).
        # The last garbage collection of that end would walk every object the process made only
        # to give back memory the exit gives back anyway: frozen, they are left out of it. Not
        # after OMPL: its bindings (nanobind) print every object of theirs still alive at the
        # exit as a leak, and some are held in cycles only that collection frees.
        import gc

        gc.freeze()
    sys.exit(code)


def _run(command, argv) -> int:
    from ..lang.errors import TampError

    debug = "--debug" in argv or bool(os.environ.get("TAMP_DEBUG"))
    try:
        code = command()
    except KeyboardInterrupt:
        echo("interrupted", err=True)
        return exitcodes.INTERRUPTED
    except MemoryError:             # outside the searches, which stop with their best plan
        echo("memory limit reached", err=True)
        return exitcodes.OUT_OF_MEMORY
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


def supervise(time_limit: float | None, memory_limit: int | None) -> None:
    """Make --time-limit and --memory-limit hold inside compiled code too, as Fast Downward's
    driver does: the command goes on in a child process (under the memory limit as a whole),
    while this process waits for it and ends with its exit code. The child answers (`_answer`)
    when its alarm or a signal reaches Python and when it starts writing its outputs; from then
    on it ends by itself. One that has not answered GRACE seconds past the time limit or a
    signal is inside a call Python cannot interrupt: it is killed, before any output was begun,
    and the exit code is 23 (or 130). Compiled code that aborts on an allocation the memory limit
    refused (pybullet's std::bad_alloc, a crash on a null pointer) gives 22.

    Only for the process's own command line, with a limit, where there is fork."""
    if not _own_process or (time_limit is None and memory_limit is None) or not hasattr(os, "fork"):
        return
    import time

    sys.stdout.flush()
    sys.stderr.flush()
    answers, answer = os.pipe()
    deadline = None if time_limit is None else time.monotonic() + time_limit
    child = os.fork()
    if child == 0:
        os.close(answers)
        _supervisor.append(answer)
        from ..search import limits

        limits.alarm_listeners.append(lambda: _answer(b"a"))
        if memory_limit is not None:
            import resource

            # OpenBLAS (numpy's, scipy's) reserves a buffer of address space for each thread it
            # starts, and retries for ever when the limit refuses one
            os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
            hard = resource.getrlimit(resource.RLIMIT_AS)[1]
            resource.setrlimit(resource.RLIMIT_AS, (memory_limit if hard == resource.RLIM_INFINITY
                                                    else min(memory_limit, hard), hard))
        return
    os.close(answer)
    code, message = _wait_for(child, answers, deadline, memory_limit)
    if message:
        echo(message, err=True)
    os._exit(code)


def _answer(what: bytes) -> None:
    """Tell the supervisor, if there is one: b"a" the alarm was heard, b"s" a signal, b"o" the
    outputs are being written."""
    if _supervisor:
        with contextlib.suppress(OSError):
            os.write(_supervisor[0], what)


def _wait_for(child: int, answers: int, deadline: float | None, memory_limit: int | None) -> tuple[int, str]:
    """The supervisor's side: the exit code for the child's end, and what to say about it."""
    import select
    import time

    signalled: list[tuple[float, int]] = []      # when the first Ctrl-C or SIGTERM came, and which

    def heard(signum, frame):
        signalled.append((time.monotonic(), signum))

    wakeup, woken = os.pipe()
    os.set_blocking(woken, False)
    signal.set_wakeup_fd(woken)     # a signal ends the wait below at once
    for signum in (signal.SIGTERM, signal.SIGINT):
        signal.signal(signum, heard)
    ending = killed = forwarded = False     # ending: the child ends by itself; killed: for not answering
    while True:
        now = time.monotonic()
        # a signal to the whole process group (Ctrl-C, `timeout`) reaches the child too: one to
        # this process alone is passed on if the child has not answered it half GRACE later
        if signalled and not (forwarded or ending) and now >= signalled[0][0] + GRACE / 2:
            with contextlib.suppress(ProcessLookupError):
                os.kill(child, signalled[0][1])
            forwarded = True
        ends = [t + GRACE for t in (deadline, signalled[0][0] if signalled else None) if t is not None]
        if not ending and ends and now >= min(ends):
            os.kill(child, signal.SIGKILL)
            killed = True
            break
        moments = [] if ending else ends + ([signalled[0][0] + GRACE / 2] if signalled and not forwarded else [])
        ready = select.select([answers, wakeup], [], [], max(min(moments) - now, 0) if moments else None)[0]
        if wakeup in ready:
            os.read(wakeup, 512)
        if answers in ready:
            said = os.read(answers, 512)
            if not said:            # its end of the pipe closed: the child has ended
                break
            late = deadline is not None and time.monotonic() >= deadline
            ending = ending or b"o" in said or b"s" in said or (b"a" in said and late)
    status = os.waitpid(child, 0)[1]
    if os.WIFEXITED(status) and not killed:
        return os.waitstatus_to_exitcode(status), ""
    ended_by = os.WTERMSIG(status) if os.WIFSIGNALED(status) else None
    if killed and not signalled:
        return exitcodes.OUT_OF_TIME, (f"no plan: time limit reached; ended {GRACE:g} s past it, inside one call into "
                                       "compiled code (pybullet, OMPL, ...) that Python cannot interrupt")
    if killed or signalled or ended_by in (signal.SIGTERM, signal.SIGINT):
        return exitcodes.INTERRUPTED, "interrupted"
    name = signal.Signals(ended_by).name if ended_by else "?"
    if memory_limit is not None and ended_by in (signal.SIGABRT, signal.SIGSEGV, signal.SIGBUS):
        return exitcodes.OUT_OF_MEMORY, (f"no plan: memory limit reached: compiled code (pybullet, OMPL, ...) "
                                         f"could not allocate within {memory_limit / 2**20:.0f} MiB and ended the "
                                         f"process ({name})")
    return exitcodes.CRITICAL_ERROR, (f"internal error: the command ended on {name}\n"
                                      "this is a bug in tamp; rerun with --debug for the traceback and report it")
