"""Enforced hill climbing (Hoffmann & Nebel's FF): from the current state, breadth-first search
until a state with a strictly lower h, then commit to it. With preferred operators only helpful
actions are followed. Fast where it works; incomplete: it gives up when a breadth-first phase runs
dry, which proves nothing, unless the option `fallback` asks for FF's rescue, a complete greedy
best-first search from scratch."""
from __future__ import annotations

from .heuristics import DEAD_END
from .gbfs import eager_greedy
from .result import SearchResult, Status
from .space import SearchSpace


def enforced_hill_climbing(ctx) -> SearchResult:
    task, options, stats = ctx.task, ctx.options, ctx.statistics
    heuristic, = ctx.heuristics()
    use_preferred = options.preferred and heuristic.provides_preferred
    evaluate = heuristic.evaluate_preferred if use_preferred else heuristic.evaluate
    applicable, successor = ctx.successors.applicable, ctx.successors.successor
    goal, goal_neg = task.goal_mask, task.goal_neg_mask
    space = SearchSpace()
    index, states, g, add = space.index, space.states, space.g, space.add
    costs = [a.cost for a in task.actions]

    init = task.init
    values = ctx.initial_values([heuristic], [evaluate])
    if values is None:
        return SearchResult(Status.UNSOLVABLE, statistics=stats)
    h_current = values[0]
    current = add(init, -1, -1, 0)
    helpful = {current: list(heuristic.preferred)} if use_preferred else None
    if init & goal == goal and not init & goal_neg:
        return ctx.solution([])

    while True:
        queue = [current]
        improved = None
        head = 0
        while head < len(queue) and improved is None:
            sid = queue[head]
            head += 1
            state = states[sid]
            stats.expanded += 1
            ops = applicable(state)
            if use_preferred:
                wanted = set(helpful.pop(sid, ()))
                ops = [a for a in ops if a in wanted]
            stats.generated += len(ops)
            for a in ops:
                s = successor(state, a)
                if s in index:
                    continue
                if heuristic.path_dependent:
                    heuristic.notify_transition(state, a, s)
                t = add(s, sid, a, g[sid] + costs[a])
                if s & goal == goal and not s & goal_neg:
                    return ctx.solution(space.plan(t))
                h = evaluate(s)
                stats.evaluated += 1
                if h == DEAD_END:
                    stats.dead_ends += 1
                    continue
                if use_preferred:
                    helpful[t] = list(heuristic.preferred)
                if h < h_current:
                    improved, h_current = t, h
                    stats.best_h = h
                    stats.g = g[t]
                    break
                queue.append(t)
        if improved is None:
            if options.extra.get("fallback"):
                return eager_greedy(ctx)
            return SearchResult(Status.INCOMPLETE, statistics=stats,
                                message="enforced hill climbing found no better state")
        current = improved
        if use_preferred:
            helpful = {current: helpful.get(current, [])}
