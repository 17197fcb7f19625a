"""The results file: JSON lines, one row (a JSON object) per run; docs/bench.md documents the fields.

Rows are appended as runs end, so an interrupted sweep keeps what it did and a repeated call
resumes, skipping the runs already in the file; when a sweep ends the file is rewritten, atomically,
in a fixed order (problem, configuration, seed), so two sweeps of one suite give files that differ
only in what was measured (times, memory).
"""
from __future__ import annotations

import json
import os

from ..atomic import write_text_atomically
from ..lang.errors import TampError, UsageError

FIELDS = ("problem", "domain", "size", "config", "seed", "status", "exit_code", "wall_time", "cpu_time",
          "peak_memory_mb", "expansions", "plan_cost", "plan_length", "valid", "planner", "time_limit",
          "memory_limit", "error")
# what differs from one sweep of a suite to the next on the same machine, even when nothing else does
MEASURED = ("wall_time", "cpu_time", "peak_memory_mb")


class ResultsError(TampError):
    """A results file that cannot be read: input error (exit 31)."""


def key(row: dict) -> tuple[str, str, int]:
    return (row["problem"], row["config"], row["seed"])


def read_results(path: str, missing_ok: bool = False) -> list[dict]:
    """The rows of a results file; a last line cut short (the sweep was killed while writing it)
    is left out, any other line that is not a row is an error."""
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except FileNotFoundError:
        if missing_ok:
            return []
        raise ResultsError(f"{path}: error: no such results file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ResultsError(f"{path}: error: cannot read it: {exc}") from None
    rows = []
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
            key(row)
        except (ValueError, KeyError, TypeError):
            if number == len(lines):             # no newline after it: a write that was cut short
                continue
            raise ResultsError(f"{path}:{number}: error: not a results row (a JSON object with problem, config "
                               f"and seed)") from None
        rows.append(row)
    return rows


class ResultsFile:
    """The results file of one sweep: the rows there already, and the rows added as runs end."""

    def __init__(self, path: str):
        self.path = path
        self.rows = {key(row): row for row in read_results(path, missing_ok=True)}

    def check_definitions(self, configs, time_limit: float, memory_limit: str) -> None:
        """A configuration of the suite must mean what it meant when the file's rows were run, under
        the same limits: a results file holds one sweep."""
        defined = {c.name: c.definition for c in configs}
        for row in self.rows.values():
            if row["config"] in defined and row.get("planner") != defined[row["config"]]:
                raise UsageError(
                    f"{self.path}: its runs of {row['config']} were run as {row.get('planner')!r}; the suite "
                    f"now says {defined[row['config']]!r}\n  hint: give another results file (-o), or rename "
                    f"the configuration")
            if (row.get("time_limit"), row.get("memory_limit")) != (time_limit, memory_limit):
                raise UsageError(
                    f"{self.path}: its runs were run with time_limit {row.get('time_limit')} and memory_limit "
                    f"{row.get('memory_limit')}; the suite now says {time_limit} and {memory_limit}\n"
                    f"  hint: give another results file (-o)")

    def done(self, run_key) -> bool:
        return run_key in self.rows

    def add(self, row: dict) -> None:
        """Append `row` at once: a sweep stopped now keeps it."""
        self.rows[key(row)] = row
        try:
            with open(self.path, "a+", encoding="utf-8") as f:
                f.seek(0, os.SEEK_END)
                if f.tell() and not _ends_with_newline(self.path):
                    f.write("\n")        # after a line cut short
                f.write(json.dumps(row) + "\n")
        except OSError as exc:
            raise UsageError(f"{self.path}: cannot write it: {exc.strerror or exc}") from None

    def finish(self) -> list[dict]:
        """Rewrite the file with its rows in order; the rows."""
        rows = sorted(self.rows.values(), key=key)
        write_text_atomically(self.path, "".join(json.dumps(row) + "\n" for row in rows))
        return rows


def _ends_with_newline(path: str) -> bool:
    with open(path, "rb") as f:
        f.seek(-1, os.SEEK_END)
        return f.read(1) == b"\n"


def without_measurements(row: dict) -> dict:
    """A row less what varies between two sweeps of the same runs."""
    return {k: v for k, v in row.items() if k not in MEASURED}
