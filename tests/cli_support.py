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
