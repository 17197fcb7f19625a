"""Heuristics: estimates of the cost from a state to the goal, each a named plugin (tampcli.search.registry).

The protocol a heuristic follows, so that a search can use any of them without knowing which:

    h = SomeHeuristic(task, cost_type="normal")   # built once per task: precomputes integer arrays
    h.evaluate(state) -> int or DEAD_END          # the hot call; state is a Task bitset
    h.evaluate_preferred(state)                   # the same value, and fills h.preferred with the ids
                                                  # (indices into task.actions) of helpful actions;
                                                  # a search intersects them with the applicable ones
    h.evaluate_successor(parent, action_id, state) # where h.incremental: the same contract as
                                                  # evaluate; a search that has just expanded `parent`
                                                  # calls it for each successor, so the heuristic may
                                                  # reuse what it knows of the parent (LM-cut does)
    h.path_dependent                              # True: the value depends on the path, so the search
                                                  # calls h.notify_initial(state) once and
                                                  # h.notify_transition(parent, action_id, state) for
                                                  # every transition it follows, before evaluating

`cost_type` adapts action costs as Fast Downward does: "normal" (the task's costs), "one" (every
action costs 1: greedy searches care about distance, not cost) or "plusone" (cost + 1, so zero-cost
actions are not free). Axioms cost 0 whatever the cost type.

A heuristic returns DEAD_END only where the goal is unreachable even in its relaxation, so a search
that prunes DEAD_END states stays complete and can prove a task unsolvable.
"""
from __future__ import annotations

DEAD_END = float("inf")

COST_TYPES = ("normal", "one", "plusone")


def adapt_cost(cost: int, cost_type: str) -> int:
    if cost_type == "normal":
        return cost
    if cost_type == "one":
        return 1
    if cost_type == "plusone":
        return cost + 1
    raise ValueError(f"unknown cost type {cost_type!r}; expected one of {', '.join(COST_TYPES)}")


class Heuristic:
    """Defaults for the optional parts of the protocol; subclasses set `evaluate` (often a closure)."""
    provides_preferred = False
    path_dependent = False
    incremental = False          # evaluate_successor does better than evaluate

    def __init__(self, task, cost_type: str = "normal"):
        self.task = task
        self.cost_type = cost_type
        self.preferred: list[int] = []

    def evaluate(self, state: int):  # pragma: no cover - every heuristic overrides it
        raise NotImplementedError

    def evaluate_preferred(self, state: int):
        return self.evaluate(state)

    def evaluate_successor(self, parent: int, action_id: int, state: int):
        return self.evaluate(state)

    def notify_initial(self, state: int) -> None:
        pass

    def notify_transition(self, parent: int, action_id: int, state: int) -> None:
        pass
