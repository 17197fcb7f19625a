"""One call of the inner symbolic planner: a set of facts -> a PDDL task -> ground -> search -> steps.

The facts (real, and optimistic ones with placeholder objects) become the problem's :init;
every object a fact names is an object of the problem. Cost functions get their values:
computed by the stream code where every input is real, the function's optimistic value
where one is a placeholder. Costs are scaled to integers (COST_SCALE) because the searches'
heuristics work on integers; plans report the real, unscaled costs.
"""
from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, replace

from ..lang.model import Atom, FunctionTerm, NumericInit, Problem, TypedName, function_terms, is_variable
from ..search.limits import OutOfTime
from ..search.result import Status
from .closure import Optimistic
from .evaluate import cost_expression
from .facts import FactIndex, join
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
    return ProblemBuilder(ev).build(closure, domain, goal)


class ProblemBuilder:
    """Each iteration's problem from its closure, keeping what does not change between
    iterations: one Atom per fact, one typed object per name, one cost value
    per function term. A cost is computed only for the terms an action can read
    (`cost_arguments`), not for every binding of the function's :domain: with n objects, every
    configuration pair."""

    def __init__(self, ev: Evaluations):
        self.ev = ev
        self.atoms: dict[tuple, Atom] = {}
        self.objects: dict[str, TypedName] = {}
        self.costs: dict[tuple, NumericInit] = {}

    def build(self, closure: Optimistic, domain=None, goal=None) -> Problem:
        ev, atoms = self.ev, self.atoms
        task = ev.task
        domain = domain or task.domain
        constants = {c.name for c in domain.constants}
        facts = sorted(closure.facts.facts)      # sorted: the same facts give the same task
        init = []
        for fact in facts:
            atom = atoms.get(fact)
            if atom is None:
                atom = atoms[fact] = Atom(fact[0], fact[1:])
            init.append(atom)
        # the real values, then the placeholders in the order the facts name them
        names = dict.fromkeys(ev.values.real_names())
        names.update(dict.fromkeys(itertools.chain.from_iterable(atom.args for atom in init)))
        known = self.objects
        objects = tuple([known.get(n) or self._object(n) for n in names if n not in constants])
        numeric = [NumericInit(n.fluent, scaled_cost(n.value), n.loc) for n in task.problem.numeric_init]
        given = {(n.fluent.name, n.fluent.args) for n in task.problem.numeric_init}
        for f in task.streams.functions:
            # the task's own domain: a domain blocking failed fluent calls only adds guards
            # (`fluents.blocked_domain`) to the same cost terms
            for args in sorted(cost_arguments(f, task.domain, closure.facts, task.stream_predicates)):
                key = (f.name, args)
                if key not in given:
                    numeric.append(self.costs.get(key) or self._cost(f, args))
        problem = task.problem
        return replace(problem, objects=objects, init=tuple(init), numeric_init=tuple(numeric),
                       goal=problem.goal if goal is None else goal)

    def _object(self, name: str) -> TypedName:
        obj = self.objects.get(name)
        if obj is None:
            obj = self.objects[name] = TypedName(name, object_types(self.ev, name))
        return obj

    def _cost(self, f, args: tuple[str, ...]) -> NumericInit:
        key = (f.name, args)
        cost = self.costs.get(key)
        if cost is None:
            values = tuple(self.ev.values[a] for a in args)
            if any(v.optimistic for v in values):
                value = self.ev.task.code.functions[f.name].optimistic_cost
            else:
                value = self.ev.function_value(f.name, values)
            cost = self.costs[key] = NumericInit(FunctionTerm(f.name, args), scaled_cost(value))
        return cost


