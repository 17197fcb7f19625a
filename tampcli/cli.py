"""The `tamp` command line. It only wires packages together: parse arguments, call, print, exit.

A plain `tamp plan` (the two files and ordinary options: tampcli/commands/options.py) is read
and run without importing click, the one command a benchmark script or a batch of small tasks
starts hundreds of times; every other command line goes to the click group
(tampcli/commands/group.py), and every command ends the same way (tampcli/exits.py).
"""
from __future__ import annotations

import sys

from .exits import run_to_exit


def main(argv=None):
    args = sys.argv[1:] if argv is None else list(argv)
    if args[:1] == ["plan"]:
        from .commands import plan
        from .commands.options import read_plain

        values = read_plain(args[1:], plan.PARAMETERS)
        if values is not None:
            run_to_exit(lambda: plan.run(**values), args)
    from .commands.group import click_main

    run_to_exit(lambda: click_main(argv), args)


def __getattr__(name):
    # `from tampcli.cli import cli`: the click group, for click's test runner and for embedding
    if name in ("cli", "COMMANDS"):
        from .commands import group

        return getattr(group, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


if __name__ == "__main__":  # pragma: no cover
    main()
