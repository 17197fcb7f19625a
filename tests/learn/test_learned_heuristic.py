"""The learned heuristic: h_FF plus a fitted correction; it only orders the search, so every plan
found with it is valid, whatever its weights."""
from __future__ import annotations

import pytest

import json
import random
from pathlib import Path

pytest.importorskip("numpy", reason="fitting models needs numpy: pip install 'tamp[learn]'")

from tampcli.ground import ground
from tampcli.lang import load_task
from tampcli.learn import heuristic
from tampcli.learn.model_file import header, model_text
from tampcli.learn.training import train_heuristic
from tampcli.search import solve
from tampcli.search.heuristics.hff import HFF
from tampcli.plan import Plan, PlanStep
from tampcli.validate import validate_plan

DATA = Path(__file__).resolve().parents[1] / "data"


def grounded(domain: str, problem: str):
    d, p, _ = load_task(str(DATA / domain / "domain.pddl"), str(DATA / domain / problem))
    return d, p, ground(d, p)


def valid(domain, problem, task, plan) -> bool:
    steps = tuple(PlanStep(task.actions[a].name, task.actions[a].args) for a in plan)
    return validate_plan(domain, problem, Plan(steps, unit_cost=False)).valid


def write_model(tmp_path, weights: dict, intercept: float = 0.0) -> Path:
    model = header("heuristic", 0, {})
    model.update(features=sorted(weights), weights=[weights[n] for n in sorted(weights)], intercept=intercept)
    path = tmp_path / "h.json"
    path.write_text(model_text(model))
    return path


def test_the_correction_is_added_to_h_ff(tmp_path):
    _, _, task = grounded("gripper", "p01.pddl")
    path = write_model(tmp_path, {"hff": 1.0, "goals_left": 2.0, "a-predicate-gripper-lacks": 100.0}, 3.0)
    learned = heuristic.LearnedHeuristic(task, model=str(path))
    hff = HFF(task).evaluate(task.init)
    goals_left = len(task.goal)
    assert learned.evaluate(task.init) == 2 * hff + 2 * goals_left + 3


def test_plans_found_with_any_weights_are_valid(tmp_path):
    rng = random.Random(4)
    for domain in ("gripper", "blocks"):
        d, p, task = grounded(domain, "p02.pddl")
        names, _ = heuristic.feature_function(task)
        for trial in range(3):
            path = write_model(tmp_path, {n: rng.uniform(-20, 20) for n in names}, rng.uniform(-50, 50))
            result = solve(task, "gbfs", (f"learned(model={path})",), time_limit=60)
            assert result.plan is not None, (domain, trial)
            assert valid(d, p, task, result.plan), (domain, trial)


def test_training_fits_the_cost_left_better_than_h_ff_and_is_deterministic():
    first = train_heuristic(str(DATA / "gripper"), [DATA / "gripper" / "p01.pddl"], seed=0, time_limit=30,
                            method="regression")
    again = train_heuristic(str(DATA / "gripper"), [DATA / "gripper" / "p01.pddl"], seed=0, time_limit=30,
                            method="regression")
    assert model_text(first) == model_text(again)
    assert first["residual_after"] < first["residual_before"]
    assert first["trained_on"]["problems"] == ["p01.pddl"]
    assert json.loads(model_text(first))["kind"] == "heuristic"


def test_a_trained_model_solves_a_larger_problem_of_its_domain(tmp_path):
    model = train_heuristic(str(DATA / "gripper"), [DATA / "gripper" / "p01.pddl"], seed=0, time_limit=30)
    path = tmp_path / "h.json"
    path.write_text(model_text(model))
    d, p, task = grounded("gripper", "p02.pddl")
    result = solve(task, "gbfs", (f"learned(model={path})",), time_limit=60, preferred=True)
    assert result.plan is not None
    assert valid(d, p, task, result.plan)
