"""LAMA's anytime schedule (Richter & Westphal 2010, as Fast Downward's `lama` alias): lazy greedy
search with unit costs for a first plan fast, then lazy weighted A* with weights 5, 3, 2, 1 (the
last one repeated), each pruning paths that cost as much as the best plan so far, so every plan is
cheaper than the one before. Ends when a search exhausts its space under the bound: then no
cheaper plan exists and the last one is optimal (proved only without action costs, where that search's
g is the real cost)."""
from __future__ import annotations

from .lazy import lazy_search
from .result import SearchResult, Status

WEIGHTS = (5, 3, 2, 1)


def iterated(ctx) -> SearchResult:
    task = ctx.task
    later_costs = "plusone" if task.has_nonunit_costs else "normal"
    schedule = [(None, "one"), *((w, later_costs) for w in WEIGHTS)]
    step = 0
    while True:
        weight, cost_type = schedule[min(step, len(schedule) - 1)]
        step += 1
        best = ctx.best_plan
        result = lazy_search(ctx, weight=weight, cost_type=cost_type,
                             bound=None if best is None else best[0])
        if result.status is Status.SOLVED:
            if result.cost == 0:
                return SearchResult(Status.SOLVED, result.plan, 0, optimal=True)
            continue
        best = ctx.best_plan
        if best is None:
            return result
        # a proof only where g is the real cost: with "plusone" a cheaper path may never be reopened
        proved = result.status is Status.UNSOLVABLE and cost_type == "normal"
        return SearchResult(Status.SOLVED, best[1], best[0], optimal=proved)
