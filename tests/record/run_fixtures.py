"""Run files made from the Fast Downward plans in tests/data, until `tamp plan -o` makes them.

A plan file does not say what each step costs, so the steps get the costs the validator
computes: the run then records what a planner would have.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from tampcli.lang import load_task
from tampcli.planfile import read_plan_file
from tampcli.record import write_run
from tampcli.validate import validate_plan

DATA = Path(__file__).resolve().parent.parent / "data"


def task_files(domain: str, problem: str = "p01") -> tuple[Path, Path]:
    folder = DATA / domain
    per_problem = folder / f"domain-{problem}.pddl"
    return (per_problem if per_problem.exists() else folder / "domain.pddl"), folder / f"{problem}.pddl"


def costed_plan(domain: str, problem: str = "p01", kind: str = "sat"):
    domain_path, problem_path = task_files(domain, problem)
    d, p, _ = load_task(domain_path, problem_path)
    plan = read_plan_file(DATA / domain / "plans-fd" / f"{problem}.{kind}.plan").plan
    report = validate_plan(d, p, plan)
    steps = tuple(replace(s, cost=c) for s, c in zip(plan.steps, report.step_costs))
    return replace(plan, steps=steps, planner="fast-downward lazy_greedy([ff()])",
                   statistics={"expanded": 12, "generated": 40})


def make_run(path: Path, domain: str, problem: str = "p01", **options) -> Path:
    domain_path, problem_path = task_files(domain, problem)
    options.setdefault("metadata", {"planner": {"search": "lazy_greedy", "heuristic": "ff"}, "seed": 7,
                                    "timings": {"parse": 0.01, "search": 0.2}})
    return write_run(path, options.pop("plan", None) or costed_plan(domain, problem),
                     {"domain": domain_path, "problem": problem_path}, **options)
