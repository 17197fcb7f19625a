"""Shared helpers of the grounder's tests."""
from __future__ import annotations

from pathlib import Path

from tampcli.ground import ground
from tampcli.lang import load_task

ROOT = Path(__file__).resolve().parents[2]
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


def reachable(task, limit: int = 100_000) -> tuple[int, bool]:
    """(number of states reachable in the grounded task, whether a goal state is among them)."""
    seen = {task.init}
    frontier = [task.init]
    found = task.is_goal(task.init)
    while frontier and len(seen) < limit:
        state = frontier.pop()
        for action in task.actions:
            if action.applicable(state):
                nxt = task.successor(state, action)
                if nxt not in seen:
                    seen.add(nxt)
                    found = found or task.is_goal(nxt)
                    frontier.append(nxt)
    return len(seen), found
