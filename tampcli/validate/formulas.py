"""Truth of lifted formulas and values of numeric expressions in a state.

`holds` answers whether a formula is true under a binding of its variables; `satisfying`
finds every binding of some variables that makes it true (joining atoms against the fact
index rather than trying all objects), which quantifiers, derived predicates and
`forall`/`when` effects use. Both read the lifted model directly: nothing is grounded ahead.
"""
from __future__ import annotations

import itertools
import operator
from collections.abc import Iterator, Mapping

from ..lang.model import (
    OBJECT,
    And,
    Arithmetic,
    Atom,
    Comparison,
    Exists,
    Forall,
    FunctionTerm,
    Imply,
    Not,
    Number,
    Or,
    is_variable,
)
from ..streams.facts import FactIndex
from .world import World

Binding = dict[str, str]
Fluents = Mapping[tuple, float]   # (function, arg1, ..., argn) -> value

ANY = (OBJECT,)
COMPARE = {"<": operator.lt, "<=": operator.le, "=": operator.eq, ">=": operator.ge, ">": operator.gt}
ARITHMETIC = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv}


class UndefinedValue(Exception):
    """A numeric fluent read before anything gave it a value (PDDL leaves it undefined)."""

    def __init__(self, key: tuple):
        super().__init__(key)
        self.key = key


def fluent_key(term: FunctionTerm, b: Binding) -> tuple:
    return (term.name, *(b.get(a, a) for a in term.args))


def value(expr, fluents: Fluents, b: Binding) -> float:
    if isinstance(expr, Number):
        return expr.value
    if isinstance(expr, FunctionTerm):
        key = fluent_key(expr, b)
        try:
            return fluents[key]
        except KeyError:
            raise UndefinedValue(key) from None
    if isinstance(expr, Arithmetic):
        values = [value(e, fluents, b) for e in expr.operands]
        if len(values) == 1:
            return -values[0] if expr.op == "-" else values[0]
        result = values[0]
        for v in values[1:]:
            if expr.op == "/" and v == 0:
                raise ZeroDivisionError("division by zero in a numeric expression")
            result = ARITHMETIC[expr.op](result, v)
        return result
    raise TypeError(f"not a numeric expression: {expr!r}")


