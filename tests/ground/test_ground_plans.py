"""Fast Downward's plans for IPC first problems replay on the grounded task, at FD's cost.

Each plan step is matched by name and arguments (a disjunctive precondition can give
several ground variants of one action: exactly the applicable ones must agree), applied,
and at the end the goal must hold and the summed cost must equal the plan's `; cost = N`.
"""
from __future__ import annotations

import re

import pytest

from ground_helpers import DATA, load_data
from tampcli.ground import ground

PLANS = sorted((DATA / "ipc").glob("*/*.plan"))


def read_plan(path):
    steps, cost = [], None
    for line in path.read_text().splitlines():
        line = line.strip().lower()
        if line.startswith(";"):
            found = re.search(r"cost = (\d+)", line)
            if found:
                cost = int(found.group(1))
        elif line:
            name, *args = line.strip("()").split()
            steps.append((name, tuple(args)))
    return steps, cost


@pytest.mark.parametrize("plan", PLANS, ids=[f"{p.parent.name}-{p.name}" for p in PLANS])
def test_fd_plan_replays(plan):
    domain, problem = load_data(f"ipc/{plan.parent.name}", plan.name.split(".")[0] + ".pddl")
    task = ground(domain, problem)
    by_label = {}
    for action in task.actions:
        by_label.setdefault((action.name, action.args), []).append(action)
    steps, expected_cost = read_plan(plan)
    assert steps
    state, cost = task.init, 0
    for label in steps:
        applicable = [a for a in by_label.get(label, ()) if a.applicable(state)]
        assert applicable, f"{label} is not applicable"
        successors = {task.successor(state, a) for a in applicable}
        assert len(successors) == 1
        assert len({a.cost for a in applicable}) == 1
        state, cost = successors.pop(), cost + applicable[0].cost
    assert task.is_goal(state)
    assert cost == expected_cost
    assert task.uses_costs == ("general cost" in plan.read_text())


def test_plans_cover_the_features():
    names = {p.parent.name for p in PLANS}
    assert {"psr-middle", "miconic-fulladl", "elevators", "parcprinter", "schedule", "briefcaseworld"} <= names
