"""h_FF (Hoffmann & Nebel): the cost of a relaxed plan read off the h_add supporters, each action
counted once; its preferred operators are the relaxed plan's actions applicable in the state.

The supporters are chosen by a fixed rule among the cheapest achievers (hadd.explore's, one of two:
Fast Downward's order or `fires_first`), so the value is a function of the state alone.
`relaxed_plan` is the reference of the compiled walk (_exploration.c through kernel.py).
"""
from __future__ import annotations

from . import DEAD_END, Heuristic
from .hadd import explore
from .kernel import compiled_exploration
from .relaxed import relaxed_task


def relaxed_plan(rt, state: int, preferred: list | None = None, fires_first: bool = False):
    """h_FF of `state` (a relaxed state), or DEAD_END. Where `preferred` is a list, the relaxed plan's
    actions whose preconditions hold in the state are appended to it in the order the walk meets them.
    `fires_first`: the supporters by hadd.explore's other rule."""
    result = explore(rt, state, fires_first)
    if result is None:
        return DEAD_END
    supporter = result[1]
    holding = state | 1 << rt.true_fact
    h = 0
    counted = set()                 # actions; axioms all share -1 and cost 0
    stack = list(rt.goal)
    while stack:
        f = stack.pop()
        op = supporter[f]
        if op < 0:                  # holds in the state, or explained already (marked below)
            continue
        supporter[f] = -1
        action = rt.op_action[op]
        if action not in counted:
            counted.add(action)
            h += rt.op_cost[op]
        if preferred is not None and action >= 0 and all(holding >> p & 1 for p in rt.op_pre[op]):
            preferred.append(action)
        stack.extend(rt.op_pre[op])
    return h


class HFF(Heuristic):
    provides_preferred = True

    def __init__(self, task, cost_type="normal", fires_first: bool = False):
        """`fires_first`: the supporters by hadd.explore's other rule (the HTN relaxed composition's)."""
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type)
        compiled = compiled_exploration(rt, fires_first)
        if compiled is not None:
            hff, hff_preferred = compiled.hff, compiled.hff_preferred
        else:
            def hff(relaxed):
                return relaxed_plan(rt, relaxed, fires_first=fires_first)

            def hff_preferred(relaxed, preferred):
                return relaxed_plan(rt, relaxed, preferred, fires_first)
        relaxed_state = rt.relaxed_state
        self.evaluate = rt.on_states(hff)

        def evaluate_preferred(state):
            preferred = self.preferred = []
            return hff_preferred(relaxed_state(state), preferred)

        self.evaluate_preferred = evaluate_preferred
