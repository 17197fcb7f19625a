"""Whether a ground compound task can be decomposed at all, by static conditions: pruning for
the lifted HTN planner, in place of what grounding's relaxed reachability removes.

A method instance needs more than its own precondition: every action below it needs its static
literals (they hold in every state or never), and a fluent literal that no initial atom has and
only one effect adds needs that effect's action, and so its static literals too. Each method
gets that conjunction once (`_necessary`): its precondition's static literals, those of each
primitive subtask, and through a compound subtask with a single method that method's (with
several, what all of them need over its head), down a few levels, every other variable renamed
apart (`methods`, once per task, when the planner first meets it). A ground task none of whose methods' conjunctions has a solution with its arguments
can never be decomposed into applicable actions, and a network that holds it is not searched
(`feasible`, memoised per ground task).

A fluent atom that no initial atom is and no add effect can make, with its variables' types,
never holds: such atoms count as static false here (`_possible_atoms`), and a ground task is
feasible only where each compound subtask its arguments fix (the others unknown) is too. An
atom that no effect can add and that the state lacks stays false: an action left in the network
that needs one can never apply (`lasting_needs`). And two ground tasks alike but for arguments
that only static tests read, with the same methods admitted, have the same decompositions but for
those arguments in their heads (`canonical`, for the planner's closed set).

This is what Entertainment needs: `(v_connect ?e1 ?e3)` is `(v_connect ?e1 ?e2)` then
`(direct_v_connect ?e2 ?e3)` for any equipment ?e2, and depth first builds every chain of
equipment before the first link is tried; a link between equipment that no cable joins
(no `conn_of`, `compatible` connectors) is now refused as the network is made. And Woodworking:
`(cut_and_saw ?b ?p ?w ?s)` with a board not of wood ?w, or not of surface ?s (a board's wood
and surface never change), is refused before each of its saws and sizes is tried.
"""
from __future__ import annotations

import itertools
import math

from ..ground.normalize import EQUALITY, Literal
from ..lang.model import is_variable
from .lifted_methods import rename_apart
from .method_action import ROOT_TASK
from .value_sets import unary_domains

