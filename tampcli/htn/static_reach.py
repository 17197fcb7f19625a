"""Whether a ground compound task can be decomposed at all, by static conditions: pruning for
the lifted HTN planner, in place of what grounding's relaxed reachability removes.

A method instance needs more than its own precondition: every action below it needs its static
literals (they hold in every state or never), and a fluent literal that no initial atom has and
only one effect adds needs that effect's action, and so its static literals too. Each method
gets that conjunction once (`_necessary`): its precondition's static literals, those of each
primitive subtask, and through a compound subtask with a single method that method's, down a few
levels, every other variable renamed apart (`methods`, once per task, when the planner first
meets it). A ground task none of whose methods' conjunctions has a solution with its arguments
can never be decomposed into applicable actions, and a network that holds it is not searched
(`feasible`, memoised per ground task).

This is what Entertainment needs: `(v_connect ?e1 ?e3)` is `(v_connect ?e1 ?e2)` then
`(direct_v_connect ?e2 ?e3)` for any equipment ?e2, and depth first builds every chain of
equipment before the first link is tried; a link between equipment that no cable joins
(no `conn_of`, `compatible` connectors) is now refused as the network is made.
"""
from __future__ import annotations

import itertools

from ..ground.normalize import EQUALITY, Literal
from ..lang.model import is_variable
from .lifted_methods import rename_apart, unify
from .method_action import ROOT_TASK

DEPTH = 4       # how far single methods and single achievers are followed down


