"""h_add (Bonet & Geffner): the sum of the goals' relaxed costs, each the cheapest way to reach it
when every precondition is paid for separately. Not admissible, informative, cheap."""
from __future__ import annotations

from heapq import heappop, heappush

from . import DEAD_END, Heuristic
from .relaxed import INFINITY, relaxed_task, state_facts


def additive_exploration(rt):
    """A closure `explore(state)` -> the (cost, supporter) lists, or None when the goal is unreachable.

    Generalised Dijkstra over facts, stopped once every goal fact is settled. Settled facts wait in
    one bucket per cost value (a heap holds only the distinct values), so a push is a list append.
    Operators with one or two preconditions fire when the last is settled, checked directly (a single
    precondition is paired with TRUE); more keep a counter, which many tasks then never allocate.
    supporter[f] is the operator that reached f cheapest (-1 for facts of the state).
    """
    n = rt.n_facts
    true_fact = rt.true_fact
    op_eff = rt.op_eff
    op_cost = rt.op_cost
    pairs = [[] for _ in range(n)]       # fact -> (op, its other precondition or TRUE)
    multis = [[] for _ in range(n)]
    for op, pre in enumerate(rt.op_pre):
        if op == rt.goal_op:
            continue
        if len(pre) == 1:
            pairs[pre[0]].append((op, true_fact, op_cost[op], op_eff[op]))
        elif len(pre) == 2:
            p, q = pre
            pairs[p].append((op, q, op_cost[op], op_eff[op]))
            pairs[q].append((op, p, op_cost[op], op_eff[op]))
        else:
            for p in pre:
                multis[p].append(op)
    pairs = tuple(map(tuple, pairs))
    multis = tuple(map(tuple, multis))
    is_goal = [False] * n
    for g in rt.goal:
        is_goal[g] = True
    n_goals = len(rt.goal)
    infinite_costs = [INFINITY] * n
    no_supporters = [-1] * n
    unsettled = [False] * n
    counts = list(rt.pre_count)
    base_values = list(op_cost)
    negative, offset = rt.neg_mask, rt.n_task_facts

    def explore(state):
        cost = infinite_costs[:]
        supporter = no_supporters[:]
        settled = unsettled[:]
        unsatisfied = value = None
        first = [true_fact]                 # settled first: one-precondition operators pair with it
        first += state_facts(state | (negative & ~state) << offset if negative else state)
        for f in first:
            cost[f] = 0
        if not n_goals:
            return cost, supporter
        remaining = n_goals
        buckets = {0: first}
        values = [0]
        while values:
            c = heappop(values)
            for f in buckets[c]:                # grows while we iterate when free operators fire
                if settled[f]:
                    continue
                settled[f] = True
                if is_goal[f]:
                    remaining -= 1
                    if not remaining:
                        return cost, supporter
                for op, other, w, effects in pairs[f]:
                    if settled[other]:
                        v = c + cost[other] + w
                        for e in effects:
                            if v < cost[e]:
                                cost[e] = v
                                supporter[e] = op
                                bucket = buckets.get(v)
                                if bucket is None:
                                    buckets[v] = [e]
                                    heappush(values, v)
                                else:
                                    bucket.append(e)
                many = multis[f]
                if many:
                    if unsatisfied is None:
                        unsatisfied = counts[:]
                        value = base_values[:]
                    for op in many:
                        u = unsatisfied[op] - 1
                        unsatisfied[op] = u
                        v = value[op] + c
                        value[op] = v
                        if not u:
                            for e in op_eff[op]:
                                if v < cost[e]:
                                    cost[e] = v
                                    supporter[e] = op
                                    bucket = buckets.get(v)
                                    if bucket is None:
                                        buckets[v] = [e]
                                        heappush(values, v)
                                    else:
                                        bucket.append(e)
            del buckets[c]
        return None

    return explore


class HAdd(Heuristic):
    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type)
        explore = additive_exploration(rt)
        goal = rt.goal

        def evaluate(state):
            result = explore(state)
            if result is None:
                return DEAD_END
            cost = result[0]
            return sum([cost[g] for g in goal])

        self.evaluate = evaluate
