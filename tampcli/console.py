"""Printing for the commands that run without click or rich on their usual path (`tamp plan`):
lines (`echo`, as click.echo prints text) and two-column "what  value" tables (the statistics),
printed without rich unless the output is a terminal (importing rich is a large share of a small
task's run: docs/performance.md).

The plain text is what rich prints for the same table when not on a terminal: both columns
left-aligned (a long value, such as a planner expression, would push right-aligned numbers far
out), two spaces between.
"""
from __future__ import annotations

import sys


def echo(message: str = "", err: bool = False) -> None:
    """One line on stdout (stderr with `err`), flushed; the stream is looked up at each call, so
    click's test runner and pytest's capture see it."""
    stream = sys.stderr if err else sys.stdout
    stream.write(f"{message}\n")
    stream.flush()


def print_rows(rows: list[tuple[str, str]]) -> None:
    if sys.stdout.isatty():
        from rich.console import Console
        from rich.table import Table

        table = Table(show_header=False, box=None, pad_edge=False)
        table.add_column("what", style="bold")
        table.add_column("value")
        for what, value in rows:
            table.add_row(what, value)
        Console(highlight=False).print(table)
        return
    sys.stdout.write(plain_rows(rows))


def plain_rows(rows: list[tuple[str, str]]) -> str:
    if not rows:
        return ""
    left = max(len(what) for what, _ in rows)
    return "".join(f"{what:<{left}}  {value}".rstrip() + "\n" for what, value in rows)
