"""Anytime planning with streams: after a plan, search on for a cheaper one until the run ends.

PDDLStream's cost-bounded search. The algorithm (focused, binding, adaptive, incremental) runs
again on the same Run, so every value sampled so far is kept for the next round; two things
change: the symbolic search prunes every path whose cost reaches the best plan's (the lazy
searches' `bound`, the stream planners' default), and a plan whose real cost is not below the
best one's is turned down like a plan whose test fails (`Run.cost_bound`): a motion's real cost
is known only once it is sampled, and the search counted it at the function's optimistic cost.
The rounds end with the first that finds no plan: out of time or samples, stalled, or no
cheaper plan even if every stream instance succeeded (the best plan is then the cheapest at the
streams' optimistic costs).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

from ..search.limits import OutOfTime
from .engine import Run
from .result import INTERRUPTED, OUT_OF_MEMORY, OUT_OF_TIME, UNSOLVABLE, StreamSolution
from .symbolic import scaled_cost


@dataclass(frozen=True)
class Improvement:
    """One plan of an anytime run, each cheaper than the one before."""
    cost: float
    steps: int
    seconds: float              # since the run started
    samples: int                # stream calls made by then

    def to_json(self) -> dict:
        return {"cost": self.cost, "steps": self.steps, "seconds": round(self.seconds, 3), "samples": self.samples}


def anytime(run: Run, algorithm, on_plan=None) -> StreamSolution:
    """The cheapest plan `algorithm` (a function of a Run) finds in rounds, each bounded by the
    best cost so far; `on_plan(plan, improvement)` hears of each plan when it is found. The
    solution's statistics have `anytime` (the improvements) and `anytime_end` (why it stopped)."""
    best: StreamSolution | None = None
    improvements: list[Improvement] = []
    try:
        while True:
            solution = algorithm(run)
            if not solution.solved:
                break
            best = solution
            improvements.append(Improvement(solution.plan.cost, len(solution.plan),
                                            time.perf_counter() - run.started, run.ev.samples))
            if on_plan is not None:
                on_plan(solution.plan, improvements[-1])
            bound(run, solution.plan)
        end = solution.status
    except (OutOfTime, MemoryError, KeyboardInterrupt) as stop:
        if best is None:
            raise
        end = {OutOfTime: OUT_OF_TIME, MemoryError: OUT_OF_MEMORY}.get(type(stop), INTERRUPTED)
    if best is None:
        return solution
    statistics = {**best.statistics, **run.statistics(), "anytime": [i.to_json() for i in improvements],
                  "anytime_end": "no cheaper plan" if end == UNSOLVABLE else end}
    return replace(best, statistics=statistics, skeletons=list(run.records), streams=run.stream_statistics())


def bound(run: Run, plan) -> None:
    """Every later plan of `run` must cost less than `plan`: in the symbolic search, whose costs
    are symbolic.py's (function values and the problem's numbers scaled, constants as written),
    and once its values are real."""
    steps = [(s.action, tuple(s.args)) for s in plan.steps]
    searched = sum(run.step_costs(steps, lambda name, args: scaled_cost(run.function_value(name, args))))
    planner = run.options.planner
    options = dict(planner.options, bound=math.ceil(searched))
    run.options = replace(run.options, planner=replace(planner, options=tuple(sorted(options.items()))))
    run.cost_bound = plan.cost
    # a search given up after a budget may succeed within it once the bound prunes; one that
    # exhausted its space fails again under a lower bound
    run.failed_searches = {problem: budget for problem, budget in run.failed_searches.items() if budget is None}
