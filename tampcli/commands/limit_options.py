"""The click types of the limit options (--time-limit, --memory-limit): a value no limit can
hold (nan, inf, 1e308 seconds, more memory than any machine has) is a usage error (exit 2)
while the command line is read, not a failure in the middle of the run. And `--max-run-size`,
the one option of the commands that read run files (validate, replay)."""
from __future__ import annotations

import click

MAX_TIME_LIMIT = 10 ** 9            # seconds (31 years): the alarm clock takes no more
MAX_MEMORY_LIMIT = 2 ** 50          # bytes (1 PiB): more than any machine's address space holds


class Seconds(click.ParamType):
    """A time limit: a positive finite number of seconds (nan, inf or 1e308 are refused, not run)."""
    name = "seconds"

    def convert(self, value, param, ctx):
        import math

        try:
            seconds = float(value)
        except (TypeError, ValueError):
            self.fail(f"{value!r} is not a number of seconds", param, ctx)
        if not math.isfinite(seconds) or not 0 < seconds <= MAX_TIME_LIMIT:
            self.fail(f"{value!r}: give a number of seconds above 0 and at most {MAX_TIME_LIMIT:,}", param, ctx)
        return seconds


class MemorySize(click.ParamType):
    """A memory limit as written (4G, 500M; MiB without a unit), checked while the command line is read."""
    name = "size"

    def convert(self, value, param, ctx):
        from ..search.limits import parse_memory

        try:
            size = parse_memory(value)
        except ValueError as exc:
            self.fail(str(exc), param, ctx)
        if not 0 < size <= MAX_MEMORY_LIMIT:
            self.fail(f"{value!r}: give a size above 0 and at most 1024T", param, ctx)
        return value


def max_run_size_option(command):
    """--max-run-size MiB, given to the command in bytes (None: the reader's own limit, MAX_RUN_SIZE
    in tampcli/record/reader.py, not imported here: a classical `tamp plan` loads this module)."""
    return click.option("--max-run-size", type=click.IntRange(min=1), default=None, metavar="MiB",
                        callback=lambda ctx, param, mib: mib and mib * 2**20,
                        help="Refuse a run file that holds, or decompresses to, more than this (default 256).")(command)
