"""Validating a sequential plan against the lifted domain and problem, as VAL does.

Each step must name an action of the domain with objects of the right types, and its
precondition must hold in the state before it; the goal must hold after the last step;
the cost the plan claims must be its cost. The first step that fails ends the check.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ..lang.model import Domain, Loc, Problem
from ..plan import Plan
from .explain import explain, value_text
from .formulas import UndefinedValue
from .report import Failure, ValidationReport, number_text
from .simulate import Change, Simulator, State, StepError


@dataclass(frozen=True)
class Execution:
    """A plan run step by step: the states it passes through, what each step changed, the verdict."""
    simulator: Simulator
    states: tuple[State, ...]       # the initial state, then the state after each applied step
    changes: tuple[Change, ...]     # one per applied step
    report: ValidationReport


def _same(a, b) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)


def _plural(n: int, one: str, many: str) -> str:
    return f"{n} {one if n == 1 else many}"


def execute(domain: Domain, problem: Problem, plan: Plan, *, claimed_cost=None, check_step_costs: bool = False,
            name: str = "plan", step_locs: Sequence[Loc | None] = ()) -> Execution:
    """Run `plan` and judge it.

    `claimed_cost`: the total the plan says it costs (a `; cost = N` line, a run file's cost),
    None to leave cost unchecked. `check_step_costs`: also compare each step's own recorded
    cost (run files record them; plan files do not). `step_locs`: where each step stands in
    its file, for the messages.
    """
    sim = Simulator(domain, problem)
    states: list[State] = [sim.initial()]
    changes: list[Change] = []
    failures: list[Failure] = []
    for i, step in enumerate(plan.steps, 1):
        label = step.label.lower()
        loc = step_locs[i - 1] if i - 1 < len(step_locs) else None
        failure = _apply_step(sim, states, changes, plan, i, label, loc)
        if failure is not None:
            failures.append(failure)
            break
    complete = not failures
    if complete:
        failures += _goal_failures(sim, states, plan)
    cost = sum(c.cost for c in changes) if changes else 0
    if complete:
        failures += _cost_failures(plan, changes, claimed_cost, cost, check_step_costs, step_locs)
    report = ValidationReport(
        name=name, valid=not failures, steps=len(plan.steps), steps_checked=len(changes),
        cost=cost, claimed_cost=claimed_cost, unit_cost=sim.unit_cost,
        failures=tuple(failures), step_costs=tuple(c.cost for c in changes))
    return Execution(sim, tuple(states), tuple(changes), report)


def validate_plan(domain: Domain, problem: Problem, plan: Plan, **options) -> ValidationReport:
    """The verdict on `plan`; see `execute` for the options."""
    return execute(domain, problem, plan, **options).report


def _apply_step(sim: Simulator, states: list[State], changes: list[Change], plan: Plan,
                i: int, label: str, loc) -> Failure | None:
    state = states[-1]
    try:
        action, b = sim.bind(plan.steps[i - 1])
    except StepError as exc:
        return Failure(exc.kind, f"step {i} {label}: {exc.message}", i, label, loc, hint=exc.hint)
    try:
        applicable = sim.holds(action.precondition, state, b)
    except UndefinedValue as exc:
        return Failure("undefined-value", f"step {i} {label}: its precondition reads {value_text(exc.key)}, "
                                          "which has no value here", i, label, loc,
                       hint="give it a value in the problem's :init, or in an earlier step")
    if not applicable:
        conditions = explain(sim, action.precondition, b, states, plan.steps, f"before step {i}")
        n = len(conditions)
        message = f"step {i} {label} cannot be applied: {_plural(n, 'precondition is', 'preconditions are')} false"
        return Failure("precondition", message, i, label, loc, conditions)
    try:
        after, change = sim.apply(action, b, state)
    except UndefinedValue as exc:
        return Failure("undefined-value", f"step {i} {label}: its effect reads {value_text(exc.key)}, "
                                          "which has no value here", i, label, loc,
                       hint="the problem's :init gives no value for it; is the step's argument the intended one?")
    except ZeroDivisionError as exc:
        return Failure("undefined-value", f"step {i} {label}: {exc}", i, label, loc)
    states.append(after)
    changes.append(change)
    return None


def _goal_failures(sim: Simulator, states: list[State], plan: Plan) -> list[Failure]:
    goal = sim.problem.goal
    try:
        reached = sim.holds(goal, states[-1], {})
    except UndefinedValue as exc:
        return [Failure("goal", f"the goal reads {value_text(exc.key)}, which has no value at the end")]
    if reached:
        return []
    conditions = explain(sim, goal, {}, states, plan.steps, "before the end")
    n = len(conditions)
    after = "after the last step" if plan.steps else "in the initial state (the plan is empty)"
    return [Failure("goal", f"the goal is not reached {after}: {_plural(n, 'goal literal is', 'goal literals are')} "
                            "false", conditions=conditions)]


def _cost_failures(plan: Plan, changes: list[Change], claimed, cost, check_steps: bool, step_locs) -> list[Failure]:
    out = []
    if check_steps:
        for i, (step, change) in enumerate(zip(plan.steps, changes), 1):
            if not _same(step.cost, change.cost):
                loc = step_locs[i - 1] if i - 1 < len(step_locs) else None
                out.append(Failure(
                    "cost", f"step {i} {step.label.lower()} is recorded with cost {number_text(step.cost)}, "
                            f"but it costs {number_text(change.cost)}", i, step.label.lower(), loc))
                break
    if claimed is not None and not _same(claimed, cost):
        out.append(Failure("cost", f"the plan claims cost {number_text(claimed)}, but its steps cost "
                                   f"{number_text(cost)} in total",
                           hint="the cost is the sum of the (increase (total-cost) ...) effects when the problem has "
                                "a metric, else the number of steps"))
    return out
