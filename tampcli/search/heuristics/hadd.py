"""h_add (Bonet & Geffner): the sum of the goals' relaxed costs, each fact as dear as the cheapest
operator that reaches it, an operator as dear as its cost plus the costs of all its preconditions.
Not admissible, informative, cheap.

`explore` is the exploration h_add and h_FF share, and the reference of the compiled one
(_exploration.c through kernel.py), which must give the same costs and supporters.
"""
from __future__ import annotations

from heapq import heappop, heappush
from itertools import count

from . import DEAD_END, Heuristic
from .kernel import compiled_exploration
from .relaxed import INFINITY, relaxed_task, state_facts


def explore(rt, state: int, fires_first: bool = False):
    """(cost, supporter) of the facts reached from `state` (a relaxed state: rt.relaxed_state), or
    None when a goal is unreachable.

    A generalised Dijkstra: facts leave a queue cheapest first, and each counts down the operators
    it is a precondition of; an operator whose last precondition leaves fires, reaching its effects
    at its cost plus all its preconditions' costs. The exploration stops when the last goal leaves,
    so cost[f] is exact for every fact no dearer than the dearest goal.

    supporter[f] is the operator that first reaches f at cost[f] (-1 for the facts of the state); a
    later one at the same cost does not replace it, so the supporters never form a cycle, free
    operators (axioms, actions of cost 0) included. Facts of one cost leave the queue last in first
    out, and a fact counts down its operators by number: Fast Downward's order, which makes the
    order of the queue part of the result: it decides which of several equally cheap achievers a
    relaxed plan takes. With `fires_first`, facts of one cost leave first in first out, and of the
    operators that reach a fact at its cost the one that fires first (its dearest precondition
    cheapest), then the lowest-numbered, is the supporter. Greedy search on classical tasks expands
    fewer states with Fast Downward's order; on HTN relaxed compositions (htn/heuristics.py) fewer
    with fires_first (docs/performance.md, session 23).
    """
    fact_ops, op_eff, op_cost = rt.fact_ops, rt.op_eff, rt.op_cost
    cost = [INFINITY] * rt.n_facts
    supporter = [-1] * rt.n_facts
    unsatisfied = list(rt.pre_count)
    value = list(op_cost)                   # the operator's cost, plus its preconditions' as they leave
    goals_left = set(rt.goal)
    fired_at = [INFINITY] * rt.n_facts      # the cost at which the supporter fired (fires_first)
    queue = []                              # (cost, the order of the push times sign, fact)
    # -1: of one cost the last pushed leaves first (Fast Downward's order); 1: the first (fires_first)
    sign = 1 if fires_first else -1
    pushes = count()
    for f in [rt.true_fact, *state_facts(state)]:
        cost[f] = 0
        heappush(queue, (0, sign * next(pushes), f))
    if not goals_left:
        return cost, supporter
    while queue:
        c, _, f = heappop(queue)
        if cost[f] < c:
            continue                        # reached again since, cheaper
        goals_left.discard(f)
        if not goals_left:
            return cost, supporter
        for op in fact_ops[f]:
            value[op] += c
            unsatisfied[op] -= 1
            if unsatisfied[op]:
                continue
            v = value[op]
            for e in op_eff[op]:
                if v < cost[e]:
                    cost[e], supporter[e], fired_at[e] = v, op, c
                    heappush(queue, (v, sign * next(pushes), e))
                elif fires_first and v == cost[e] and op_cost[op] and c == fired_at[e] and op < supporter[e]:
                    supporter[e] = op
    return None


class HAdd(Heuristic):
    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type)
        compiled = compiled_exploration(rt)

        def hadd(relaxed):
            result = explore(rt, relaxed)
            return DEAD_END if result is None else sum(result[0][g] for g in rt.goal)

        self.evaluate = rt.on_states(compiled.hadd if compiled is not None else hadd)
