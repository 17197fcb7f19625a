"""Time and memory limits without clock checks in the hot loops, and the collector paused.

The deadline is a SIGALRM that raises OutOfTime wherever the main thread is (between bytecodes);
the memory limit is RLIMIT_AS, so an allocation beyond it raises MemoryError. The driver catches
both, as it catches KeyboardInterrupt, and keeps the best plan reported so far. Signals work only in
the main thread; elsewhere the limits are not enforced. `collector_paused` turns Python's cyclic
collector off around a search that makes no reference cycles (the lifted HTN searches).
"""
from __future__ import annotations

import contextlib
import gc
import re
import signal
import time


class OutOfTime(BaseException):
    """Raised by the SIGALRM handler; a BaseException so that no `except Exception` swallows it."""


# Called when the alarm is heard, before OutOfTime is raised: a supervising process
# (tampcli/commands/error_handling.py) learns that this one is not held inside compiled code
alarm_listeners: list = []

_SIZE = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*([kmgt]?)i?b?\s*$", re.IGNORECASE)


def parse_memory(text: str) -> int:
    """'4G', '500M', '2048' (MiB when no unit) -> bytes."""
    m = _SIZE.match(str(text))
    if not m:
        raise ValueError(f"not a memory size: {text!r} (use e.g. 4G, 500M)")
    number, unit = float(m.group(1)), m.group(2).lower() or "m"
    return int(number * 1024 ** " kmgt".index(unit))


def release(*tables) -> None:
    """Empty the tables of a search that stopped itself at its deadline, before it returns its
    counts. Freeing a large search takes a while (seconds, past a gigabyte), and an alarm that
    rings meanwhile finds the search already stopped: it is let pass, so that the counts reach
    the caller, whose clock is past the deadline too."""
    try:
        for table in tables:
            table.clear()
    except OutOfTime:
        pass


@contextlib.contextmanager
def collector_paused():
    """Python's cyclic garbage collector off inside the block (on again after, if it was on), for a
    search whose tables only grow and make no reference cycles: each collection would only read
    them all again. A depth-first search keeps every network on its path open as suspended
    generators, dozens of objects each, and on a long dive the collections took half of the time
    (Towers: docs/performance.md, session 26)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


class Alarm:
    """What `limits` yields: `rang` turns true when its own alarm went off (not an outer one)."""
    __slots__ = ("rang",)

    def __init__(self):
        self.rang = False


@contextlib.contextmanager
def limits(time_limit: float | None = None, memory_limit: int | None = None):
    """Raise OutOfTime after `time_limit` seconds and MemoryError beyond `memory_limit` bytes, inside
    the block. Nested in another `limits`, the earlier deadline holds, and the outer alarm is set
    again, for what is left of it, when the block ends."""
    alarm = Alarm()
    old_handler = old_rlimit = None
    armed = False
    resource = None
    outer_left = started = 0.0
    if time_limit is not None:
        def on_alarm(signum, frame):
            alarm.rang = True
            for listener in alarm_listeners:
                listener()
            raise OutOfTime()
        outer_left = signal.getitimer(signal.ITIMER_REAL)[0] if hasattr(signal, "getitimer") else 0.0
        if not outer_left or time_limit < outer_left:
            try:
                old_handler = signal.signal(signal.SIGALRM, on_alarm)
            except ValueError:          # not the main thread: no deadline
                pass
            else:
                armed = True
                started = time.monotonic()
                signal.setitimer(signal.ITIMER_REAL, max(time_limit, 0.001))
    if memory_limit is not None:
        try:
            import resource
            old_rlimit = resource.getrlimit(resource.RLIMIT_AS)
            hard = old_rlimit[1]
            soft = memory_limit if hard == resource.RLIM_INFINITY else min(memory_limit, hard)
            resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
        except (ImportError, ValueError, OSError):
            old_rlimit = None
    try:
        yield alarm
    finally:
        if armed:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old_handler)
            if outer_left:
                signal.setitimer(signal.ITIMER_REAL, max(outer_left - (time.monotonic() - started), 0.001))
        if old_rlimit is not None:
            resource.setrlimit(resource.RLIMIT_AS, old_rlimit)
