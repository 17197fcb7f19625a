"""h_max (Bonet & Geffner): the costliest goal's relaxed cost, each operator as dear as its
costliest precondition. Admissible; weak, but it is the base of LM-cut."""
from __future__ import annotations

from heapq import heappop, heappush

from . import DEAD_END, Heuristic
from .kernel import compiled_lmcut
from .relaxed import INFINITY, relaxed_task, state_facts


class HMax(Heuristic):
    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type)
        compiled = compiled_lmcut(rt)           # its first exploration is h_max's
        self.evaluate = rt.on_states(compiled.hmax if compiled is not None else lambda relaxed: hmax(rt, relaxed))


def hmax(rt, state: int):
    """h_max of `state` (a relaxed state), or DEAD_END: a Dijkstra over facts in which an operator
    fires when its last precondition leaves the queue, as dear as that one plus its own cost."""
    cost = [INFINITY] * rt.n_facts
    unsatisfied = list(rt.pre_count)
    queue = [(0, f) for f in [*state_facts(state), rt.true_fact]]     # ascending: a heap already
    for _, f in queue:
        cost[f] = 0
    while queue:
        c, f = heappop(queue)
        if cost[f] < c:
            continue
        for op in rt.fact_ops[f]:
            unsatisfied[op] -= 1
            if unsatisfied[op]:
                continue
            # facts leave in cost order, so the last precondition is the dearest
            if op == rt.goal_op:
                return c
            v = c + rt.op_cost[op]
            for e in rt.op_eff[op]:
                if v < cost[e]:
                    cost[e] = v
                    heappush(queue, (v, e))
    return DEAD_END
