"""h_FF (Hoffmann & Nebel): the cost of a relaxed plan read off the h_add supporters, each action
counted once; its preferred operators are the relaxed plan's actions applicable in the state."""
from __future__ import annotations

from . import DEAD_END, Heuristic
from .hadd import additive_exploration
from .relaxed import relaxed_task


class HFF(Heuristic):
    provides_preferred = True

    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type)
        explore = additive_exploration(rt)
        goal = rt.goal
        op_pre = rt.op_pre
        op_cost = rt.op_cost
        op_action = rt.op_action
        relaxed_state = rt.relaxed_state
        op_pre_mask = []
        for pre in op_pre:
            m = 0
            for f in pre:
                if f != rt.true_fact:
                    m |= 1 << f
            op_pre_mask.append(m)

        def relaxed_plan(state, preferred):
            result = explore(state)
            if result is None:
                return DEAD_END
            supporter = result[1]
            here = relaxed_state(state) if preferred is not None else 0
            h = 0
            in_plan = set()
            stack = list(goal)
            pop = stack.pop
            extend = stack.extend
            while stack:
                f = pop()
                op = supporter[f]
                if op < 0:          # holds in the state, or already explained (marked below)
                    continue
                supporter[f] = -1
                a = op_action[op]
                if a >= 0 and a not in in_plan:
                    in_plan.add(a)
                    h += op_cost[op]
                if preferred is not None and a >= 0:
                    m = op_pre_mask[op]
                    if here & m == m:
                        preferred.append(a)
                extend(op_pre[op])
            return h

        def evaluate(state):
            return relaxed_plan(state, None)

        def evaluate_preferred(state):
            preferred = self.preferred = []
            return relaxed_plan(state, preferred)

        self.evaluate = evaluate
        self.evaluate_preferred = evaluate_preferred
