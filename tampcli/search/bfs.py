"""Breadth-first search: no heuristic, goal test when a state is generated, each state once. Its
plans are shortest in steps (cost-optimal only without action costs); exhausting the reachable
states proves the task unsolvable."""
from __future__ import annotations

from .result import SearchResult, Status
from .space import SearchSpace


def breadth_first(ctx) -> SearchResult:
    task, stats = ctx.task, ctx.statistics
    applicable, successor = ctx.successors.applicable, ctx.successors.successor
    goal, goal_neg = task.goal_mask, task.goal_neg_mask
    space = SearchSpace()
    index, states, add = space.index, space.states, space.add
    g = space.g
    costs = [a.cost for a in task.actions]

    init = task.init
    space.add(init, -1, -1, 0)
    if init & goal == goal and not init & goal_neg:
        return ctx.solution([])
    sid = 0
    while sid < len(states):        # the states list is the FIFO queue
        state = states[sid]
        stats.expanded += 1
        stats.g = g[sid]
        ops = applicable(state)
        stats.generated += len(ops)
        for a in ops:
            s = successor(state, a)
            if s in index:
                continue
            t = add(s, sid, a, g[sid] + costs[a])
            if s & goal == goal and not s & goal_neg:
                return ctx.solution(space.plan(t))
        sid += 1
    return SearchResult(Status.UNSOLVABLE, statistics=stats)
