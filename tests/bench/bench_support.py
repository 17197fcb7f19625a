"""What the bench tests share: paths, and what a sweep on a cluster must give."""
from __future__ import annotations

import json
from pathlib import Path

from cli_support import tamp

from tampcli import exitcodes
from tampcli.bench.results import read_results, without_measurements

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "examples" / "bench" / "smoke.toml"
DATA = ROOT / "tests" / "data"


def gives_the_local_rows(capsys, path, local_rows, *engine) -> None:
    """`tamp bench SMOKE -o PATH ENGINE...` ends well and its rows are the local run's, but for the
    measurements (times, memory)."""
    code, out, err = tamp(capsys, "bench", SMOKE, "-o", path, *engine)
    assert code == exitcodes.SUCCESS, out + err
    rows = read_results(str(path))
    assert [without_measurements(r) for r in rows] == [without_measurements(r) for r in local_rows]
    assert all(r["status"] == "solved" and r["valid"] for r in rows)


def lost_runs_give_no_rows(capsys, monkeypatch, engine_module, path, *engine) -> None:
    """Runs that fail on the cluster's workers give no rows and a usage error that says to retry."""
    monkeypatch.setattr(engine_module, "run_one", json.dumps)     # fails on the worker: a Run is no JSON
    code, _, err = tamp(capsys, "bench", SMOKE, "-o", path, *engine)
    assert code == exitcodes.USAGE_ERROR and "6 runs lost on the cluster" in err and "again" in err
    assert read_results(str(path)) == []
