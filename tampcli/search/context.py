"""What a search plugin receives: the task, its heuristics (built on demand), options and counters.

A search is a function `search(ctx: SearchContext) -> SearchResult`. It asks `ctx.heuristics()` for
the heuristics the command line chose (it does not know which they are), `ctx.successors` for the
successor generator, and reports every plan it finds with `ctx.report_plan(plan)` before going on,
so a time limit or Ctrl-C in the middle still leaves the best plan found so far.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from .heuristics import DEAD_END
from .result import SearchResult, Statistics, Status


@dataclass
class SearchOptions:
    """The options every search accepts; each search reads the ones it understands."""
    weight: float | None = None         # weighted A*: f = g + weight * h (None: the search's default)
    lazy: bool = False                  # greedy search: lazy evaluation (FD's lazy_greedy)
    preferred: bool = False             # use the heuristics' preferred operators
    seed: int | None = None             # shuffle successors with this seed (None: action order)
    cost_type: str = "normal"           # the costs g and the heuristics see (see tampcli.search.heuristics)
    bound: int | None = None            # prune paths whose real cost reaches this
    reopen_closed: bool = True
    boost: int = 1000                   # preferred-operator queue boost on progress (FD's default)
    max_expansions: int | None = None   # greedy searches give up (incomplete) after this many
    extra: dict[str, Any] = field(default_factory=dict)   # options of third-party searches


HeuristicFactory = Callable[..., "Any"]   # (task, cost_type) -> Heuristic


def weight_ratio(weight: float) -> tuple[int, int]:
    """(numerator, denominator) of a weight, so f = denominator * g + numerator * h stays an int."""
    if float(weight).is_integer():
        return int(weight), 1
    from fractions import Fraction
    w = Fraction(weight).limit_denominator(1000)
    return w.numerator, w.denominator


class SearchContext:
    def __init__(self, task, heuristics: Sequence[HeuristicFactory] = (), options: SearchOptions | None = None,
                 statistics: Statistics | None = None, on_plan: Callable[[int, list[int]], None] | None = None):
        """`on_plan(cost, action ids)` is called with every plan cheaper than the ones before."""
        self.task = task
        self.on_plan = on_plan
        self.heuristic_factories = tuple(heuristics)
        self.options = options or SearchOptions()
        self.statistics = statistics or Statistics()
        self.plans: list[tuple[int, list[int]]] = []     # (cost, action ids), best last
        self._successors = None
        self._heuristics: dict[str, list] = {}

    @property
    def successors(self):
        """The task's SuccessorGenerator; its `applicable` is shuffled when --seed is given."""
        if self._successors is None:
            from .successors import SuccessorGenerator
            self._successors = SuccessorGenerator(self.task, self.rng())
        return self._successors

    def initial_values(self, heuristics, evaluators) -> list | None:
        """Evaluate the initial state with every heuristic (telling the path-dependent ones first);
        None when one proves it a dead end."""
        init = self.task.init
        for h in heuristics:
            if h.path_dependent:
                h.notify_initial(init)
        values = [e(init) for e in evaluators]
        stats = self.statistics
        stats.evaluated += 1
        stats.initial_h = stats.best_h = values[0] if values else None
        return None if DEAD_END in values else values

    def solution(self, plan: list[int]) -> SearchResult:
        """The result for a plan just found (reported first, so a later interruption keeps it)."""
        return SearchResult(Status.SOLVED, plan, self.report_plan(plan), statistics=self.statistics)

    def heuristics(self, cost_type: str | None = None) -> list:
        cost_type = cost_type or self.options.cost_type
        built = self._heuristics.get(cost_type)
        if built is None:
            built = self._heuristics[cost_type] = [make(self.task, cost_type) for make in self.heuristic_factories]
        return built

    def rng(self):
        """A random.Random seeded with --seed, or None: successors then come in action order."""
        if self.options.seed is None:
            return None
        import random
        return random.Random(self.options.seed)

    def plan_cost(self, plan: Sequence[int]) -> int:
        actions = self.task.actions
        return sum(actions[a].cost for a in plan)

    def report_plan(self, plan: list[int]) -> int:
        cost = self.plan_cost(plan)
        if not self.plans or cost < self.plans[-1][0]:
            self.plans.append((cost, list(plan)))
            self.statistics.plans_found += 1
            if self.on_plan is not None:
                self.on_plan(cost, list(plan))
        return cost

    @property
    def best_plan(self) -> tuple[int, list[int]] | None:
        return self.plans[-1] if self.plans else None
