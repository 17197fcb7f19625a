"""The learned heuristic: h_FF plus a linear correction over cheap features of the state.

    h(s) = max(0, round(r * (h_FF(s) + w . x(s) + b)))      DEAD_END where h_FF says so

The features x(s) are named by the domain's predicates, so a model trained on small problems
applies to the large ones of the same domain: h_FF, the goals left, and per predicate P the
facts of P true in s and the goals of P not yet true. The weights fit, by ridge regression, the
cost left along plans of solved training problems minus h_FF at each of their states
(`method` "regression"), or the order of each plan state's successors (ranking.py, "rank"); r,
the model's `resolution`, keeps a ranking's fractions from rounding into ties. Every
state is still reached by the task's own actions: the heuristic only orders the search, so a plan
found with it is as valid as any, and no state h_FF keeps is pruned (it declares no new dead
ends). It is not admissible; a search with it is no longer optimal.
"""
from __future__ import annotations

import math
from pathlib import Path

from ..search.heuristics import DEAD_END, Heuristic
from ..search.heuristics.hff import HFF
from .model_file import Checker, header, read_model

RIDGE = 1.0                 # the regression's penalty on the weights (not on the intercept)
MAX_FEATURES = 10_000
MAX_RESOLUTION = 1000
METHODS = ("hff", "regression", "rank")


def feature_function(task):
    """(names, features(state, h_ff) -> list[float]) for a grounded task."""
    by_predicate: dict[str, int] = {}
    goals_of: dict[str, int] = {}
    for fact, (predicate, _) in enumerate(task.facts):
        by_predicate[predicate] = by_predicate.get(predicate, 0) | 1 << fact
    for fact in task.goal:
        predicate = task.facts[fact][0]
        goals_of[predicate] = goals_of.get(predicate, 0) | 1 << fact
    goal = task.goal_mask
    n_goals = goal.bit_count()
    predicates = sorted(by_predicate)
    names = ["hff", "goals_left"] + [f"true:{p}" for p in predicates] + [f"goal_left:{p}" for p in sorted(goals_of)]
    masks = [by_predicate[p] for p in predicates]
    goal_masks = [goals_of[p] for p in sorted(goals_of)]

    def features(state: int, h: float) -> list[float]:
        return ([float(h), float(n_goals - (state & goal).bit_count())]
                + [float((state & m).bit_count()) for m in masks]
                + [float((m & ~state).bit_count()) for m in goal_masks])

    return names, features


def plan_states(task, plan: list[int]) -> list[tuple[int, int]]:
    """(state, cost left to the goal along the plan) for every state the plan passes, the goal state included."""
    states = [task.init]
    for a in plan:
        states.append(task.successor(states[-1], task.actions[a]))
    costs = [task.actions[a].cost if task.uses_costs else 1 for a in plan]
    left = [sum(costs[i:]) for i in range(len(plan) + 1)]
    return list(zip(states, left))


def examples(task, plan: list[int]) -> tuple[list[str], list[list[float]], list[float]]:
    """(feature names, feature rows, targets: cost left minus h_FF) of one solved task's plan states."""
    names, features = feature_function(task)
    hff = HFF(task)
    rows, targets = [], []
    for state, left in plan_states(task, plan):
        h = hff.evaluate(state)
        if h == DEAD_END:
            continue
        rows.append(features(state, h))
        targets.append(left - h)
    return names, rows, targets


