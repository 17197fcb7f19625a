"""The `tamp` command line. It only wires packages together: parse arguments, call, print, exit.

Subcommands live in `tampcli.commands.<name>` and are imported only when used, so
`tamp --version` and `tamp plan` on a tiny task start fast.
"""
from __future__ import annotations

import importlib
import os
import signal
import sys

import click

from . import __version__, exitcodes, startup

# command name -> (module, one-line help); the help is here so `tamp --help` imports nothing
COMMANDS = {
    "check": ("check", "Parse and check PDDL files; print a summary."),
    "fmt": ("fmt", "Print a PDDL file in canonical form (or --check that it is)."),
    "ground": ("ground", "Ground a task by relaxed reachability; print counts and timings."),
    "plan": ("plan", "Find a plan for a domain and problem."),
    "planners": ("planners", "List the registered planners, searches and heuristics."),
    "replay": ("replay", "Step through a run file (facts added and deleted per step); robot runs: re-simulate with physics, render."),
    "validate": ("validate", "Check plans (run files or plan files) like VAL; exit 1 if invalid."),
}


class LazyGroup(click.Group):
    def list_commands(self, ctx):
        return sorted(COMMANDS)

    def get_command(self, ctx, name):
        if name not in COMMANDS:
            return None
        module_name, _ = COMMANDS[name]
        try:
            module = importlib.import_module(f"tampcli.commands.{module_name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"tampcli.commands.{module_name}":
                return None
            raise
        if not getattr(module, "LOADS_WITHOUT_COLLECTOR", False):
            startup.loaded()            # tampcli/startup.py: the collector is back on from here
        return module.command

    def format_commands(self, ctx, formatter):
        rows = [(name, COMMANDS[name][1]) for name in self.list_commands(ctx)]
        with formatter.section("Commands"):
            formatter.write_dl(rows)

    def format_epilog(self, ctx, formatter):
        with formatter.section("Exit codes"):
            formatter.write_dl([(str(code), text) for code, text in exitcodes.TABLE])


def debug_enabled() -> bool:
    ctx = click.get_current_context(silent=True)
    while ctx is not None:
        if ctx.obj and ctx.obj.get("debug"):
            return True
        ctx = ctx.parent
    return bool(os.environ.get("TAMP_DEBUG"))


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"], "show_default": True})
@click.version_option(__version__, "--version", prog_name="tamp")
@click.option("--debug", is_flag=True, help="Show Python tracebacks for errors.")
@click.pass_context
def cli(ctx, debug):
    """tamp: parse, plan, record, validate and replay task and motion planning problems."""
    ctx.ensure_object(dict)
    ctx.obj["debug"] = debug


def _terminate_as_interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None):
    # SIGTERM (`timeout`, a batch system, a CI runner) ends a command as Ctrl-C does: an anytime
    # search stops with its best plan and writes its outputs; nothing is left half-written
    try:
        previous = signal.signal(signal.SIGTERM, _terminate_as_interrupt)
    except ValueError:              # not the main thread: signals are not ours to handle
        previous = None
    try:
        _main(argv)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _main(argv):
    from .lang.errors import TampError

    try:
        rv = cli.main(args=argv, prog_name="tamp", standalone_mode=False)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
    except click.ClickException as exc:
        exc.show()
        sys.exit(exitcodes.USAGE_ERROR)
    except click.exceptions.Abort:
        click.echo("interrupted", err=True)
        sys.exit(exitcodes.INTERRUPTED)
    except KeyboardInterrupt:
        click.echo("interrupted", err=True)
        sys.exit(exitcodes.INTERRUPTED)
    except TampError as exc:
        if debug_enabled() or "--debug" in (argv or sys.argv):
            raise
        click.echo(exc.render(), err=True)
        sys.exit(exc.exit_code)
    except Exception:
        if "--debug" in (argv if argv is not None else sys.argv) or os.environ.get("TAMP_DEBUG"):
            raise
        import traceback

        last = traceback.extract_tb(sys.exc_info()[2])[-1]
        click.echo(f"internal error: {sys.exc_info()[1]!r} at {os.path.basename(last.filename)}:{last.lineno}\n"
                   "this is a bug in tamp; rerun with --debug for the traceback and report it", err=True)
        sys.exit(exitcodes.CRITICAL_ERROR)
    sys.exit(rv if isinstance(rv, int) else 0)


if __name__ == "__main__":  # pragma: no cover
    main()
