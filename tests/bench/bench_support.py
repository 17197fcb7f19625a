"""What the bench tests share: paths, and `tamp` run in this process."""
from __future__ import annotations

from pathlib import Path

import pytest

from tampcli.cli import main

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "examples" / "bench" / "smoke.toml"
DATA = ROOT / "tests" / "data"


def tamp(capsys, *args):
    """(exit code, stdout, stderr) of `tamp ARGS`."""
    with pytest.raises(SystemExit) as exit_info:
        main([str(a) for a in args])
    out = capsys.readouterr()
    return exit_info.value.code, out.out, out.err