def fit(examples_by_problem: list[tuple[list[str], list[list[float]], list[float]]], seed: int = 0,
        trained_on: dict | None = None, domain: str = "") -> dict:
    """The heuristic model of the problems' examples: ridge regression over the union of their features
    (a feature a problem lacks is 0 there)."""
    import numpy as np

    names = sorted({n for problem_names, _, _ in examples_by_problem for n in problem_names})
    column = {n: i for i, n in enumerate(names)}
    rows, targets = [], []
    for problem_names, problem_rows, problem_targets in examples_by_problem:
        for row, target in zip(problem_rows, problem_targets):
            full = [0.0] * len(names)
            for n, v in zip(problem_names, row):
                full[column[n]] = v
            rows.append(full)
            targets.append(target)
    if not rows:
        return model_of("regression", [], [], 0.0, seed, trained_on, domain)
    x, y = np.array(rows), np.array(targets)
    mean, scale = x.mean(axis=0), x.std(axis=0)
    scale[scale == 0] = 1.0
    z = (x - mean) / scale
    y_mean = y.mean()
    weights = np.linalg.solve(z.T @ z + RIDGE * np.eye(len(names)), z.T @ (y - y_mean))
    # back to the raw features: w . (x - mean) / scale + y_mean = (w / scale) . x + b
    raw = weights / scale
    intercept = float(y_mean - raw @ mean)
    model = model_of("regression", names, [float(w) for w in raw], intercept, seed, trained_on, domain)
    model.update(examples=len(rows), residual_before=round(float(np.abs(y).mean()), 4),
                 residual_after=round(float(np.abs(y - (x @ raw + intercept)).mean()), 4))
    return model


def model_of(method: str, names, weights, intercept: float, seed: int, trained_on: dict | None, domain: str,
             resolution: float = 1.0) -> dict:
    """A heuristic model file's fields; method "hff" is h_FF itself (no weights)."""
    model = header("heuristic", seed, trained_on or {})
    model.update(domain=domain, method=method, features=list(names), weights=[round(w, 8) for w in weights],
                 intercept=round(intercept, 8), resolution=resolution)
    return model


def load(path: str | Path) -> dict:
    """A heuristic model file, every field checked."""
    model = read_model(path, "heuristic")
    check = Checker(str(path))
    names = check.strings(check.field(model, "features", ""), "features")
    if len(names) > MAX_FEATURES:
        check.fail("features", f"{len(names)} features; at most {MAX_FEATURES}")
    check.vector(check.field(model, "weights", ""), len(names), "weights")
    check.number(check.field(model, "intercept", ""), "intercept")
    if "method" in model and check.string(model["method"], "method") not in METHODS:
        check.fail("method", f"{model['method']!r}; expected one of {', '.join(METHODS)}")
    if "resolution" in model:          # version-1 files written before rankings have none: 1
        if check.positive(model["resolution"], "resolution") > MAX_RESOLUTION:
            check.fail("resolution", f"{model['resolution']}; at most {MAX_RESOLUTION}")
    return model


class LearnedHeuristic(Heuristic):
    """`-H 'learned(model=h.json)'`: h_FF corrected by the model; h_FF's preferred operators."""
    provides_preferred = True

    def __init__(self, task, cost_type: str = "normal", model: str | None = None):
        super().__init__(task, cost_type)
        if model is None:
            from ..lang.errors import UsageError

            raise UsageError("heuristic 'learned' needs its model file: -H 'learned(model=h.json)' "
                             "(tamp learn --heuristic DOMAIN_DIR -o h.json makes one)")
        learned = load(model)
        names, features = feature_function(task)
        weight_of = dict(zip(learned["features"], learned["weights"]))
        weights = [weight_of.get(n, 0.0) for n in names]       # a predicate the model never saw counts 0
        intercept = learned["intercept"]
        resolution = learned.get("resolution", 1.0)
        hff = HFF(task, cost_type)

        def corrected(state, h):
            if h == DEAD_END:
                return h
            value = h + intercept + math.fsum(w * v for w, v in zip(weights, features(state, h)) if w)
            return max(0, round(resolution * value))

        def evaluate(state):
            return corrected(state, hff.evaluate(state))

        def evaluate_preferred(state):
            h = hff.evaluate_preferred(state)
            self.preferred = hff.preferred
            return corrected(state, h)

        self.evaluate = evaluate
        self.evaluate_preferred = evaluate_preferred
