"""What every stream algorithm shares: one run's state, skeleton search, sampling, checking a plan.

`Run` holds the real evaluations, the budget (time, samples), the counters and the record of
skeletons tried; the algorithms (incremental.py, focused.py, binding.py) only decide what to
sample and when to plan again.
"""
from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass

from ..lang.errors import TampError
from ..plan import Plan, PlanStep
from .closure import IncrementalClosure, Optimistic, optimistic_closure
from .evaluate import Evaluator, State, World, cost_expression, evaluate_cost
from .facts import Fact, FactIndex
from .fluents import blocked_domain, guard_atoms, projection
from .instances import Evaluations, StreamInstance
from .preimage import Trace, trace_plan
from .result import OUT_OF_TIME, SAMPLE_LIMIT, SOLVED, STALLED, SkeletonRecord, StreamSolution
from .skeleton import Entry, Skeleton, bound, stream_plan
from .symbolic import PlannerConfig, ProblemBuilder, object_types, plan as symbolic_plan
from .values import Value, to_json

MAX_RECORDS = 50        # skeletons kept for the explanation
STALL_LIMIT = 50        # planner calls in a row without a sample before a run gives up
# A search that finds no plan must exhaust the optimistic task, which grows exponentially with
# the objects. When the algorithm has something to change after a failed search - instances it
# disabled (focused's block-and-retry), instances the complexity limit left out - the search
# gives up after this many times the expansions of the largest search that found a plan (at
# least the floor), and the algorithm goes on as after a failed search: it re-enables the
# instances or raises the limit. With nothing to change the search is never cut, so
# unsolvability is still proved. (Budgeting only the searches with instances disabled solved
# 2/5 instead of 5/5 rearrangements of 7 boxes: docs/performance.md.)
SEARCH_BUDGET_FACTOR = 10
SEARCH_BUDGET_FLOOR = 2000
# Before the limit goes up (which lets every instance one level deeper in, for the rest of the
# run), the closure that failed is searched once more with this many times the budget: a plan
# there may only have been past the budget.
HARDER_SEARCH = 4
FAILED_SEARCHES_KEPT = 8    # optimistic problems whose search failed, remembered so as not to search them again


@dataclass(frozen=True)
class StreamOptions:
    algorithm: str = "adaptive"
    planner: PlannerConfig = PlannerConfig()
    seed: int = 0
    time_limit: float | None = None
    max_samples: int | None = None
    tau: float = 1.0                    # adaptive: p(sample a binding) ~ exp(-failures / tau)
    initial_limit: int | None = None    # complexity limit to start from (None: the stream graph's depth)
    sampler_source: object = None       # Evaluations.sampler_source: a driver's samplers first


