"""Matching conjunctions of normalised literals against a state, for the lifted HTN planner.

A state is an int bitset over ground atoms, numbered as they are first met (`Matcher.bit`).
A conjunction (tampcli.ground.normalize's normal form: literals, equality, static `@type:`
literals, constants) is compiled once per set of bound variables into steps: tests of literals
whose terms are bound, as soon as they are, and enumerations of the others, anchored ones
first, static before fluent before derived, type literals last. `Matcher.solutions` extends a
binding lazily by those steps; derived predicates are evaluated on demand from their rules.
"""
from __future__ import annotations

import time

from ..ground.normalize import EQUALITY, TYPE_PREFIX
from ..lang.errors import UnsupportedError
from ..lang.model import is_variable

# step kinds of a compiled conjunction: tests of a literal whose terms are bound, then enumerations
FLUENT, NOT_FLUENT, STATIC, NOT_STATIC, EQ, NEQ, DERIVED, NOT_DERIVED, ENUM_STATIC, ENUM_FLUENT, ENUM_DERIVED = range(11)

class OutOfTime(Exception):
    """The deadline passed inside a match."""


class Matcher:
    """Matching conjunctions of normalised literals against a state: the facts it has seen,
    numbered, and the static facts indexed by whichever argument positions a query binds."""

    def __init__(self, norm):
        self.norm = norm
        self.static = {p: set(rows) for p, rows in norm.static_facts.items()}
        self.static_index: dict[tuple, dict] = {}
        self.ids: dict[tuple, int] = {}                    # (predicate, args) -> bit
        self.fluent_index: dict[tuple, dict] = {}          # (predicate, positions) -> values -> [(args, bit)]
        self.indexes_of: dict[str, list] = {}              # predicate -> its fluent indexes [(positions, index)]
        self.of_predicate: dict[str, list] = {}            # predicate -> [(args, bit)]
        self.mask_of: dict[str, int] = {}                  # predicate -> the bits of its atoms
        self.axioms: dict[str, list] = {}
        for ax in norm.axioms:
            self.axioms.setdefault(ax.predicate, []).append(ax)
        self._reject_recursive_axioms()
        self.compiled: dict[tuple, tuple] = {}
        self.work, self.deadline = 0, None

    def _reject_recursive_axioms(self):
        uses = {p: dict.fromkeys(lit.predicate for ax in rules for lit in ax.body if lit.predicate in self.axioms)
                for p, rules in self.axioms.items()}
        done: set[str] = set()

        def visit(p, path):
            if p in path:
                raise UnsupportedError(f"the lifted planner does not evaluate recursive derived predicates "
                                       f"('{p}'); use a grounded planner (htn-dfs)")
            if p not in done:
                for q in uses[p]:
                    visit(q, path | {p})
                done.add(p)
        for p in uses:
            visit(p, frozenset())

    def bit(self, predicate: str, args: tuple) -> int:
        """The atom's bit, numbering it (and indexing it) when it is new."""
        key = (predicate, args)
        b = self.ids.get(key)
        if b is None:
            b = self.ids[key] = len(self.ids)
            self.of_predicate.setdefault(predicate, []).append((args, b))
            self.mask_of[predicate] = self.mask_of.get(predicate, 0) | 1 << b
            for positions, index in self.indexes_of.get(predicate, ()):
                index.setdefault(tuple([args[i] for i in positions]), []).append((args, b))
        return b

    def _index(self, table: dict, rows, predicate: str, positions: tuple) -> dict:
        index = table.get((predicate, positions))
        if index is None:
            index = table[(predicate, positions)] = {}
            if table is self.fluent_index:
                self.indexes_of.setdefault(predicate, []).append((positions, index))
            for row in rows:
                args = row[0] if table is self.fluent_index else row
                index.setdefault(tuple([args[i] for i in positions]), []).append(row)
        return index

    def compile(self, literals: tuple, bound) -> tuple:
        """The literals as steps, in an order where each binds what the later ones test: checks as
        soon as their terms are bound, then literals that share a bound term, type literals last."""
        bound = frozenset(bound)
        steps = self.compiled.get((literals, bound))
        if steps is not None:
            return steps
        key, bound, steps = (literals, bound), set(bound), []
        # per literal: its variables, whether it only tests, whether a constant anchors it, its kind
        todo = []
        for lit in dict.fromkeys(literals):
            variables = {t for t in lit.args if is_variable(t)}
            p = lit.predicate
            kind = 3 if p in self.axioms else 1 if self.norm.is_static(p) else 2
            todo.append((lit, variables, lit.negated or p == EQUALITY, not all(map(is_variable, lit.args)),
                         kind + (10 if p.startswith(TYPE_PREFIX) else 0)))

        def cost(entry):
            _, variables, tests, has_constant, kind = entry
            free = variables - bound
            if not free:
                return 0
            if tests:
                return None                       # tested only once its terms are bound
            return (0 if has_constant or len(free) < len(variables) else 4) + kind
        costs = [cost(entry) for entry in todo]
        while todo:
            ready = [(c, k) for k, c in enumerate(costs) if c is not None]
            if not ready:
                raise UnsupportedError(f"a condition tests {todo[0][0]} with a variable nothing binds")
            k = min(ready)[1]
            lit, variables, *_ = todo.pop(k)
            del costs[k]
            steps.append(self._step(lit, bound))
            new = variables - bound
            if new:     # only a literal that shares a variable just bound costs otherwise now
                bound |= new
                costs = [cost(entry) if new & entry[1] else c for entry, c in zip(todo, costs)]
        steps = self.compiled[key] = tuple(steps)
        return steps

    def _step(self, lit, bound: set) -> tuple:
        """(kind, predicate, terms, bound positions, the table it reads, the positions it binds)."""
        p, terms = lit.predicate, lit.args
        positions = tuple(i for i, t in enumerate(terms) if not is_variable(t) or t in bound)
        free = tuple((i, t) for i, t in enumerate(terms) if i not in positions)
        static = self.norm.is_static(p) and p not in self.axioms
        if p == EQUALITY:
            kind, table = NEQ if lit.negated else EQ, None
        elif free:
            kind = ENUM_DERIVED if p in self.axioms else ENUM_STATIC if static else ENUM_FLUENT
            table = (None if p in self.axioms else self._index(self.static_index, self.norm.static_facts.get(p, ()),
                                                               p, positions) if static
                     else self._index(self.fluent_index, self.of_predicate.get(p, ()), p, positions))
        elif p in self.axioms:
            kind, table = NOT_DERIVED if lit.negated else DERIVED, None
        elif static:
            kind, table = NOT_STATIC if lit.negated else STATIC, self.static.get(p, frozenset())
        else:
            kind, table = NOT_FLUENT if lit.negated else FLUENT, None
        return kind, p, terms, positions, table, free

    def checked(self, steps: tuple, binding: dict, state: int, k: int = 0) -> int:
        """The index of the first enumeration from steps[k] on (len(steps): none) after the
        checks before it, which hold in `state` under `binding`; -1 where one fails."""
        get, ids, n = binding.get, self.ids, len(steps)
        while k < n:
            kind, predicate, terms, positions, table, free = steps[k]
            if kind >= ENUM_STATIC:
                return k
            args = tuple([get(t, t) for t in terms])
            if kind <= NOT_FLUENT:
                b = ids.get((predicate, args))
                if (b is not None and state >> b & 1) != (kind == FLUENT):
                    return -1
            elif kind <= NOT_STATIC:
                if (args in table) != (kind == STATIC):
                    return -1
            elif kind <= NEQ:
                if (args[0] == args[1]) != (kind == EQ):
                    return -1
            elif (next(self.derive(predicate, args, tuple(range(len(args))), state), None) is None) == (kind == DERIVED):
                return -1
            k += 1
        return n

    def first(self, steps: tuple, binding: dict, state: int) -> dict | None:
        """The first extension of `binding` under which the steps hold, or None."""
        k = self.checked(steps, binding, state)
        if k == len(steps):
            return binding
        return None if k < 0 else next(self.solutions(steps, binding, state, k), None)

    def solutions(self, steps: tuple, binding: dict, state: int, k: int = 0):
        """Every extension of `binding` under which steps[k:] hold in `state`."""
        k = self.checked(steps, binding, state, k)
        if k < 0:
            return
        if k == len(steps):
            yield binding
            return
        get = binding.get
        kind, predicate, terms, positions, table, free = steps[k]
        values = tuple([get(terms[i], terms[i]) for i in positions])
        if kind == ENUM_DERIVED:
            rows = self.derive(predicate, values, positions, state)
        elif kind == ENUM_STATIC:
            rows = table.get(values, ())
        else:   # (an atom numbered while this waits is not in `state`: the list may grow meanwhile)
            rows = (args for args, b in table.get(values, ()) if state >> b & 1)
        for args in rows:
            self.work += 1
            if not self.work & 4095 and self.deadline is not None and time.monotonic() > self.deadline:
                raise OutOfTime   # one match can be long (a product of parameters, none of them good)
            extended = dict(binding)
            for i, t in free:
                if extended.setdefault(t, args[i]) != args[i]:
                    break
            else:
                yield from self.solutions(steps, extended, state, k + 1)

    def derive(self, predicate, values, positions, state):
        """Argument tuples of the derived atoms that hold, given the values at `positions`."""
        given = dict(zip(positions, values))
        for ax in self.axioms[predicate]:
            binding = {}
            for i, t in enumerate(ax.args):
                if i in given and (binding.setdefault(t, given[i]) if is_variable(t) else t) != given[i]:
                    break
            else:
                for b in self.solutions(self.compile(ax.body, binding), binding, state):
                    yield tuple([b.get(t, t) for t in ax.args])
