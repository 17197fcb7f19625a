"""A* and weighted A* (eager, with reopening): expands states by f = g + weight * h, ties broken
by lower h, then first in first out. With weight 1 and an admissible heuristic its plans are
cost-optimal; exhausting the open list proves the task unsolvable."""
from __future__ import annotations

from heapq import heappop, heappush

from .heuristics import DEAD_END, adapt_cost
from .context import weight_ratio
from .lazy import lazy_wastar
from .result import SearchResult, Status
from .space import SearchSpace

ID_BITS = 32
H_BITS = 40
ID_MASK = (1 << ID_BITS) - 1
F_SHIFT = H_BITS + ID_BITS


def astar(ctx, default_weight=1) -> SearchResult:
    task, options, stats = ctx.task, ctx.options, ctx.statistics
    heuristic, = ctx.heuristics()
    evaluate = heuristic.evaluate
    notify = heuristic.notify_transition if heuristic.path_dependent else None
    from_parent = heuristic.evaluate_successor if heuristic.incremental else None
    wn, wd = weight_ratio(options.weight if options.weight is not None else default_weight)
    costs = [adapt_cost(a.cost, options.cost_type) for a in task.actions]
    applicable, successor = ctx.successors.applicable, ctx.successors.successor
    reopen = options.reopen_closed
    goal, goal_neg = task.goal_mask, task.goal_neg_mask

    space = SearchSpace()
    index, states, parent, via, g = space.index, space.states, space.parent, space.via, space.g
    h_values: list = []
    closed: list[bool] = []

    init = task.init
    values = ctx.initial_values([heuristic], [evaluate])
    if values is None:
        return SearchResult(Status.UNSOLVABLE, statistics=stats)
    h = values[0]
    space.add(init, -1, -1, 0)
    h_values.append(h)
    closed.append(False)
    heap = [((wn * h) << H_BITS | h) << ID_BITS]
    best_f = -1

    while heap:
        key = heappop(heap)
        sid = key & ID_MASK
        if closed[sid]:
            continue
        gs = g[sid]
        if key >> F_SHIFT != wd * gs + wn * h_values[sid]:
            continue                                    # pushed before a cheaper path was found
        closed[sid] = True
        state = states[sid]
        if state & goal == goal and not state & goal_neg:
            return ctx.solution(space.plan(sid))
        stats.expanded += 1
        stats.g = gs
        if key >> F_SHIFT > best_f:
            best_f = key >> F_SHIFT
            stats.f = best_f / wd if wd > 1 else best_f
            stats.best_h = h_values[sid]
        ops = applicable(state)
        stats.generated += len(ops)
        for a in ops:
            s = successor(state, a)
            g2 = gs + costs[a]
            t = index.get(s)
            if t is None:
                if notify is not None:
                    notify(state, a, s)
                h2 = evaluate(s) if from_parent is None else from_parent(state, a, s)
                stats.evaluated += 1
                t = len(states)
                index[s] = t
                states.append(s)
                parent.append(sid)
                via.append(a)
                g.append(g2)
                h_values.append(h2)
                if h2 == DEAD_END:
                    closed.append(True)
                    stats.dead_ends += 1
                    continue
                closed.append(False)
                heappush(heap, ((wd * g2 + wn * h2) << H_BITS | h2) << ID_BITS | t)
            elif g2 < g[t] and h_values[t] != DEAD_END:
                g[t], parent[t], via[t] = g2, sid, a
                if closed[t]:
                    if not reopen:
                        continue
                    closed[t] = False
                    stats.reopened += 1
                h2 = h_values[t]
                heappush(heap, ((wd * g2 + wn * h2) << H_BITS | h2) << ID_BITS | t)
    return SearchResult(Status.UNSOLVABLE, statistics=stats)


def weighted_astar(ctx) -> SearchResult:
    """A* with weight 5 unless --weight says otherwise (lazy with --lazy, several heuristics allowed)."""
    if ctx.options.lazy or len(ctx.heuristic_factories) > 1:
        return lazy_wastar(ctx)
    return astar(ctx, default_weight=5)
