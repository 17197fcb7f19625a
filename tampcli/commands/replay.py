"""`tamp replay run.mcap`: the plan step by step, with the facts each step adds and deletes."""
from __future__ import annotations

import click

from .. import exitcodes

HELP = f"""Step through a run file: for each step, the facts it adds and deletes.

The run's own domain and problem (stored in it) are executed, so this shows what the plan
really does. Derived facts that change are listed after the basic ones, marked '*'.
`-o replay.mcap` writes the state after each step as timestamped messages (/state,
one per second of log time) with a log line per step (/log, foxglove.Log), for Foxglove.

\b
Exit codes: {exitcodes.SUCCESS} the plan replays to its goal; {exitcodes.PLAN_INVALID} a step cannot be applied or
the goal is not reached (the steps before are still shown and written); {exitcodes.INPUT_ERROR} the run file cannot be read.
"""


def _table(steps, title=None):
    from rich.table import Table

    from ..validate.report import number_text

    table = Table(title=title, show_lines=True, expand=False)
    table.add_column("#", justify="right")
    table.add_column("action")
    table.add_column("cost", justify="right")
    table.add_column("adds", style="green")
    table.add_column("deletes", style="red")
    for s in steps:
        adds = [*s.added, *(f"{f} *" for f in s.derived_added)]
        dels = [*s.deleted, *(f"{f} *" for f in s.derived_deleted)]
        adds += [f"{name} = {number_text(new)}" for name, _, new in s.fluents]
        table.add_row(str(s.index), s.label, number_text(s.cost), "\n".join(adds) or "-", "\n".join(dels) or "-")
    return table


@click.command("replay", help=HELP)
@click.argument("run_file", type=click.Path(exists=True, dir_okay=False))
@click.option("--step", "pause", is_flag=True, help="Show one step at a time; press Enter for the next (in a terminal).")
@click.option("-o", "--output", type=click.Path(dir_okay=False, writable=True),
              help="Write a replay log (MCAP) with the state after each step.")
def command(run_file, pause, output):
    from rich.console import Console

    from ..lang.errors import UsageError
    from ..record import read_run
    from ..replay import replay_run, write_replay

    console = Console(highlight=False)
    replay = replay_run(read_run(run_file))
    report = replay.report
    # plain lines through click (rich would wrap them at its width); only the table through rich
    click.echo(f"{run_file}: {len(replay.run.plan.steps)} steps, "
               f"domain {replay.run.inputs['domain'].name}, problem {replay.run.inputs['problem'].name}")
    if pause:
        for s in replay.steps:
            console.print(_table([s]))
            click.pause("press Enter for the next step (Ctrl-C to stop)")
    else:
        console.print(_table(replay.steps))
    click.echo(report.render())
    if output:
        try:
            write_replay(output, replay)
        except OSError as exc:
            raise UsageError(f"-o {output}: cannot write it: {exc.strerror}") from None
        click.echo(f"wrote {output}: {len(replay.states)} states")
    return exitcodes.SUCCESS if report.valid else exitcodes.PLAN_INVALID