class Run:
    def __init__(self, task, options: StreamOptions):
        self.task, self.options = task, options
        self.rng = random.Random(options.seed)
        random.seed(options.seed)        # for stream code that draws from the random module
        self.ev = Evaluations(task, self.rng)
        self.ev.sampler_source = options.sampler_source
        self.started = time.perf_counter()
        self.deadline = None if options.time_limit is None else self.started + options.time_limit
        self.planner_calls = 0
        self.stalls = 0                  # planner calls since the last sample
        self._samples_seen = 0
        self.ground_time = 0.0
        self.search_time = 0.0
        self.closure_time = 0.0          # the part of search_time spent bringing the closure up to date
        self.search_cpu = self.closure_cpu = 0.0      # the same in this process's CPU time (adaptive.py)
        self.absorb_cpu = 0.0            # CPU time growing the closure between searches (absorb_samples)
        self.most_expansions = 0         # of a search that found a plan
        self.limit = 0
        self.search_harder = False       # the next search gets HARDER_SEARCH times the budget
        self.skeleton_count = 0
        self.records: list[SkeletonRecord] = []
        self.last_closure: Optimistic | None = None
        self.cost_bound: float | None = None     # anytime.py: a plan must cost less than this
        # (samples, blocked fluent calls, closure facts) -> the budget its search failed with (None:
        # none): re-enabling instances that no longer take part leaves the closure as it was
        self.failed_searches: dict[tuple, int | None] = {}
        self.universe = IncrementalClosure()     # the closure, kept up to date between iterations
        self.problems = ProblemBuilder(self.ev)   # the symbolic problem's parts, kept likewise
        self.initial_basic = frozenset(f for f in task.init if f[0] in task.fluent_predicates)
        self._costs = {a.name: cost_expression(a.effect) for a in task.domain.actions}
        self._numeric = {(n.fluent.name, *n.fluent.args): n.value for n in task.problem.numeric_init}
        self._types: dict[str, tuple[str, ...]] = {}     # object_types by name (a name's never change)

    # ------------------------------------------------------------------ budget
    def stop_reason(self) -> str | None:
        if self.deadline is not None and time.perf_counter() >= self.deadline:
            return OUT_OF_TIME
        if self.options.max_samples is not None and self.ev.samples >= self.options.max_samples:
            return SAMPLE_LIMIT
        if self.stalls > STALL_LIMIT:
            return STALLED
        return None

    def initial_limit(self) -> int:
        """The longest chain of streams feeding each other: enough for the first optimistic plan."""
        if self.options.initial_limit is not None:
            return self.options.initial_limit
        streams = self.task.streams.streams
        feeds = {s.name: {t.name for t in streams if {a.predicate for a in s.certified} & {a.predicate
                                                                                         for a in t.domain}}
                 for s in streams}
        depth: dict[str, int] = {}

        def longest(name: str, path: frozenset) -> int:
            if name in depth:
                return depth[name]
            best = 1 + max((longest(n, path | {name}) for n in feeds[name] if n not in path), default=0)
            depth[name] = best
            return best

        return max((longest(s.name, frozenset()) for s in streams), default=1)

    def widen(self) -> None:
        """After a search failed with nothing disabled and the limit left instances out: search
        the same closure again with HARDER_SEARCH times the budget, and when that fails too, raise
        the limit."""
        if self.search_harder:
            self.search_harder = False
            self.limit += 1
        else:
            self.search_harder = True

    # ------------------------------------------------------------------ worlds
    def _world(self, static: FactIndex, names, real: bool) -> World:
        domain = self.task.domain
        types = self._types
        for n in names:
            if n not in types:
                types[n] = object_types(self.ev, n)
        world = World(
            objects={n: types[n] for n in names},
            static=static,
            stream_predicates=self.task.stream_predicates,
            fluent_predicates=self.task.fluent_predicates,
            functions=dict(self._numeric),
            type_parents={t.name: set(t.parents) for t in domain.types})
        fluent_streams = [s for s in self.task.streams.streams if s.fluents]
        if real and fluent_streams:
            by_predicate: dict[str, list] = {}
            for s in fluent_streams:
                for a in s.certified:
                    by_predicate.setdefault(a.predicate, []).append(s)
            certified = self.ev.fluent_certified

            def fluent_fact(fact: Fact, st: State) -> bool:
                states = certified.get(fact)
                if not states:
                    return False
                return any(projection(s, st.basic) in states for s in by_predicate.get(fact[0], ()))

            world.fluent_stream_predicates = frozenset(by_predicate)
            world.fluent_fact = fluent_fact
            world.fluent_candidates = lambda pred: [f for f in certified if f[0] == pred]
        return world

    def optimistic_evaluator(self, closure: Optimistic) -> Evaluator:
        names = set(self.ev.values.by_name)
        return Evaluator(self.task.domain, self._world(closure.facts, names, real=False))

    def real_evaluator(self) -> Evaluator:
        names = self.ev.values.real_names()
        return Evaluator(self.task.domain, self._world(self.ev.facts, names, real=True))

    # ------------------------------------------------------------------ skeletons
    def find_skeleton(self, limit: float, usable, optimistic_streams=lambda s: True, budgeted: bool = False):
        """(skeleton or None, the closure it was planned over). `budgeted`: some instances are
        disabled; then, or when the limit left some out, the search may give up (SEARCH_BUDGET_FACTOR)."""
        started, cpu = time.perf_counter(), time.process_time()
        try:
            return self._find_skeleton(limit, usable, optimistic_streams, budgeted)
        finally:
            # the closure, grounding and search; closure_time is the closure's part (adaptive.py
            # counts it on the sampling side of its balance)
            self.search_time += time.perf_counter() - started
            self.search_cpu += time.process_time() - cpu

    def absorb_samples(self) -> None:
        """Grow the kept closure with the samples made since the last search, now rather than at
        the next search, so that what they cost the closure is counted where they are made."""
        started, cpu = time.perf_counter(), time.process_time()
        self.universe.absorb(self.ev)
        self.search_time += time.perf_counter() - started
        self.closure_time += time.perf_counter() - started
        self.absorb_cpu += time.process_time() - cpu

    def _find_skeleton(self, limit: float, usable, optimistic_streams, budgeted: bool):
        started, cpu = time.perf_counter(), time.process_time()
        closure = optimistic_closure(self.ev, limit, usable, optimistic_streams, self.universe)
        self.closure_time += time.perf_counter() - started
        self.closure_cpu += time.process_time() - cpu
        self.last_closure = closure
        domain, goal = self.task.domain, self.task.problem.goal
        if self.ev.fluent_failures:
            domain, guarded = blocked_domain(domain, self.task.streams, self.ev.fluent_failures)
            goal = guard_atoms(goal, guarded)
        budget = max(SEARCH_BUDGET_FLOOR, SEARCH_BUDGET_FACTOR * self.most_expansions) if budgeted or closure.cut else None
        if budget is not None and self.search_harder:
            budget *= HARDER_SEARCH
        problem = (self.ev.samples, len(self.ev.fluent_failures), frozenset(closure.facts.facts))
        if self._failed_before(problem, budget):
            return None, closure
        result = symbolic_plan(self.ev, closure, self.options.planner, domain, goal, budget, self.problems)
        self.planner_calls += 1
        self.stalls = 0 if self.ev.samples > self._samples_seen else self.stalls + 1
        self._samples_seen = self.ev.samples
        self.ground_time += result.ground_time
        if result.steps is None:
            self.failed_searches[problem] = budget
            while len(self.failed_searches) > FAILED_SEARCHES_KEPT:
                del self.failed_searches[next(iter(self.failed_searches))]
            return None, closure
        if not self.search_harder:          # a harder search's plan would raise every later budget
            self.most_expansions = max(self.most_expansions, result.expanded)
        self.search_harder = False
        trace = trace_plan(self.optimistic_evaluator(closure), self.task.domain, result.steps, self.initial_basic,
                           self.task.problem.goal)
        if not trace.valid:
            raise TampError(f"internal error: the planner's plan does not replay on the lifted domain "
                            f"({trace.failure}); please report this with the input files")
        entries, needed = stream_plan(trace, closure)
        self.skeleton_count += 1
        skeleton = Skeleton(self.skeleton_count, tuple(result.steps), tuple(entries), tuple(needed),
                            result.actions)
        self.records.append(SkeletonRecord(skeleton.number, skeleton.describe()))
        del self.records[:-MAX_RECORDS]
        return skeleton, closure

    def _failed_before(self, problem: tuple, budget: int | None) -> bool:
        """Whether the search of this very problem failed already with at least this budget
        (the search is deterministic: it would fail again)."""
        if problem not in self.failed_searches:
            return False
        failed = self.failed_searches[problem]
        return failed is None or (budget is not None and budget <= failed)

    def record(self, skeleton: Skeleton, outcome: str) -> None:
        for r in reversed(self.records):
            if r.number == skeleton.number:
                r.outcome = outcome
                return

    # ------------------------------------------------------------------ sampling
    def instance_for(self, entry: Entry, mapping: dict[str, Value], steps) -> StreamInstance | None:
        """The real instance an entry stands for under `mapping`; None if an input is not made yet."""
        c = entry.certifier
        inputs = tuple(bound(mapping, v.name, entry.state, v) for v in c.inputs)
        if any(v.optimistic for v in inputs):
            return None
        facts = frozenset()
        if c.stream.fluents:
            facts = projection(c.stream, self.basic_state(steps, mapping, entry.state or 0))
            if any(a.startswith("#") for f in facts for a in f[1:]):
                return None
        return self.ev.instance(c.stream, inputs, facts)

    def basic_state(self, steps, mapping: dict[str, Value], k: int):
        """The basic facts before step k of the plan under `mapping` (placeholders may remain in them)."""
        real = substitute(steps[:k], mapping, keep_placeholders=True)
        evaluator = self.real_evaluator()
        state = evaluator.state(self.initial_basic)
        actions = {a.name: a for a in self.task.domain.actions}
        for name, args in real:
            action = actions[name]
            b = dict(zip((p.name for p in action.params), args))
            adds, deletes = evaluator.apply(action.effect, b, state, set())
            state = evaluator.state((state.basic - deletes) | adds)
        return state.basic

    @staticmethod
    def bind(entry: Entry, mapping: dict, outputs: tuple[Value, ...]) -> dict:
        """`mapping` with the entry's outputs bound; a fluent entry's for its state (`bound`), and
        for the steps that use them where no state needs them, the first state's."""
        out = dict(mapping)
        for o, value in zip(entry.certifier.outputs, outputs):
            if entry.state is not None:                  # only a fluent entry has a state
                out[(o.name, entry.state)] = value
                out.setdefault(o.name, value)
            else:
                out[o.name] = value
        return out

    # ------------------------------------------------------------------ checking and the result
    def verify(self, steps, mapping: dict) -> tuple[list | None, Trace | None]:
        real = substitute(steps, mapping)
        if real is None:
            return None, None
        trace = trace_plan(self.real_evaluator(), self.task.domain, real, self.initial_basic, self.task.problem.goal)
        if trace.valid and self.cost_bound is not None:
            cost = sum(self.step_costs(real))
            if cost >= self.cost_bound:
                trace.failure = f"costs {cost:g}, not less than the best plan's {self.cost_bound:g}"
        return real, trace

    def step_costs(self, real_steps, value_of=None) -> list[float]:
        """Each step's cost, with the function values `value_of(name, args)` gives (default: the
        stream code's, as the plan reports them)."""
        uses_costs = any(e is not None for e in self._costs.values())
        actions = {a.name: a for a in self.task.domain.actions}
        out = []
        for name, args in real_steps:
            b = dict(zip((p.name for p in actions[name].params), args))
            expr = self._costs.get(name)
            cost = (evaluate_cost(expr, b, value_of or self.function_value) if expr is not None
                    else (0 if uses_costs else 1))
            out.append(int(cost) if isinstance(cost, float) and cost.is_integer() else cost)
        return out

    def solution(self, real_steps) -> StreamSolution:
        ev = self.ev
        uses_costs = any(e is not None for e in self._costs.values())
        steps = [PlanStep(name, tuple(args), cost, _step_values(ev, args))
                 for (name, args), cost in zip(real_steps, self.step_costs(real_steps))]
        plan = Plan(tuple(steps), unit_cost=not uses_costs, planner=self.describe(), statistics=self.statistics())
        return StreamSolution(SOLVED, plan, plan.statistics, [], list(self.records), self.stream_statistics())

    def function_value(self, name: str, args: tuple[str, ...]) -> float:
        """A cost function's value for real objects (the stream code's), or the problem's number."""
        if name in self.task.code.functions:
            return self.ev.function_value(name, tuple(self.ev.values[a] for a in args))
        return self._numeric.get((name, *args), 0)

    def failure(self, status: str, unsolvable_optimistically: bool = False) -> StreamSolution:
        from .explain import explain

        sentences = explain(self, status, unsolvable_optimistically)
        return StreamSolution(status, None, self.statistics(), sentences, list(self.records), self.stream_statistics())

    def describe(self) -> str:
        return f"{self.options.algorithm}[{self.options.planner.label}]"

    def statistics(self) -> dict:
        return {
            "algorithm": self.options.algorithm,
            "planner": self.options.planner.label,
            "seed": self.options.seed,
            "samples": self.ev.samples,
            "skeletons": self.skeleton_count,
            "planner_calls": self.planner_calls,
            "complexity_limit": self.limit if math.isfinite(self.limit) else "none",
            "objects": len(self.ev.values.real_names()),
            "certified_facts": len(self.ev.facts) - len(self.task.init),
            "time": time.perf_counter() - self.started,
            "search_time": self.search_time,
            "ground_time": self.ground_time,
            "sample_time": self.ev.sample_time,
        }

    def stream_statistics(self) -> dict:
        return {name: {"calls": s.calls, "successes": s.successes, "outputs": s.outputs, "time": s.time}
                for name, s in self.ev.stats.items()}


