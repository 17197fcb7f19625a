"""The smoke suite run once on the local cores, for the tests that compare with it or resume it."""
from __future__ import annotations

import pytest
from bench_support import SMOKE

from tampcli.bench.results import read_results
from tampcli.cli import main


@pytest.fixture(scope="session")
def smoke_local(tmp_path_factory):
    """The results file of the smoke suite run here, 2 at a time, and its rows."""
    path = tmp_path_factory.mktemp("smoke") / "local.jsonl"
    with pytest.raises(SystemExit) as exit_info:
        main(["bench", str(SMOKE), "-o", str(path), "-j", "2"])
    assert exit_info.value.code == 0
    return path, read_results(str(path))
