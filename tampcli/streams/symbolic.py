"""One call of the inner symbolic planner: a set of facts -> a PDDL task -> ground -> search -> steps.

The facts (real, and optimistic ones with placeholder objects) become the problem's :init;
every object a fact names is an object of the problem. Cost functions get their values:
computed by the stream code where every input is real, the function's optimistic value
where one is a placeholder. Costs are scaled to integers (COST_SCALE) because the searches'
heuristics work on integers; plans report the real, unscaled costs.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace

from ..lang.model import Atom, FunctionTerm, NumericInit, Problem, TypedName
from ..search.result import Status
from .closure import Optimistic
from .facts import join
from .instances import Evaluations

COST_SCALE = 1000


@dataclass(frozen=True)
class PlannerConfig:
    planner: str = "lazy-gbfs"
    heuristics: tuple[str, ...] = ("hff",)
    options: tuple[tuple[str, object], ...] = ()

    @property
    def label(self) -> str:
        return self.planner + (f"({', '.join(self.heuristics)})" if self.heuristics else "")


@dataclass
class SymbolicResult:
    steps: list[tuple[str, tuple[str, ...]]] | None
    status: str
    ground_time: float
    search_time: float
    facts: int = 0
    actions: int = 0
    expanded: int = 0


def build_problem(ev: Evaluations, closure: Optimistic, domain=None, goal=None) -> Problem:
    task = ev.task
    domain = domain or task.domain
    constants = {c.name for c in domain.constants}
    names: dict[str, None] = {}
    for name, obj in ev.values.by_name.items():
        if not obj.optimistic:
            names.setdefault(name)
    init = []
    for fact in sorted(closure.facts.facts):     # sorted: the same facts give the same task
        init.append(Atom(fact[0], fact[1:]))
        for arg in fact[1:]:
            names.setdefault(arg)
    objects = tuple(TypedName(n, object_types(ev, n)) for n in names if n not in constants)
    numeric = [NumericInit(n.fluent, _scaled(n.value), n.loc) for n in task.problem.numeric_init]
    given = {(n.fluent.name, n.fluent.args) for n in task.problem.numeric_init}
    for f in task.streams.functions:
        code = task.code.functions[f.name]
        for b in list(join(f.domain, closure.facts)):
            args = tuple(b[p] for p in f.input_names)
            if (f.name, args) in given:
                continue
            objects_ = tuple(ev.values[a] for a in args)
            if any(v.optimistic for v in objects_):
                value = code.optimistic_cost
            else:
                value = ev.function_value(f.name, objects_)
            numeric.append(NumericInit(FunctionTerm(f.name, args), _scaled(value)))
    problem = task.problem
    return replace(problem, objects=objects, init=tuple(init), numeric_init=tuple(numeric),
                   goal=problem.goal if goal is None else goal)


def _scaled(value) -> int:
    return int(round(float(value) * COST_SCALE))


def object_types(ev: Evaluations, name: str) -> tuple[str, ...]:
    """The declared types of a problem object, the declared output type of a value a stream made."""
    declared = ev.task.object_types.get(name)
    if declared is not None:
        return declared
    obj = ev.values.get(name)
    if obj is not None and obj.origin is not None:
        stream = ev.task.streams.stream(obj.origin.stream)
        if stream is not None and obj.origin.output < len(stream.outputs):
            return stream.outputs[obj.origin.output].types
    return ("object",)


def plan(ev: Evaluations, closure: Optimistic, config: PlannerConfig, domain=None, goal=None,
         max_expansions: int | None = None) -> SymbolicResult:
    """Ground the task the facts of `closure` describe and search it with the configured planner
    (a greedy search gives up after `max_expansions`, when given)."""
    from ..ground import ground
    from ..search.run import solve

    problem = build_problem(ev, closure, domain, goal)
    start = time.perf_counter()
    grounded = ground(domain or ev.task.domain, problem)
    ground_time = time.perf_counter() - start
    start = time.perf_counter()
    options = dict(config.options)
    if max_expansions is not None:
        options["max_expansions"] = max_expansions
    result = solve(grounded, config.planner, config.heuristics, **options)
    search_time = time.perf_counter() - start
    sizes = (len(grounded.facts), len(grounded.actions), result.statistics.expanded)
    if result.plan is None:
        return SymbolicResult(None, result.status.value, ground_time, search_time, *sizes)
    steps = [(grounded.actions[a].name, grounded.actions[a].args) for a in result.plan]
    return SymbolicResult(steps, Status.SOLVED.value, ground_time, search_time, *sizes)
