"""The driver: from a planner name to a SearchResult, for the command line and for library callers
(PDDLStream runs classical searches through `solve`)."""
from __future__ import annotations

import math
import time
from dataclasses import fields, replace

from ..lang.errors import UnsupportedError
from .context import SearchContext, SearchOptions
from .limits import OutOfTime, limits
from .result import SearchResult, Statistics, Status


def solve(task, planner: str = "lama-first", heuristics=(), statistics: Statistics | None = None,
          time_limit: float | None = None, on_plan=None, **options) -> SearchResult:
    """Run a registered planner on a grounded task.

    `planner` names a search or a configuration, `heuristics` the heuristics of a search; `options`
    are SearchOptions fields (weight, lazy, preferred, seed, cost_type, bound, ...); one that contradicts
    what a configuration fixes is a UsageError (None means not given). Raises UnsupportedError when a part cannot handle the task, UsageError
    for unknown names. Time limit, memory limit and Ctrl-C end the search with the best plan so far;
    `time_limit` (seconds; enforced in the main thread only, see limits.py) sets one for this call.
    `on_plan(cost, action ids)` hears of every plan as soon as it is found, each cheaper than the
    last (an anytime search finds several): `tamp plan --plan-file` keeps the file up to date with it.
    """
    from .registry import registry

    reg = registry()
    search_entry, heuristic_entries, fixed = reg.resolve(planner, tuple(heuristics))
    reg.refuse_overrides(planner, options)
    reg.refuse_unsupported(task, [search_entry, *heuristic_entries])
    known = {f.name for f in fields(SearchOptions)} - {"extra"}
    merged = {k: v for k, v in options.items() if v is not None}
    merged.update(fixed)
    search_options = SearchOptions(**{k: v for k, v in merged.items() if k in known})
    search_options.extra.update({k: v for k, v in merged.items() if k not in known})
    stats = statistics or Statistics()
    searched, scale = whole_costs(task)
    if scale != 1:
        if search_options.bound is not None:
            search_options.bound *= scale
        if on_plan is not None:
            heard = on_plan

            def on_plan(cost, plan):
                heard(cost / scale, plan)
    ctx = SearchContext(searched, [e.load() for e in heuristic_entries], search_options, stats, on_plan)
    search = search_entry.load()

    start = time.perf_counter()
    try:
        if time_limit is None:
            result = search(ctx)
        else:
            with limits(time_limit):
                result = search(ctx)
    except KeyboardInterrupt:
        result = SearchResult(Status.INTERRUPTED, message="interrupted")
    except OutOfTime:
        result = SearchResult(Status.OUT_OF_TIME, message="time limit reached")
    except MemoryError:
        result = SearchResult(Status.OUT_OF_MEMORY, message="memory limit reached")
    finally:
        stats.search_time = time.perf_counter() - start
    result.statistics = stats
    best = ctx.best_plan
    if result.plan is None and best is not None:
        result.cost, result.plan = best
    elif result.plan is not None and best is not None and best[0] < ctx.plan_cost(result.plan):
        result.cost, result.plan = best
    if result.status is Status.SOLVED and not result.optimal:
        result.optimal = _proves_optimality(reg, search_entry, heuristic_entries, search_options, task)
    if scale != 1 and result.cost is not None:
        result.cost /= scale
    return result


MAX_COST_SCALE = 10 ** 6


def whole_costs(task):
    """(task, 1) where every action cost is a whole number; else the task with each cost multiplied
    by the least common multiple of their denominators as written (2.5 and 0.25: by 4), and that
    factor. The searches and heuristics count in whole numbers (Fast Downward refuses such a
    task); scaling every cost by one factor keeps which plans are cheapest, and plan costs are
    reported from the task's own costs."""
    costs = [a.cost for a in task.actions]
    if all(type(c) is int for c in costs):
        return task, 1
    from fractions import Fraction      # (and decimal, a large extension module) only for such a task

    exact = [Fraction(str(c)) for c in costs]
    scale = 1
    for c in exact:
        scale = math.lcm(scale, c.denominator)
    if scale > MAX_COST_SCALE:
        raise UnsupportedError(f"action costs {', '.join(sorted({str(c) for c in costs if c != int(c)})[:3])} "
                               f"would have to be scaled by {scale} to be whole numbers; "
                               f"write them with at most 6 decimals")
    actions = tuple(replace(a, cost=int(c * scale)) for a, c in zip(task.actions, exact))
    return replace(task, actions=actions), scale


def _proves_optimality(reg, search_entry, heuristic_entries, options, task) -> bool:
    if not search_entry.capabilities.optimal:
        return False
    if options.weight not in (None, 1) or options.cost_type != "normal":
        return False
    return all(h.capabilities.admissible for h in heuristic_entries)
