"""Shared helpers of the grounder's tests."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "search"))

import planning_tasks  # noqa: E402
from tampcli.ground import ground  # noqa: E402
from tampcli.lang import load_task  # noqa: E402

DATA = ROOT / "tests" / "data" / "ground"


def load_text(tmp_path: Path, domain: str, problem: str):
    """Write a domain and a problem given as text, then parse and check them."""
    d, p = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    d.write_text(domain)
    p.write_text(problem)
    domain_model, problem_model, _ = load_task(d, p)
    return domain_model, problem_model


def ground_text(tmp_path: Path, domain: str, problem: str):
    return ground(*load_text(tmp_path, domain, problem), keep_irrelevant=True)


def load_data(name: str, problem: str = "p01.pddl"):
    folder = DATA / name
    domain_model, problem_model, _ = load_task(folder / "domain.pddl", folder / problem)
    return domain_model, problem_model


def reachable(task) -> tuple[int, bool]:
    """(number of states reachable in the grounded task, whether a goal state is among them)."""
    states = planning_tasks.reachable_states(task)
    return len(states), any(task.is_goal(s) for s in states)