class Evaluator:
    def __init__(self, world: World):
        self.world = world
        # facts about formula nodes, by id; each entry keeps its node alive so the id stays its own
        self._free: dict[int, tuple] = {}
        self._atom_terms: dict[int, tuple] = {}
        self._generator: dict[int, tuple] = {}
        # atom occurrence id -> the facts it reads instead of the state; set by Axioms.closure
        self.delta: dict[int, FactIndex] = {}

    # ------------------------------------------------------------------ free variables

    @staticmethod
    def _memo(cache: dict, f, compute):
        entry = cache.get(id(f))
        if entry is None or entry[0] is not f:
            entry = cache[id(f)] = (f, compute(f))
        return entry[1]

    def free_variables(self, f) -> frozenset[str]:
        return self._memo(self._free, f, lambda g: frozenset(self._collect_free(g)))

    def _collect_free(self, f) -> set[str]:
        if isinstance(f, Atom):
            return {a for a in f.args if is_variable(a)}
        if isinstance(f, Not):
            return set(self.free_variables(f.formula))
        if isinstance(f, (And, Or)):
            return set().union(*(self.free_variables(p) for p in f.parts))
        if isinstance(f, Imply):
            return self.free_variables(f.condition) | self.free_variables(f.consequence)
        if isinstance(f, (Exists, Forall)):
            return set(self.free_variables(f.body)) - {p.name for p in f.params}
        if isinstance(f, Comparison):
            return _expr_vars(f.left) | _expr_vars(f.right)
        raise TypeError(f"not a formula: {f!r}")

    # ------------------------------------------------------------------ truth

    def holds(self, f, st: FactIndex, fl: Fluents, b: Binding) -> bool:
        if isinstance(f, Atom):
            if f.predicate == "=":
                return b.get(f.args[0], f.args[0]) == b.get(f.args[1], f.args[1])
            return (f.predicate, *(b.get(a, a) for a in f.args)) in self._source(f, st).facts
        if isinstance(f, Not):
            return not self.holds(f.formula, st, fl, b)
        if isinstance(f, And):
            return all(self.holds(p, st, fl, b) for p in f.parts)
        if isinstance(f, Or):
            return any(self.holds(p, st, fl, b) for p in f.parts)
        if isinstance(f, Imply):
            return not self.holds(f.condition, st, fl, b) or self.holds(f.consequence, st, fl, b)
        if isinstance(f, Exists):
            inner = _unbind(b, f.params)
            free = {p.name: p.types for p in f.params}
            return next(self.satisfying(f.body, st, fl, inner, free), None) is not None
        if isinstance(f, Forall):
            return self.counterexample(f, st, fl, b) is None
        if isinstance(f, Comparison):
            return COMPARE[f.op](value(f.left, fl, b), value(f.right, fl, b))
        raise TypeError(f"not a formula: {f!r}")

    def counterexample(self, f: Forall, st: FactIndex, fl: Fluents, b: Binding) -> Binding | None:
        """The first binding of the forall's variables under which its body is false, if any."""
        for inner in self.every_binding(f.params, _unbind(b, f.params)):
            if not self.holds(f.body, st, fl, inner):
                return inner
        return None

    def every_binding(self, params, b: Binding) -> Iterator[Binding]:
        """`b` extended by each combination of objects for `params` (TypedNames)."""
        names = [p.name for p in params]
        domains = [self.world.objects(p.types) for p in params]
        for combo in itertools.product(*domains):
            inner = dict(b)
            inner.update(zip(names, combo))
            yield inner

    # ------------------------------------------------------------------ satisfying bindings

    def satisfying(self, f, st: FactIndex, fl: Fluents, b: Binding,
                   free: dict[str, tuple[str, ...]]) -> Iterator[Binding]:
        """Every binding that extends `b` to all of `free` (var -> types) and makes `f` true,
        each once."""
        seen = set()
        order = list(free)
        for s in self._solutions(f, st, fl, b, free):
            missing = [v for v in order if v not in s]
            extended = (s,) if not missing else self._complete(s, missing, free)
            for full in extended:
                key = tuple(full[v] for v in order)
                if key not in seen:
                    seen.add(key)
                    yield full

    def _complete(self, b: Binding, missing, free) -> Iterator[Binding]:
        domains = [self.world.objects(free[v]) for v in missing]
        for combo in itertools.product(*domains):
            inner = dict(b)
            inner.update(zip(missing, combo))
            yield inner

    def _solutions(self, f, st, fl, b: Binding, free) -> Iterator[Binding]:
        """Bindings extending `b` to (at least) the variables of `free` that occur in `f`,
        under which `f` holds; possibly with repeats."""
        unbound = [v for v in self.free_variables(f) if v in free and v not in b]
        if not unbound:
            if self.holds(f, st, fl, b):
                yield b
            return
        if isinstance(f, Atom):
            yield from self._atom_solutions(f, st, b, free)
        elif isinstance(f, And):
            yield from self._conjunction(list(f.parts), st, fl, b, free)
        elif isinstance(f, Or):
            for part in f.parts:
                yield from self._solutions(part, st, fl, b, free)
        elif isinstance(f, Exists):
            names = {p.name for p in f.params}
            inner_free = {**free, **{p.name: p.types for p in f.params}}
            for s in self._solutions(f.body, st, fl, _unbind(b, f.params), inner_free):
                if not all(self.world.objects(p.types) for p in f.params if p.name not in s):
                    continue  # a quantified variable the body does not use still needs an object
                out = {k: v for k, v in s.items() if k not in names}
                out.update((k, b[k]) for k in names if k in b)  # what the quantifier shadowed
                yield out
        else:  # not, forall, imply, comparison: try each combination and test
            for inner in self._complete(b, unbound, free):
                if self.holds(f, st, fl, inner):
                    yield inner

    def _source(self, f: Atom, st: FactIndex) -> FactIndex:
        """The facts an atom occurrence reads: `st`, or only the newest facts during a
        semi-naive round of the derived-predicate fixpoint (see axioms.py)."""
        return self.delta.get(id(f), st) if self.delta else st

    def _atom_solutions(self, f: Atom, st: FactIndex, b: Binding, free) -> Iterator[Binding]:
        world = self.world
        if f.predicate == "=":
            left, right = (b.get(a, a) for a in f.args)
            if is_variable(left) and is_variable(right):  # both unbound: every object equals itself
                for obj in world.objects(free.get(left, ANY)):
                    if world.has_type(obj, free.get(right, ANY)):
                        yield {**b, left: obj, right: obj}
            else:
                var, obj = (left, right) if is_variable(left) else (right, left)
                if world.has_type(obj, free.get(var, ANY)):
                    yield {**b, var: obj}
            return
        terms = self._terms(f)
        args = tuple(b.get(t, t) for t, _ in terms)      # the unbound variables stay variables
        unbound = [(i, t, free.get(t)) for i, (t, var) in enumerate(terms, 1) if var and t not in b]
        fixed = [(i, a) for i, a in enumerate(args, 1) if not is_variable(a)]
        has_type = world.has_type
        for fact in self._source(f, st).matching(f.predicate, args):
            if len(fact) != len(terms) + 1:
                continue
            out = dict(b)
            for i, term, types in unbound:
                obj = fact[i]
                bound = out.get(term)
                if bound is None:
                    if types is not None and not has_type(obj, types):
                        break
                    out[term] = obj
                elif bound != obj:  # the same variable twice in the atom
                    break
            else:
                if all(fact[i] == a for i, a in fixed):
                    yield out

    def _terms(self, f: Atom) -> tuple[tuple[str, bool], ...]:
        return self._memo(self._atom_terms, f, lambda g: tuple((a, is_variable(a)) for a in g.args))

    def _estimate(self, f, st: FactIndex, b: Binding) -> int:
        """About how many bindings joining `f` first would try (atoms only; others count as many)."""
        if not isinstance(f, Atom) or f.predicate == "=":
            return 1 << 30 if not isinstance(f, Atom) else 1 << 29
        return len(self._source(f, st).matching(f.predicate, tuple(b.get(t, t) for t, _ in self._terms(f))))

    def _conjunction(self, parts: list, st, fl, b: Binding, free) -> Iterator[Binding]:
        if not parts:
            yield b
            return
        # test first what is fully bound (it prunes), then join the most selective atom, then the rest
        for i, part in enumerate(parts):
            if all(v in b or v not in free for v in self.free_variables(part)):
                if self.holds(part, st, fl, b):
                    yield from self._conjunction(parts[:i] + parts[i + 1:], st, fl, b, free)
                return
        generators = [i for i, p in enumerate(parts) if self._generates(p)]
        if generators:
            chosen = min(generators, key=lambda i: self._estimate(parts[i], st, b))
        else:
            chosen = 0
        rest = parts[:chosen] + parts[chosen + 1:]
        for s in self._solutions(parts[chosen], st, fl, b, free):
            yield from self._conjunction(rest, st, fl, s, free)

    def _generates(self, f) -> bool:
        """Whether `f` can bind variables by looking facts up (rather than trying every object)."""
        return self._memo(self._generator, f, self._can_generate)

    def _can_generate(self, f) -> bool:
        if isinstance(f, Atom):
            return True
        if isinstance(f, Or):
            return all(self._generates(p) for p in f.parts)
        if isinstance(f, And):
            return any(self._generates(p) for p in f.parts)
        if isinstance(f, Exists):
            return self._generates(f.body)
        return False


