"""Lifted evaluation of a plan, with the stream facts each step relies on (the plan's preimage).

The grounder folds static facts away, so a ground plan does not say which certified facts
made its steps applicable. This evaluator replays a plan on the lifted domain and answers,
for every precondition, goal and effect condition, which facts of stream predicates it
needed to be true: `support(formula, binding, state, wanted)` is None when the formula does
not have the truth value `wanted`, and otherwise the smallest set it found of stream facts
that give it that value. A fact that has to be false needs nothing certified (stream facts
only ever become true), so supports only ever hold facts that must be true - among them the
tests behind `(forall (?b ?p) (imply (at-pose ?b ?p) (cfree ...)))` and behind a negated
derived predicate such as `(not (unsafe ?p))`.

Formulas are read in negation normal form (`lang.nnf`, the grounder's too). Quantifiers do
not try every object: `exists` joins the atoms its body needs true, `forall` the atoms its
body's disjunction needs false (the guards of an `imply`; since nested disjunctions are
merged, every atom of `(imply (and a b) c)`'s condition is one), and only the variables left
unbound run over the objects of their type.
"""
from __future__ import annotations

import itertools
import operator
from dataclasses import dataclass, field
from typing import Callable

from ..lang.model import (
    OBJECT, AndEffect, Arithmetic, Atom, Comparison, Domain, ForallEffect, FunctionTerm, Not, Number,
    NumericEffect, WhenEffect, is_variable,
)
from ..lang.nnf import Lit, NAnd, NCompare, NOr, NQuant, literal_predicates, nnf
from .facts import Fact, FactIndex, fact_of, join

EMPTY: frozenset = frozenset()
_COMPARE = {"<": operator.lt, "<=": operator.le, "=": operator.eq, ">=": operator.ge, ">": operator.gt}
_ARITH = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv}


def _top(node, kind) -> tuple:
    return node.parts if isinstance(node, kind) else (node,)


# --------------------------------------------------------------------------- the world and states

@dataclass
class World:
    """What does not change along a plan: objects, static facts, which predicates streams certify."""
    objects: dict[str, tuple[str, ...]]                 # name -> types
    static: FactIndex
    stream_predicates: frozenset[str]
    fluent_predicates: frozenset[str]                   # changed by actions: read from the state
    functions: dict[tuple, float] = field(default_factory=dict)    # static numeric values
    type_parents: dict[str, set[str]] = field(default_factory=dict)
    # facts of predicates that fluent streams certify hold only in some states: `fluent_fact`
    # decides one in a state, `fluent_candidates` lists those of a predicate that may hold
    # (None: such facts are read from `static`, as in optimistic planning)
    fluent_stream_predicates: frozenset[str] = frozenset()
    fluent_fact: Callable[[Fact, "State"], bool] | None = None
    fluent_candidates: Callable[[str], list[Fact]] | None = None
    _of_type: dict = field(default_factory=dict, repr=False)

    def objects_of(self, types: tuple[str, ...]) -> list[str]:
        key = tuple(types)
        cached = self._of_type.get(key)
        if cached is None:
            wanted = set(types)
            cached = self._of_type[key] = sorted(
                name for name, ts in self.objects.items()
                if OBJECT in wanted or any(self._is_a(t, wanted) for t in ts))
        return cached

    def _is_a(self, t: str, wanted: set[str]) -> bool:
        seen, todo = set(), [t]
        while todo:
            x = todo.pop()
            if x in wanted:
                return True
            if x not in seen:
                seen.add(x)
                todo.extend(self.type_parents.get(x, ()))
        return False


class State:
    """The basic facts of one state; the derived facts they imply, found as they are asked for.

    A plan step asks about a few derived facts (`(unsafe-pose o p)` for its own o and p), while
    the state implies them for every object and value: so each is decided when first asked
    (and remembered), and the whole set is computed only for a join that needs to list the
    facts of a derived predicate, or for a recursive one."""

    def __init__(self, basic: frozenset[Fact], evaluator: Evaluator | None = None):
        self.basic = basic
        self.basic_index = FactIndex(basic)
        self._evaluator = evaluator
        self._derived: FactIndex | None = None if evaluator is not None else FactIndex()
        self.answers: dict[Fact, bool] = {}       # derived facts decided one by one

    @property
    def derived(self) -> FactIndex:
        """Every derived fact of the state."""
        if self._derived is None:
            self._derived = self._evaluator.all_derived(self)
        return self._derived

    @property
    def derived_known(self) -> bool:
        return self._derived is not None