class StaticReach:
    def __init__(self, schemas):
        self.schemas = schemas
        self.fresh = itertools.count()
        self.adders: dict[str, list] = {}          # predicate -> [(action, its add effect)]
        for variants in schemas.actions.values():
            for a in variants:
                for e in a.effects:
                    if not e.literal.negated:
                        self.adders.setdefault(e.literal.predicate, []).append((a, e))
        self.context: dict[str, frozenset] = {}
        self.needs: dict[tuple, list | None] = {}    # what _action_needs and a single method's _necessary found
        self.context = self._contexts()
        self.needs.clear()      # found without the contexts
        self.conditions: dict[str, list] = {}     # task -> [(head, compiled conjunction)] per method, when first asked
        self.known: dict[tuple, bool] = {}

    def methods(self, task: str) -> list:
        """The task's methods, each one's literals strengthened by what its static conditions bind of
        its own parameters (no new variables), and the task's conditions noted for `feasible`:
        once per task, when the planner first meets it."""
        methods = self.schemas.methods.get(task, [])
        if task in self.conditions:
            return methods
        conditions = self.conditions[task] = []
        for k, method in enumerate(methods):
            literals, head = self._necessary(method, 0), method.head
            if literals is None:
                continue
            matcher = self.schemas.matcher
            conditions.append((head, matcher.compile(_testable(literals, head), filter(is_variable, head))))
            own = set(filter(is_variable, (*head, *(t for lit in method.literals for x in lit for t in x.args))))
            extra = tuple(lit for lit in literals if set(filter(is_variable, lit.args)) <= own)
            if extra:
                methods[k] = method._replace(literals=tuple(tuple(dict.fromkeys(c + extra)) for c in method.literals))
        return methods

    def feasible(self, task: tuple) -> bool:
        """Whether some method of the ground compound task has its static conditions met."""
        known = self.known.get(task)
        if known is None:
            known = False
            matcher = self.schemas.matcher
            if task[0] not in self.conditions:
                self.methods(task[0])
            for head, steps in self.conditions[task[0]]:
                binding = unify(head, task[1])
                if binding is not None and matcher.first(steps, binding, 0) is not None:
                    known = True
                    break
            self.known[task] = known
        return known

    def _contexts(self) -> dict[str, frozenset]:
        """Each task's and action's context: the static literals over its parameters (`#i`: the
        i-th) that every method instance it is a subtask of needs, the greatest fixpoint down
        from the initial network (a name no method instance can hold has none)."""
        s = self.schemas
        occurrences = []       # (parent task, its head, the method's static literals over the subtask, subtask, terms)
        for task, methods in s.methods.items():
            for method in methods:
                own = self._necessary(method, DEPTH)
                if own is None:
                    continue
                for sub, terms in method.subtasks:
                    if sub in s.choices:
                        sub, terms = s.choices[sub][:2]
                    position = _positions(terms)
                    fixed = frozenset(filter(None, (_project(lit, position) for lit in own)))
                    occurrences.append((task, method.head, fixed, sub, position))
        context: dict[str, frozenset | None] = {name: None for *_, name, _ in occurrences}
        context[ROOT_TASK] = frozenset()
        changed = True
        while changed:
            changed = False
            found: dict[str, frozenset | None] = {}
            for task, head, fixed, sub, position in occurrences:
                if context.get(task) is None:
                    continue
                projected = fixed.union(filter(None, (_project(_placed(lit, head), position) for lit in context[task])))
                found[sub] = projected if found.get(sub) is None else found[sub] & projected
            for name, literals in found.items():
                if name != ROOT_TASK and context.get(name) != literals:
                    context[name] = literals
                    changed = True
        return {name: literals for name, literals in context.items() if literals}

    def _necessary(self, method, depth: int) -> list | None:
        """The method's necessary static literals over its terms (None: its own terms contradict)."""
        s = self.schemas
        subtasks, tests = method.subtasks, method.tests
        out = list(tests)
        for sub, terms in subtasks:
            if sub in s.choices:
                sub, terms = s.choices[sub][:2]
            variants = s.actions.get(sub)
            if variants is not None:
                if len(variants) == 1:
                    a = variants[0]
                    lent = self._rename(a.args, terms, self._action_needs(a, depth))
                    if lent is None:
                        return None
                    out += lent
            elif len(s.methods.get(sub, ())) == 1 and depth < DEPTH:
                inner = s.methods[sub][0]
                key = (sub, depth + 1)
                if key not in self.needs:
                    self.needs[key] = self._necessary(inner, depth + 1)
                needs = self.needs[key]
                lent = None if needs is None else self._rename(inner[1], terms, needs)
                if lent is None:
                    return None
                out += lent
        return out

    def _action_needs(self, a, depth: int) -> list:
        """The action's static literals, and what the single adder of each fluent literal of its
        precondition that no initial atom has needs (over the action's variables)."""
        key = (id(a), depth)
        if key not in self.needs:
            self.needs[key] = self._found_action_needs(a, depth)
        return self.needs[key]

    def _found_action_needs(self, a, depth: int) -> list:
        s = self.schemas
        out = [lit for lit in a.precondition if lit.predicate == EQUALITY or s.is_static(lit.predicate)]
        out += [_placed(lit, a.args) for lit in self.context.get(a.name, ())]
        if depth >= DEPTH:
            return out
        for lit in a.precondition:
            adders = self.adders.get(lit.predicate, ())
            if (lit.negated or s.is_static(lit.predicate) or lit.predicate == EQUALITY
                    or s.norm.init.get(lit.predicate) or len(adders) != 1):
                continue
            adder, effect = adders[0]
            if effect.params or effect.condition or adder is a:
                continue
            lent = self._rename(effect.literal.args, lit.args, self._action_needs(adder, depth + 1))
            if lent is not None:
                out += lent
        return out

    def _rename(self, schema_terms: tuple, terms: tuple, literals: list) -> tuple | None:
        """`literals` over `schema_terms` written over `terms`, other variables renamed apart."""
        return rename_apart(schema_terms, terms, literals, f"@s{next(self.fresh)}")


def _positions(terms: tuple) -> dict:
    """Each variable of `terms` and its first position (`#i`)."""
    position = {}
    for i, t in enumerate(terms):
        if is_variable(t):
            position.setdefault(t, f"#{i}")
    return position


def _project(lit: Literal, position: dict) -> Literal | None:
    """The literal over the positions of a subtask's terms (`_positions`), or None where it names
    another variable or none."""
    variables = [t for t in lit.args if is_variable(t)]
    if not variables or not all(t in position for t in variables):
        return None
    return Literal(lit.predicate, tuple(position.get(t, t) for t in lit.args), lit.negated)


def _placed(lit: Literal, terms: tuple) -> Literal:
    """A context literal (over `#i`) written over the terms."""
    return Literal(lit.predicate, tuple(terms[int(t[1:])] if t[:1] == "#" else t for t in lit.args), lit.negated)


def _testable(literals: list, head: tuple) -> tuple:
    """The literals without the negated ones and equalities whose variables no positive literal binds."""
    literals = list(dict.fromkeys(literals))
    bound = set(filter(is_variable, head))
    for lit in literals:
        if not lit.negated and lit.predicate != EQUALITY:
            bound.update(filter(is_variable, lit.args))
    return tuple(lit for lit in literals if (not lit.negated and lit.predicate != EQUALITY)
                 or set(filter(is_variable, lit.args)) <= bound)
