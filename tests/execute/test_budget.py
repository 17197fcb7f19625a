"""The planner's time limit counts this process's CPU time (budget.py), not the wall clock."""
from __future__ import annotations

import signal
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from tampcli.execute.budget import cpu_limit
from tampcli.search.limits import OutOfTime

KITCHEN = Path(__file__).resolve().parents[2] / "examples" / "kitchen"


def test_waiting_on_a_busy_machine_spends_none_of_the_limit():
    with cpu_limit(0.05) as enforced:
        time.sleep(0.3)         # the wall clock runs; this process's CPU clock barely does
    assert enforced


def test_computing_past_the_limit_is_stopped():
    started = time.process_time()
    with pytest.raises(OutOfTime):
        with cpu_limit(0.05):
            while time.process_time() - started < 5.0:
                pass
    assert time.process_time() - started < 1.0
    assert signal.getitimer(signal.ITIMER_PROF)[0] == 0.0     # disarmed on the way out


def test_the_executor_hands_the_planner_a_cpu_limit_instead_of_a_wall_clock_one(monkeypatch):
    pytest.importorskip("pybullet", reason="executing a robot plan needs pybullet: pip install 'tamp[robot]'")
    import tampcli.streams
    from tampcli.execute.executor import ExecuteOptions, Executor
    from tampcli.streams import load_task

    seen = []

    def solve_task(task, **options):
        seen.append((options.get("time_limit"), signal.getitimer(signal.ITIMER_PROF)[0]))
        return SimpleNamespace(plan=None, status="unsolvable")
    monkeypatch.setattr(tampcli.streams, "solve_task", solve_task)
    task = load_task(KITCHEN / "domain.pddl", KITCHEN / "problem.pddl")
    trial = Executor(task, ExecuteOptions("open-loop", planner={"time_limit": 7.0})).trial(0)
    assert "no first plan" in trial.outcome
    (wall, armed), = seen
    assert wall is None and 6.0 < armed < 7.1       # the timer rounds to its tick
