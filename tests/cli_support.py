"""Running the command line in the test's own process (tests/conftest.py puts this folder on sys.path)."""
from __future__ import annotations

from pathlib import Path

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


def planned_example(tmp_path_factory, name: str, *options):
    """The run file of `tamp plan` of examples/NAME (its domain.pddl and problem.pddl), written in a
    fresh folder, the command asserted to succeed; `options` go to `tamp plan` (a seed, a time limit)."""
    from tampcli import exitcodes

    folder = Path(__file__).resolve().parents[1] / "examples" / name
    run = tmp_path_factory.mktemp(name) / "run.mcap"
    code, out = invoke_tamp("plan", folder / "domain.pddl", folder / "problem.pddl", "-q", "-o", run, *options)
    assert code == exitcodes.SUCCESS, out
    return run


def outputs_under_hash_seeds(*args, seeds=("1", "2", "3", "4")) -> set[str]:
    """The distinct stdouts of `python ARGS` run once under each PYTHONHASHSEED (one when the result
    does not depend on the seed): `args` is a script (`-c`, text) or `-m tampcli ...`."""
    import os
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[1]
    return {subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, check=True,
                           env={**os.environ, "PYTHONHASHSEED": seed, "PYTHONPATH": str(root)}).stdout
            for seed in seeds}