class _View:
    """One index over static, basic and derived facts, for joins."""

    __slots__ = ("ev", "state")

    def __init__(self, ev: Evaluator, state: State):
        self.ev, self.state = ev, state

    def of(self, predicate: str) -> list[Fact]:
        ev = self.ev
        if predicate in ev.derived:
            return self.state.derived.of(predicate)
        if predicate in ev.world.fluent_predicates:
            return self.state.basic_index.of(predicate)
        w = ev.world
        if predicate in w.fluent_stream_predicates and w.fluent_fact is not None:
            return [f for f in w.fluent_candidates(predicate) if w.fluent_fact(f, self.state)]
        return w.static.of(predicate)

    def matching(self, predicate: str, args) -> list[Fact]:
        """`join`'s lookup: every fact of `predicate`, not narrowed by `args` as FactIndex's is."""
        return self.of(predicate)


# --------------------------------------------------------------------------- the evaluator

class Evaluator:
    def __init__(self, domain: Domain, world: World):
        self.domain, self.world = domain, world
        self.derived = frozenset(a.predicate for a in domain.axioms)
        self.axioms: dict[str, list[tuple[tuple, object]]] = {}      # head -> [(params, NNF body)]
        for a in domain.axioms:
            self.axioms.setdefault(a.predicate, []).append((a.params, nnf(a.body)))
        self._strata = self._stratify()
        self._recursive = self._recursive_predicates()
        self._nnf: dict[int, object] = {}

    def nnf_of(self, formula):
        key = id(formula)
        node = self._nnf.get(key)
        if node is None:
            node = self._nnf[key] = (formula, nnf(formula))
        return node[1]

    # ------------------------------------------------------------------ states
    def state(self, basic) -> State:
        """A state; its derived facts are found when asked for (`derived_holds`)."""
        return State(frozenset(basic), self)

    def all_derived(self, st: State) -> FactIndex:
        """Every derived fact of a state: stratum by stratum, each to a fixpoint."""
        derived = FactIndex()
        st._derived = derived             # the fixpoint reads the facts found so far
        view = _View(self, st)
        for stratum in self._strata:
            changed = True
            while changed:
                changed = False
                for pred in stratum:
                    for params, body in self.axioms[pred]:
                        variables, core = _lift_exists(params, body)
                        # a body `(or A B)` is the rules A and B: each joins on its own atoms,
                        # where the whole disjunction has none to join on
                        for part in _top(core, NOr):
                            for b in self._candidates(part, {}, variables, st, view, positive=True):
                                if self.holds(part, b, st):
                                    fact = (pred, *[b[p.name] for p in params])
                                    if derived.add(fact):
                                        changed = True
        return derived

    def derived_holds(self, fact: Fact, st: State) -> bool:
        """Whether a derived fact holds in st: one of its axioms' bodies with the head bound."""
        if st.derived_known or fact[0] in self._recursive:
            return fact in st.derived
        answer = st.answers.get(fact)
        if answer is None:
            answer = st.answers[fact] = any(
                self._body_holds(params, body, fact, st) for params, body in self.axioms[fact[0]])
        return answer

    def _body_holds(self, params, body, fact: Fact, st: State) -> bool:
        objects = self.world.objects
        for p, value in zip(params, fact[1:]):
            if OBJECT not in p.types and value in objects and value not in self.world.objects_of(p.types):
                return False
        return self.holds(body, dict(zip((p.name for p in params), fact[1:])), st)

    def _recursive_predicates(self) -> frozenset[str]:
        """Derived predicates that depend on themselves: decided only by the whole fixpoint."""
        from ..ground.stratify import strongly_connected

        uses = {p: {q for _, body in rules for q, _ in literal_predicates(body) if q in self.axioms}
                for p, rules in self.axioms.items()}
        return frozenset(p for component in strongly_connected(sorted(uses), uses) for p in component
                         if len(component) > 1 or p in uses[p])

    def _stratify(self) -> list[list[str]]:
        level = {p: 0 for p in self.axioms}
        for _ in range(len(level) + 1):
            changed = False
            for p, rules in self.axioms.items():
                for _, body in rules:
                    for q, negative in literal_predicates(body):
                        if q in level:
                            need = level[q] + (1 if negative else 0)
                            if need > level[p]:
                                level[p] = need
                                changed = True
            if not changed:
                break
        return [[p for p in level if level[p] == k] for k in range(max(level.values(), default=-1) + 1)]

    # ------------------------------------------------------------------ truth
    def fact_holds(self, fact: Fact, st: State) -> bool:
        pred = fact[0]
        if pred == "=":
            return fact[1] == fact[2]
        if pred in self.derived:
            return self.derived_holds(fact, st)
        w = self.world
        if pred in w.fluent_predicates:
            return fact in st.basic
        if pred in w.fluent_stream_predicates and w.fluent_fact is not None:
            return w.fluent_fact(fact, st)
        return fact in w.static

    def holds(self, node, b: dict, st: State) -> bool:
        t = type(node)
        if t is Lit:
            return self.fact_holds(fact_of(node.atom, b), st) == node.positive
        if t is NAnd:
            return all(self.holds(p, b, st) for p in node.parts)
        if t is NOr:
            return any(self.holds(p, b, st) for p in node.parts)
        if t is NQuant:
            view = _View(self, st)
            candidates = self._candidates(node.body, b, node.params, st, view, positive=not node.universal)
            if node.universal:
                return all(self.holds(node.body, c, st) for c in candidates)
            return any(self.holds(node.body, c, st) for c in candidates)
        if t is NCompare:
            return self._compare(node.comparison, b) == node.positive
        raise TypeError(node)

    def _compare(self, c: Comparison, b: dict) -> bool:
        try:
            return _COMPARE[c.op](self._number(c.left, b), self._number(c.right, b))
        except KeyError:
            return False

    def _number(self, expr, b: dict) -> float:
        return evaluate_cost(expr, b, lambda name, args: self.world.functions[(name, *args)])

    def _candidates(self, body, b: dict, params, st: State, view: _View, positive: bool):
        """Bindings of `params` (extending b) that can matter: those making the guard atoms true.

        positive: the guards are the positive literals of body's top conjunction (exists);
        else the negative literals of its top disjunction (forall)."""
        lits = _top(body, NAnd if positive else NOr)
        guards = [lit.atom for lit in lits if type(lit) is Lit and lit.positive == positive
                  and lit.atom.predicate != "="]
        names = [p.name for p in params]
        inner = {k: v for k, v in b.items() if k not in names}    # quantified variables shadow outer ones
        for g in join(guards, view, inner, contains=lambda f: self.fact_holds(f, st)):
            free = [p for p in params if p.name not in g]
            if not free:
                yield g
                continue
            pools = [self.world.objects_of(p.types) for p in free]
            for combo in itertools.product(*pools):
                out = dict(g)
                out.update(zip((p.name for p in free), combo))
                yield out

    # ------------------------------------------------------------------ support
    def support(self, node, b: dict, st: State, wanted: bool = True, _visiting=None) -> frozenset | None:
        visiting = _visiting if _visiting is not None else set()
        t = type(node)
        if t is Lit:
            fact = fact_of(node.atom, b)
            need = wanted if node.positive else not wanted
            if self.fact_holds(fact, st) != need:
                return None
            pred = fact[0]
            if pred in self.derived:
                return self._derived_support(fact, st, need, visiting)
            if need and pred in self.world.stream_predicates:
                return frozenset((fact,))
            return EMPTY
        if t is NCompare:
            return EMPTY if (self._compare(node.comparison, b) == node.positive) == wanted else None
        if t is NAnd or t is NOr:
            every = (t is NAnd) == wanted          # all parts must have the wanted value
            if every:
                out = set()
                for p in node.parts:
                    s = self.support(p, b, st, wanted, visiting)
                    if s is None:
                        return None
                    out |= s
                return frozenset(out)
            return _smallest(self.support(p, b, st, wanted, visiting) for p in node.parts)
        if t is NQuant:
            view = _View(self, st)
            candidates = self._candidates(node.body, b, node.params, st, view, positive=not node.universal)
            if node.universal == wanted:         # the body must have the wanted value for every binding
                out = set()
                for c in candidates:
                    s = self.support(node.body, c, st, wanted, visiting)
                    if s is None:
                        return None
                    out |= s
                return frozenset(out)
            return _smallest(self.support(node.body, c, st, wanted, visiting) for c in candidates)
        raise TypeError(node)

    def _derived_support(self, fact: Fact, st: State, need: bool, visiting: set) -> frozenset | None:
        if fact in visiting:
            return None if need else EMPTY
        visiting.add(fact)
        try:
            supports = []
            for params, body in self.axioms[fact[0]]:
                b = dict(zip((p.name for p in params), fact[1:]))
                supports.append(self.support(body, b, st, need, visiting))
            if need:
                return _smallest(supports)
            if any(s is None for s in supports):
                return None
            return frozenset().union(*supports)
        finally:
            visiting.discard(fact)

    # ------------------------------------------------------------------ effects
    def apply(self, effect, b: dict, st: State, support: set) -> tuple[set, set]:
        """(adds, deletes) of an effect in state st; the supports of its conditions join `support`."""
        adds, deletes = set(), set()
        self._effect(effect, b, st, adds, deletes, support)
        return adds, deletes

    def _effect(self, e, b, st, adds, deletes, support):
        if isinstance(e, Atom):
            adds.add(fact_of(e, b))
        elif isinstance(e, Not):
            deletes.add(fact_of(e.formula, b))
        elif isinstance(e, AndEffect):
            for part in e.parts:
                self._effect(part, b, st, adds, deletes, support)
        elif isinstance(e, ForallEffect):
            pools = [self.world.objects_of(p.types) for p in e.params]
            for combo in itertools.product(*pools):
                inner = dict(b)
                inner.update(zip((p.name for p in e.params), combo))
                self._effect(e.body, inner, st, adds, deletes, support)
        elif isinstance(e, WhenEffect):
            node = self.nnf_of(e.condition)
            value = self.holds(node, b, st)
            s = self.support(node, b, st, value)
            if s:
                support.update(s)
            if value:
                self._effect(e.body, b, st, adds, deletes, support)
        elif isinstance(e, NumericEffect):
            pass   # costs are computed by `cost_of`


