"""Running the command line in the test's own process (tests/conftest.py puts this folder on sys.path)."""
from __future__ import annotations

import pytest

from tampcli.cli import main


def tamp(capsys, *args):
    """(exit code, stdout, stderr) of `tamp ARGS`: only its own output (what the test printed before is
    dropped), exit codes and one-line errors as the command line gives them (cli.main)."""
    capsys.readouterr()
    with pytest.raises(SystemExit) as exit_info:
        main([str(a) for a in args])
    out = capsys.readouterr()
    return exit_info.value.code, out.out, out.err


def invoke_tamp(*args) -> tuple[int, str]:
    """(exit code, stdout and stderr as one text) of `tamp ARGS` through click's CliRunner: without
    cli.main around the command, an exception is raised rather than turned into an exit code."""
    from click.testing import CliRunner

    from tampcli.cli import cli

    result = CliRunner().invoke(cli, [str(a) for a in args], catch_exceptions=False, standalone_mode=False)
    return result.return_value, result.output


def plan_run(folder, run, *options) -> None:
    """`tamp plan` of the example in `folder` (its domain.pddl and problem.pddl) to the run file
    `run`, asserted to succeed; `options` go to `tamp plan` (a seed, a time limit)."""
    from tampcli import exitcodes

    code, out = invoke_tamp("plan", folder / "domain.pddl", folder / "problem.pddl", "-q", "-o", run, *options)
    assert code == exitcodes.SUCCESS, out
