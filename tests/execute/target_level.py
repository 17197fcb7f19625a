"""The issue's target level (1 cm and 0.05 rad pose noise, slip 0.1) for fixed-seed trials of an
example, shared by the guard's and the grasp check's tests."""
from __future__ import annotations

from pathlib import Path

from tampcli.execute.executor import ExecuteOptions, Executor, Trial
from tampcli.execute.noise import NoiseModel

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PLANNER = {"time_limit": 60}
TARGET = NoiseModel(pose_sigma=0.01, angle_sigma=0.05, slip=0.1)


def example_task(name: str):
    from tampcli.streams import load_task

    return load_task(EXAMPLES / name / "domain.pddl", EXAMPLES / name / "problem.pddl")


def target_trial(task, seed: int, strategy: str = "replan-on-divergence") -> Trial:
    return Executor(task, ExecuteOptions(strategy, noise=TARGET, planner=PLANNER)).trial(seed)