def _lift_exists(params: tuple, body) -> tuple[tuple, object]:
    """`head(x) <- exists y: B` as the variables (x, y) of B: one join instead of a loop over x."""
    while type(body) is NQuant and not body.universal:
        inner = {p.name for p in body.params}
        params = tuple(p for p in params if p.name not in inner) + tuple(body.params)
        body = body.body
    return params, body


def _smallest(supports) -> frozenset | None:
    best = None
    for s in supports:
        if s is not None and (best is None or len(s) < len(best)):
            best = s
            if not best:
                break
    return best


def cost_expression(effect):
    """The `(increase (total-cost) X)` expression of an effect, or None."""
    if isinstance(effect, NumericEffect):
        return effect.value if effect.fluent.name == "total-cost" and effect.op == "increase" else None
    if isinstance(effect, AndEffect):
        for part in effect.parts:
            found = cost_expression(part)
            if found is not None:
                return found
    return None


def evaluate_cost(expr, b: dict, value_of: Callable[[str, tuple[str, ...]], float]) -> float:
    """A numeric expression's value (a cost, a comparison's side); `value_of(function, args)`
    gives function values."""
    if isinstance(expr, Number):
        return expr.value
    if isinstance(expr, FunctionTerm):
        return value_of(expr.name, tuple(b.get(a, a) for a in expr.args))
    if isinstance(expr, Arithmetic):
        values = [evaluate_cost(e, b, value_of) for e in expr.operands]
        if len(values) == 1:
            return -values[0]
        out = values[0]
        for v in values[1:]:
            out = _ARITH[expr.op](out, v)
        return out
    raise TypeError(expr)


def is_ground(args) -> bool:
    return not any(is_variable(a) for a in args)