def cost_arguments(f, domain, facts: FactIndex, static: frozenset) -> set[tuple[str, ...]]:
    """The arguments of function f that the problem needs a value for: those of the actions'
    cost terms `(increase (total-cost) (f ...))` under the bindings their static preconditions
    (facts streams certify, which no action changes) allow, where f's :domain holds. The
    grounder drops an action whose cost has no value, and those static facts are all it needs
    true to exist, so no reachable action loses its cost. When f is read anywhere else (a
    precondition, a conditional effect, an axiom), or a term is not pinned by static
    preconditions, every binding of its :domain."""
    out: set[tuple[str, ...]] = set()
    for action in domain.actions:
        cost = cost_expression(action.effect)
        terms = [t for t in function_terms(cost) if t.name == f.name]
        if len(terms) != sum(1 for t in function_terms(action) if t.name == f.name):
            return _domain_arguments(f, facts)
        for term in terms:
            found = _term_arguments(term, action.precondition, facts, static)
            if found is None:
                return _domain_arguments(f, facts)
            out.update(found)
    if any(t.name == f.name for ax in domain.axioms for t in function_terms(ax)):
        return _domain_arguments(f, facts)
    slot = {p: i for i, p in enumerate(f.input_names)}
    checks = [(a.predicate, tuple(slot.get(x, x) for x in a.args)) for a in f.domain]
    return {args for args in out
            if all((p, *(args[x] if isinstance(x, int) else x for x in where)) in facts.facts
                   for p, where in checks)}


def _term_arguments(term: FunctionTerm, precondition, facts: FactIndex, static: frozenset):
    """The argument tuples of `term` where the precondition's static atoms that name its
    variables hold; None when they leave a variable of the term free."""
    from ..lang.nnf import Lit, NAnd, nnf

    formula = nnf(precondition)
    parts = formula.parts if isinstance(formula, NAnd) else (formula,)
    variables = {a for a in term.args if is_variable(a)}
    atoms = [p.atom for p in parts if isinstance(p, Lit) and p.positive and p.predicate in static
             and variables & set(p.atom.args)]
    if not variables <= {a for atom in atoms for a in atom.args}:
        return None
    if len(atoms) == 1 and len(set(atoms[0].args)) == len(atoms[0].args) and all(map(is_variable, atoms[0].args)):
        # one atom of distinct variables (a move's motion fact naming both configurations):
        # every fact of its predicate is a binding, read without a join
        args = atoms[0].args
        positions = [args.index(a) + 1 if is_variable(a) else None for a in term.args]
        return {tuple(fact[i] if i is not None else a for i, a in zip(positions, term.args))
                for fact in facts.of(atoms[0].predicate) if len(fact) == len(args) + 1}
    return {tuple(b.get(a, a) for a in term.args) for b in join(atoms, facts)}


def _domain_arguments(f, facts: FactIndex) -> set[tuple[str, ...]]:
    return {tuple(b[p] for p in f.input_names) for b in join(f.domain, facts)}


def scaled_cost(value) -> int:
    """A function value or a problem number as the symbolic search counts it (integers, x COST_SCALE)."""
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


_STOPPED = {Status.OUT_OF_TIME: OutOfTime, Status.OUT_OF_MEMORY: MemoryError, Status.INTERRUPTED: KeyboardInterrupt}


def plan(ev: Evaluations, closure: Optimistic, config: PlannerConfig, domain=None, goal=None,
         max_expansions: int | None = None, builder: ProblemBuilder | None = None) -> SymbolicResult:
    """Ground the task the facts of `closure` describe and search it with the configured planner
    (a greedy search gives up after `max_expansions`, when given); `builder`, the run's, keeps
    what earlier iterations built."""
    from ..ground import ground
    from ..search.run import solve

    problem = (builder or ProblemBuilder(ev)).build(closure, domain, goal)
    start = time.perf_counter()
    grounded = ground(domain or ev.task.domain, problem)
    ground_time = time.perf_counter() - start
    start = time.perf_counter()
    options = dict(config.options)
    if max_expansions is not None:
        options["max_expansions"] = max_expansions
    result = solve(grounded, config.planner, config.heuristics, **options)
    search_time = time.perf_counter() - start
    # solve() answers a deadline or an interruption that reaches it with a status (the classical
    # command keeps the best plan that way); here they are the run's, and a search they stopped
    # proves nothing: taken for a failed one it once ended an anytime run as "no cheaper plan"
    stopped = _STOPPED.get(result.status)
    if stopped is not None:
        raise stopped()
    sizes = (len(grounded.facts), len(grounded.actions), result.statistics.expanded)
    if result.plan is None:
        return SymbolicResult(None, result.status.value, ground_time, search_time, *sizes)
    steps = [(grounded.actions[a].name, grounded.actions[a].args) for a in result.plan]
    return SymbolicResult(steps, Status.SOLVED.value, ground_time, search_time, *sizes)
