"""A short run of benchmarks/fuzz_runs.py: mutated run files never make validate or replay
crash (exit 30), hang or let an exception escape. The benchmark runs 1,000 and more."""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import fuzz_runs  # noqa: E402


def test_mutated_runs_end_with_documented_exit_codes():
    result = fuzz_runs.fuzz(150, seed=11, kinds={"classical", "htn", "streams"}, quiet=True)
    assert result["failures"] == []
    commands = sum(result["codes"].values())
    assert commands == 300
    # the mutants reach every verdict: valid, invalid and unreadable
    codes = {code for (_, code) in result["codes"]}
    assert {0, 1, 31} <= codes