def substitute(steps, mapping: dict, keep_placeholders: bool = False):
    """The steps with each placeholder replaced by its value in the state the step is taken in
    (`bound`); None if one is left (unless `keep_placeholders`)."""
    out = []
    for k, (name, args) in enumerate(steps):
        real = tuple(value.name if (value := bound(mapping, a, k)) is not None else a for a in args)
        if not keep_placeholders and any(a.startswith("#") for a in real):
            return None
        out.append((name, real))
    return out


def _step_values(ev: Evaluations, args) -> dict | None:
    """The JSON form of the step's values, each with the stream calls that made it (the first one
    flat, any others under "also"): what validation needs to rebuild their certified facts."""
    out = {}
    for a in args:
        obj = ev.values.get(a)
        if obj is None or obj.value is None or (isinstance(obj.value, str) and obj.value == a):
            continue
        entry = {"value": to_json(obj.value)}
        origins = ev.origins.get(a, [])
        if origins:
            entry.update(_origin_json(origins[0]))
        if len(origins) > 1:
            entry["also"] = [_origin_json(o) for o in origins[1:]]
        out[a] = entry
    return out or None


def _origin_json(origin) -> dict:
    return {"stream": origin.stream, "inputs": list(origin.inputs), "output": origin.output, "call": origin.call}
