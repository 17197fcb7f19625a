"""The planner's time limit in CPU seconds of this process, not wall-clock seconds.

A trial replans while the machine may be busy with other work: on a wall clock, a planner that
finds its plan in 2 s alone runs out of 10 s when four other processes share its core, and the
trial fails for want of a plan, not for anything the robot did. On the process's CPU clock
(ITIMER_PROF: user and system time), a limit buys the same search however loaded the machine.

The timer raises the search package's OutOfTime, which solve_task catches as its own limit's
(SIGPROF is not its SIGALRM: the two timers do not cancel each other). Signals work only in the
main thread; elsewhere `cpu_limit` enforces nothing and says so, and the caller falls back to
the wall-clock limit.
"""
from __future__ import annotations

import contextlib
import signal


@contextlib.contextmanager
def cpu_limit(seconds: float | None):
    """Raise OutOfTime once this process has spent `seconds` more CPU time; yields whether it is
    enforced (False for None, or outside the main thread)."""
    from ..search.limits import OutOfTime

    if seconds is None:
        yield False
        return

    def on_timer(signum, frame):
        raise OutOfTime()
    try:
        old = signal.signal(signal.SIGPROF, on_timer)
    except ValueError:          # not the main thread
        yield False
        return
    signal.setitimer(signal.ITIMER_PROF, max(seconds, 0.001))
    try:
        yield True
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, old)
