"""`tamp bench SUITE.toml` on the local cores: one row per run, and a repeated call that resumes."""
from __future__ import annotations

import json
import shutil

import pytest

from tampcli import exitcodes
from tampcli.bench.results import FIELDS, key, read_results

from bench_support import SMOKE
from cli_support import tamp


def test_the_smoke_suite_gives_a_valid_row_per_problem_configuration_and_seed(smoke_local):
    _, rows = smoke_local
    assert [(r["problem"], r["config"], r["seed"]) for r in rows] == [
        (p, c, 0) for p in ("blocks/p01.pddl", "blocks/p02.pddl", "gripper/p01.pddl")
        for c in ("astar-lmcut", "lama-first")]
    for row in rows:
        assert list(row) == list(FIELDS)
        assert row["status"] == "solved" and row["exit_code"] == 0 and row["valid"] is True
        assert row["plan_length"] >= 1 and row["plan_cost"] == row["plan_length"]      # unit costs
        assert row["expansions"] >= 1 and row["wall_time"] > 0 and row["peak_memory_mb"] > 0
    optimal = {r["problem"]: r["plan_cost"] for r in rows if r["config"] == "astar-lmcut"}
    assert optimal == {"blocks/p01.pddl": 6, "blocks/p02.pddl": 10, "gripper/p01.pddl": 11}


def test_a_repeated_call_runs_only_what_is_missing(smoke_local, tmp_path, capsys):
    path = tmp_path / "results.jsonl"
    shutil.copy(smoke_local[0], path)
    code, out, _ = tamp(capsys, "bench", SMOKE, "-o", path)
    assert code == exitcodes.SUCCESS and "6 in" in out and "0 to do" in out
    assert read_results(str(path)) == smoke_local[1]

    lines = path.read_text().splitlines()
    gone = json.loads(lines[2])
    path.write_text("\n".join(lines[:2] + lines[3:]) + "\n" + lines[3][:25])     # and a last line cut short
    code, out, _ = tamp(capsys, "bench", SMOKE, "-o", path)
    assert code == exitcodes.SUCCESS and "1 to do" in out
    rows = {key(r): r for r in read_results(str(path))}
    before = {key(r): r for r in smoke_local[1]}
    assert rows.keys() == before.keys()                 # the missing run is back, the cut line is gone
    del rows[key(gone)], before[key(gone)]
    assert rows == before                               # and nothing else ran again: times unchanged


@pytest.mark.parametrize("old, new, words", [
    ('"astar(lmcut())"', '"astar(hmax())"', ["astar-lmcut", "astar(hmax())", "-o"]),   # a configuration
    ("time_limit = 60", "time_limit = 30", ["time_limit 60.0", "30.0", "-o"]),        # the limits
])
def test_a_changed_suite_is_refused_on_resume(smoke_local, tmp_path, capsys, old, new, words):
    suite = tmp_path / "smoke.toml"
    suite.write_text(SMOKE.read_text().replace(old, new).replace("../../tests", str(SMOKE.parents[2] / "tests")))
    path = tmp_path / "results.jsonl"
    shutil.copy(smoke_local[0], path)
    code, _, err = tamp(capsys, "bench", suite, "-o", path)
    assert code == exitcodes.USAGE_ERROR
    assert all(w in err for w in words), err


def test_dry_run_lists_the_runs_and_runs_none(tmp_path, capsys):
    path = tmp_path / "results.jsonl"
    code, out, _ = tamp(capsys, "bench", SMOKE, "-o", path, "--dry-run")
    assert code == exitcodes.SUCCESS and "6 to do" in out and "gripper/p01.pddl  lama-first  seed 0" in out
    assert not path.exists()


def test_a_bad_suite_is_an_input_error_on_one_screen(tmp_path, capsys):
    suite = tmp_path / "bad.toml"
    suite.write_text('problems = ["*.pddl"]\n[configs]\nx = "gbfs"\n')
    code, _, err = tamp(capsys, "bench", suite, "-o", tmp_path / "r.jsonl")
    assert code == exitcodes.INPUT_ERROR
    assert "'*.pddl' matches no problem file" in err and len(err.splitlines()) <= 3


@pytest.mark.parametrize("engines", [["--dask", "tcp://127.0.0.1:1", "--cluster", "local"],
                                     ["--cluster", "local", "--ray", "local"],
                                     ["--dask", "tcp://127.0.0.1:1", "--ray", "127.0.0.1:1"]])
def test_two_engines_at_once_are_refused(tmp_path, capsys, engines):
    code, _, err = tamp(capsys, "bench", SMOKE, "-o", tmp_path / "r.jsonl", *engines)
    assert code == exitcodes.USAGE_ERROR and f"not {engines[0]} and {engines[2]} together" in err

