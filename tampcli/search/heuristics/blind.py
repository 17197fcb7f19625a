"""The blind heuristic: 0 in goal states, the cheapest action cost elsewhere. Admissible; turns A*
into uniform-cost search."""
from __future__ import annotations

from . import Heuristic, adapt_cost


class Blind(Heuristic):
    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        costs = [adapt_cost(a.cost, cost_type) for a in task.actions]
        least = min(costs, default=0)
        goal, goal_neg = task.goal_mask, task.goal_neg_mask

        def evaluate(state):
            if state & goal == goal and not state & goal_neg:
                return 0
            return least

        self.evaluate = evaluate