DEPTH = 4       # how far single methods and single achievers are followed down
DEPTH_MOST = 100    # the deepest chain of tasks `feasible` follows down (Python's stack)
POSSIBLE_MOST = 20_000      # the atoms of a fluent predicate that can ever hold, at most, to be a relation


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
        self.possible = self._possible_atoms()
        self.tested = self._tested_positions()
        self.canonical_of: dict[tuple, tuple] = {}
        self.lasting: dict[tuple, int] = {}       # primitive task -> lasting_needs
        self.context: dict[str, tuple] = {}
        self.needs: dict[tuple, list | None] = {}    # what _action_needs and a single method's _necessary found
        self.context = self._contexts()
        self.needs.clear()      # found without the contexts
        self.conditions: dict[str, list] = {}     # task -> [(head, compiled conjunction)] per method, when first asked
        self.known: dict[tuple, bool] = {}
        self.open: set[tuple] = set()             # the tasks `feasible` is answering
        self.compiled: dict[tuple, tuple] = {}    # (conditions, the variables bound) -> compiled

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
            below = tuple((sub, terms) for sub, terms in method.subtasks if sub in self.schemas.methods)
            conditions.append((head, _testable(literals, head), below))
            own = set(filter(is_variable, (*head, *(t for lit in method.literals for x in lit for t in x.args))))
            extra = tuple(lit for lit in literals if set(filter(is_variable, lit.args)) <= own)
            if extra:
                methods[k] = method._replace(literals=tuple(tuple(dict.fromkeys(c + extra)) for c in method.literals))
        return methods

    def feasible(self, task: tuple) -> bool:
        """Whether some method of the ground compound task has its static conditions met, and each
        compound subtask that its arguments fix is feasible too (a task met again inside itself counts
        as feasible; tasks alike by `canonical` are alike here)."""
        key = task if any(map(is_variable, task[1])) else self.canonical(task)
        known = self.known.get(key)
        if known is None:
            if len(self.open) > DEPTH_MOST:
                return True
            self.known[key] = True
            self.open.add(key)
            try:
                known = self._decomposable(task)
            except BaseException:     # out of time: nothing is known of it (a later search asks again)
                del self.known[key]
                raise
            finally:
                self.open.discard(key)
            self.known[key] = known
        return known

    def _decomposable(self, task: tuple) -> bool:
        matcher = self.schemas.matcher
        if task[0] not in self.conditions:
            self.methods(task[0])
        for head, testable, below in self.conditions[task[0]]:
            binding = _bind(head, task[1])
            if binding is None:
                continue
            steps = self.compiled.get((testable, tuple(binding)))
            if steps is None:
                steps = self.compiled[(testable, tuple(binding))] = matcher.compile(testable, tuple(binding))
            if (matcher.first(steps, binding, 0) is not None
                    and all(self.feasible((sub, tuple(binding.get(t, t) for t in terms))) for sub, terms in below)):
                return True
        return False

    def canonical(self, task: tuple) -> tuple:
        """The ground task with each argument that only tests read (`_tested_positions`) left out and,
        in its place, which of its methods (action variants) those tests admit: for the planner's
        closed set."""
        tested = self.tested.get(task[0])
        if tested is None:
            return task
        known = self.canonical_of.get(task)
        if known is None:
            positions, tests = tested
            args = list(task[1])
            admitted = tuple(_admits(terms, literals, task[1], self.schemas.matcher.static) for terms, literals in tests)
            for i in positions:
                args[i] = None
            known = self.canonical_of[task] = (task[0], tuple(args), admitted)
        return known

    def _tested_positions(self) -> dict[str, tuple]:
        """Task name -> (the positions of the arguments that only tests read, (the head terms, those
        tests) per method or action variant). An argument is only tested where in every method of the
        task (every variant of the action) it is a variable of the head that no subtask, no effect and
        no other literal names but static literals (and equalities) over the head's variables alone.
        Two tasks alike but for such arguments, whose tests admit the same methods, have the same
        method instances but for those arguments in their heads, so the same decompositions below and
        the same effects: Woodworking's `(do_colour ?p ?c ?m ?t)` with any of the 15 glazers as `?m`
        (its method glazes with a machine of its own), `(do_glaze ?x ?m ?c ...)` with any glazer that
        has the colour."""
        s = self.schemas
        out = {}
        for name, methods in (*s.methods.items(), *s.actions.items()):
            if name == ROOT_TASK:
                continue
            found, tests = None, []
            for m in methods:
                if name in s.actions:
                    terms, literals = m.args, m.precondition
                    used = {x for e in m.effects for lit in (e.literal, *e.condition) for x in lit.args}
                else:
                    terms, literals = m.head, tuple(lit for c in m.literals for lit in c) + m.tests
                    used = {x for _, args in m.subtasks for x in args}
                head = set(filter(is_variable, terms))
                here = set()
                for i, t in enumerate(terms):
                    if not is_variable(t) or terms.count(t) > 1 or t in used:
                        continue
                    if all((lit.predicate == EQUALITY or s.is_static(lit.predicate))
                           and set(filter(is_variable, lit.args)) <= head for lit in literals if t in lit.args):
                        here.add(i)
                found = here if found is None else found & here
                tests.append((terms, literals))
            if found:
                variables = [{terms[i] for i in found} for terms, _ in tests]
                out[name] = (tuple(sorted(found)), tuple(
                    (terms, tuple(dict.fromkeys(lit for lit in literals if xs & set(lit.args))))
                    for (terms, literals), xs in zip(tests, variables)))
        return out

    def _possible_atoms(self) -> dict[str, str]:
        """Fluent predicate -> the static predicate (`@possible-p`, made here) of its atoms that can ever
        hold: the initial ones and those an add effect can make with its variables' values (their
        types). Woodworking's `(wood ?b ?w)` of a board: no effect adds it (only parts get a wood), so a
        board has its initial wood for good. Not for a predicate with more than POSSIBLE_MOST such atoms."""
        s = self.schemas
        norm, matcher = s.norm, s.matcher
        # what an effect can add, in the order the actions give it (a dict: a set's order is the hash seed's)
        self.added = {p: {} for p in sorted(norm.fluents) if p not in matcher.axioms}
        for variants in s.actions.values():
            for a in variants:
                domains = unary_domains(a.precondition, matcher.static, s.is_static)
                for e in a.effects:
                    lit = e.literal
                    if lit.negated or self.added.get(lit.predicate) is None:
                        continue
                    inner = unary_domains(e.condition, matcher.static, s.is_static)
                    values = [(t,) if not is_variable(t) else
                              sorted(inner.get(t) or domains.get(t) or norm.objects) for t in lit.args]
                    if len(self.added[lit.predicate]) + math.prod(map(len, values)) > POSSIBLE_MOST:
                        self.added[lit.predicate] = None
                    else:
                        self.added[lit.predicate].update(dict.fromkeys(itertools.product(*values)))
        out = {}
        for p, atoms in self.added.items():
            if atoms is not None:
                out[p] = name = f"@possible-{p}"
                norm.static_facts[name] = list(dict.fromkeys([*norm.init.get(p, ()), *atoms]))
                matcher.static[name] = set(norm.static_facts[name])
        return out

    def lasting_needs(self, task: tuple) -> int:
        """The atoms (bits) that every variant of the ground primitive task needs and that no effect
        can add (`added`): where the state lacks one, the task can never apply. Factories' `(construct
        ?f ?r ?l)` needs `(location-free ?l)`, which a factory built there deletes for good."""
        known = self.lasting.get(task)
        if known is None:
            matcher, known = self.schemas.matcher, None
            for a in self.schemas.actions[task[0]]:
                binding = _bind(a.args, task[1])
                if binding is None:
                    continue
                mask = 0
                for lit in a.precondition:
                    added = self.added.get(lit.predicate)
                    args = tuple(binding.get(t, t) for t in lit.args)
                    if lit.negated or added is None or args in added or any(map(is_variable, args)):
                        continue
                    mask |= 1 << matcher.bit(lit.predicate, args)
                known = mask if known is None else known & mask
            known = self.lasting[task] = known or 0
        return known

    def _contexts(self) -> dict[str, tuple]:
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
        return {name: tuple(sorted(literals, key=_literal_order)) for name, literals in context.items() if literals}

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
            elif sub in s.methods and depth < DEPTH:
                common = self._common_needs(sub, depth + 1)
                if common is None:
                    return None
                out += [_placed(lit, terms) for lit in common]
        return out

    def _common_needs(self, task: str, depth: int) -> tuple | None:
        """What every method of the compound task needs over its head alone, as literals over its
        positions (`#i`): Woodworking's `(cut_and_saw ?b ?p ?w ?s)` sawn or cut, either way needs
        the board of that wood. None where no method can apply."""
        key = ("common", task, depth)
        if key in self.needs:
            return self.needs[key]
        self.needs[key] = ()       # a task met again inside itself: nothing known
        common = None
        for m in self.schemas.methods[task]:
            needs = self._necessary(m, depth)
            if needs is None:
                continue
            position = _positions(m.head)
            here = {p for p in (_project(lit, position) for lit in needs) if p is not None}
            common = here if common is None else common & here
        self.needs[key] = None if common is None else tuple(sorted(common, key=_literal_order))
        return self.needs[key]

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
        out += [Literal(self.possible[lit.predicate], lit.args) for lit in a.precondition
                if not lit.negated and lit.predicate in self.possible]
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


