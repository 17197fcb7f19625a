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
        if compiled is not None:
            hmax, relaxed = compiled.hmax, rt.relaxed_state
            self.evaluate = hmax if not rt.neg_mask else lambda state: hmax(relaxed(state))
            return
        n = rt.n_facts
        true_fact = rt.true_fact
        goal_op = rt.goal_op
        fact_ops = rt.fact_ops
        op_eff = rt.op_eff
        op_cost = rt.op_cost
        infinite_costs = [INFINITY] * n
        counts = list(rt.pre_count)
        negative, offset = rt.neg_mask, rt.n_task_facts

        def evaluate(state):
            cost = infinite_costs[:]
            unsatisfied = counts[:]
            heap = state_facts(state | (negative & ~state) << offset if negative else state)
            heap.append(true_fact)
            for f in heap:
                cost[f] = 0
            while heap:
                key = heappop(heap)
                c = key // n
                f = key - c * n
                if cost[f] < c:
                    continue
                for op in fact_ops[f]:
                    u = unsatisfied[op] - 1
                    unsatisfied[op] = u
                    if not u:
                        # facts leave the heap in cost order, so the last precondition is the dearest
                        if op == goal_op:
                            return c
                        v = c + op_cost[op]
                        for e in op_eff[op]:
                            if v < cost[e]:
                                cost[e] = v
                                heappush(heap, v * n + e)
            return DEAD_END

        self.evaluate = evaluate
