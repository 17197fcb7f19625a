"""The goal-count heuristic: how many goal literals the state does not satisfy. Not admissible."""
from __future__ import annotations

from . import Heuristic


class GoalCount(Heuristic):
    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        goal, goal_neg = task.goal_mask, task.goal_neg_mask
        n_goals = goal.bit_count()

        def evaluate(state):
            return n_goals - (state & goal).bit_count() + (state & goal_neg).bit_count()

        self.evaluate = evaluate