def _admits(terms: tuple, literals: tuple, args: tuple, static: dict) -> bool:
    """Whether the static literals (and equalities) over `terms` hold of the ground `args`."""
    binding = {}
    for t, v in zip(terms, args):
        if (binding.setdefault(t, v) if is_variable(t) else t) != v:
            return False
    for lit in literals:
        values = tuple(binding.get(t, t) for t in lit.args)
        holds = values[0] == values[1] if lit.predicate == EQUALITY else values in static.get(lit.predicate, ())
        if holds == lit.negated:
            return False
    return True


def _bind(head: tuple, args: tuple) -> dict | None:
    """The binding of the head's variables to the task's known arguments (a variable argument is
    unknown), or None where a constant or a repeated variable does not fit."""
    binding = {}
    for t, v in zip(head, args):
        if is_variable(v):
            continue
        if (binding.setdefault(t, v) if is_variable(t) else t) != v:
            return None
    return binding


def _positions(terms: tuple) -> dict:
    """Each variable of `terms` and its first position (`#i`)."""
    position = {}
    for i, t in enumerate(terms):
        if is_variable(t):
            position.setdefault(t, f"#{i}")
    return position


def _literal_order(lit: Literal) -> tuple:
    """The order literals found as sets are used in (a set's own order is the hash seed's)."""
    return lit.predicate, lit.args, lit.negated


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