def substitute(f, b: Binding):
    """`f` with its free variables replaced as `b` says (by objects, or by other variables)."""
    if isinstance(f, Atom):
        return Atom(f.predicate, tuple(b.get(a, a) for a in f.args))
    if isinstance(f, Not):
        return Not(substitute(f.formula, b))
    if isinstance(f, (And, Or)):
        return type(f)(tuple(substitute(p, b) for p in f.parts))
    if isinstance(f, Imply):
        return Imply(substitute(f.condition, b), substitute(f.consequence, b))
    if isinstance(f, (Exists, Forall)):
        inner = {k: v for k, v in b.items() if k not in {p.name for p in f.params}}
        return type(f)(f.params, substitute(f.body, inner))
    if isinstance(f, Comparison):
        return Comparison(f.op, substitute_expression(f.left, b), substitute_expression(f.right, b))
    return f


def substitute_expression(e, b: Binding):
    if isinstance(e, FunctionTerm):
        return FunctionTerm(e.name, tuple(b.get(a, a) for a in e.args))
    if isinstance(e, Arithmetic):
        return Arithmetic(e.op, tuple(substitute_expression(x, b) for x in e.operands))
    return e


def _unbind(b: Binding, params) -> Binding:
    """`b` without the variables a quantifier rebinds (a nested `?x` shadows an outer one)."""
    if any(p.name in b for p in params):
        return {k: v for k, v in b.items() if k not in {p.name for p in params}}
    return b


def _expr_vars(expr) -> set[str]:
    if isinstance(expr, FunctionTerm):
        return {a for a in expr.args if is_variable(a)}
    if isinstance(expr, Arithmetic):
        return set().union(*(_expr_vars(e) for e in expr.operands))
    return set()
