"""Whether a network can still reach the problem's goal: pruning for the lifted HTN planner.

A goal fact that does not hold must be added by an action the network still holds. Which
actions a task can come to is known without grounding: a ground task's methods whose head
and static conditions fit its arguments, their subtasks with those arguments (the others
unknown), down to the actions (`task_mask`, memoised; a task met again inside itself stands
for every action its name can reach). Of those, only the achievers matter: actions that add a
goal predicate or, in turn, a fluent predicate another achiever's precondition needs. A network
whose achievers cannot add the missing goal facts from the state, in the relaxation on
predicates (an achiever fires once its precondition's predicates each have an atom; nothing is
deleted), is a dead end.

This is what a plan-recognition compilation needs (Monroe Partially-Observable: the goal is the
last observation's marker fact, added only by a method instance the observation's arguments
fix, so every other top-level task is a dead end); a domain without a goal pays nothing.
An unknown argument keeps the values the method's unary static literals (its types) allow
(value_sets.py). With `levels`, only the achievers within that many compound tasks down count:
htn-lifted-deepening's bound (a network pruned so is a cut, searched again with a larger bound).
"""
from __future__ import annotations

from ..ground.normalize import EQUALITY, Literal
from ..lang.model import is_variable
from .state_match import ENUM_STATIC, STATIC
from .value_sets import fits, meet, narrowed, unary_domains

ACTIVE_MOST = 200       # the deepest chain of tasks followed by their arguments


class GoalReach:
    """The goal facts, their achievers, and each task's achievers as a bitmask."""

    def __init__(self, schemas):
        self.schemas = schemas
        norm, matcher = schemas.norm, schemas.matcher
        fluent = {p for p in norm.fluents if p not in matcher.axioms}
        self.goal = tuple((lit.predicate, lit.args) for lit in norm.goal
                          if not lit.negated and lit.predicate in fluent)
        if not self.goal:
            return      # nothing to prune: the planner asks no more of it
        variants = [(name, a) for name, schemas_of in schemas.actions.items() for a in schemas_of]
        relevant, grown = {p for p, _ in self.goal}, True
        while grown:            # the predicates whose atoms some achiever needs, down from the goal
            grown = False
            for _, a in variants:
                if any(not e.literal.negated and e.literal.predicate in relevant for e in a.effects):
                    for lit in a.precondition:
                        if not lit.negated and lit.predicate in fluent and lit.predicate not in relevant:
                            relevant.add(lit.predicate)
                            grown = True
        self.relevant = tuple(sorted(relevant))
        index = {p: i for i, p in enumerate(self.relevant)}
        self.achievers = []     # (action name, variant, precondition predicates, added predicates) as masks
        for name, a in variants:
            adds = sum({1 << index[e.literal.predicate] for e in a.effects
                        if not e.literal.negated and e.literal.predicate in index})
            if adds:
                pre = sum({1 << index[lit.predicate] for lit in a.precondition
                           if not lit.negated and lit.predicate in index})
                self.achievers.append((name, a, pre, adds))
        self.goal_mask, by_predicate = 0, {}
        for p, args in self.goal:
            bit = 1 << matcher.bit(p, args)
            self.goal_mask |= bit
            by_predicate[index[p]] = by_predicate.get(index[p], 0) | bit
        self.goal_predicates = tuple(by_predicate.items())     # (index, the bits of its goal atoms)
        self.cache: dict[tuple, int] = {}
        self.active: set[tuple] = set()
        self.possible_cache: dict[tuple, bool] = {}
        self.domains: dict[str, dict] = {}          # method or choice task -> its variables' value sets
        self.of_name = self._by_name()

    def _by_name(self) -> dict[str, int]:
        """Each task name's achievers whatever its arguments: the least fixpoint over the hierarchy."""
        s = self.schemas
        of_name = {name: 0 for name in (*s.actions, *s.methods, *s.choices)}
        for k, (name, *_) in enumerate(self.achievers):
            of_name[name] |= 1 << k
        below = {name: {sub for m in methods for sub, _ in m.subtasks} for name, methods in s.methods.items()}
        below.update({name: {choice[0]} for name, choice in s.choices.items()})
        changed = True
        while changed:
            changed = False
            for name, subs in below.items():
                mask = of_name[name]
                for sub in subs:
                    mask |= of_name.get(sub, 0)
                if mask != of_name[name]:
                    of_name[name] = mask
                    changed = True
        return of_name

    def task_mask(self, name: str, pattern: tuple, levels: int | None = None) -> int:
        """The achievers that the task `(name pattern)` can come to (pattern: value_sets.py's) with at
        most `levels` compound tasks on each path down, itself included (None: any number)."""
        key = (name, pattern, levels)
        mask = self.cache.get(key)
        if mask is not None:
            return mask
        if key in self.active or len(self.active) > ACTIVE_MOST:
            return self.of_name.get(name, 0)    # a loop, or too deep for Python's stack: by name
        self.active.add(key)
        s, mask = self.schemas, 0
        if name in s.actions:
            for k, (achiever, a, _, _) in enumerate(self.achievers):
                if achiever == name and (b := fits(a.args, pattern)) is not None and self._holds(a.precondition, b):
                    mask |= 1 << k
        elif name in s.choices or levels is None or levels > 0:
            below = levels if name in s.choices or levels is None else levels - 1
            for sub, sub_pattern in self.below(name, pattern):
                mask |= self.task_mask(sub, sub_pattern, below)
        self.active.discard(key)
        self.cache[key] = mask
        return mask

    def below(self, name: str, pattern: tuple):
        """(subtask, its pattern) for a choice task's subtask, or for each subtask of each method of
        a compound task that the pattern fits (head, static conditions, value sets)."""
        s = self.schemas
        if name in s.choices:
            sub, terms, needed, steps = s.choices[name]
            sub_pattern = narrowed(terms, dict(zip(needed, pattern)), self._domains(name, _static_literals(steps)))
            if sub_pattern is not None:
                yield sub, sub_pattern
            return
        for method in s.methods.get(name, ()):
            binding = fits(method.head, pattern)
            if binding is None or not self._holds(method.tests, binding):
                continue
            domains = self._domains(method.name, method.tests)
            for sub, terms in method.subtasks:
                sub_pattern = narrowed(terms, binding, domains)
                if sub_pattern is None:
                    break           # a variable no value fits: the method is never used
                yield sub, sub_pattern

    def _domains(self, owner: str, literals: tuple) -> dict:
        """The values each variable of a method (or choice task) can take by its unary static literals."""
        domains = self.domains.get(owner)
        if domains is None:
            domains = self.domains[owner] = unary_domains(literals, self.schemas.matcher.static,
                                                          self.schemas.is_static)
        return domains

    def _holds(self, literals: tuple, binding: dict) -> bool:
        """False where a static literal (or an equality) whose terms the binding fixes (or confines
        to sets of values, value_sets.py) is false."""
        static, is_static = self.schemas.matcher.static, self.schemas.is_static
        for lit in literals:
            args = tuple(binding.get(t) if is_variable(t) else t for t in lit.args)
            if None in args:
                continue
            sets = any(isinstance(v, frozenset) for v in args)
            if lit.predicate == EQUALITY:
                if lit.negated and not sets and args[0] == args[1]:
                    return False
                if not lit.negated and meet(*args) == ():
                    return False
            elif not sets:
                if is_static(lit.predicate) and (args in static.get(lit.predicate, ())) == lit.negated:
                    return False
            elif len(args) == 1 and not lit.negated and is_static(lit.predicate):
                facts = static.get(lit.predicate, ())
                if not any((v,) in facts for v in args[0]):
                    return False
        return True

    def lacking(self, state: int) -> tuple[int, int] | None:
        """(the predicates of the goal atoms `state` lacks, the relevant predicates it has some atom
        of), as bits of `relevant`; None where it lacks no goal atom."""
        missing = self.goal_mask & ~state
        if not missing:
            return None
        need = 0
        for i, bits in self.goal_predicates:
            if missing & bits:
                need |= 1 << i
        mask_of, have = self.schemas.matcher.mask_of, 0
        for i, p in enumerate(self.relevant):
            if state & mask_of.get(p, 0):
                have |= 1 << i
        return need, have

    def possible(self, state: int, network_mask: int) -> bool:
        """Whether the achievers of `network_mask` can add, relaxed, every goal fact `state` lacks."""
        lacking = self.lacking(state)
        if lacking is None:
            return True
        need, have = lacking
        key = (need, have, network_mask)
        known = self.possible_cache.get(key)
        if known is None:
            added, fired, grown = 0, 0, True
            while grown:
                grown = False
                for k, (_, _, pre, adds) in enumerate(self.achievers):
                    if network_mask >> k & 1 and not fired >> k & 1 and pre & ~(have | added) == 0:
                        fired |= 1 << k
                        added |= adds
                        grown = True
            known = self.possible_cache[key] = need & ~added == 0
        return known


def _static_literals(steps: tuple) -> tuple:
    """The positive static literals of a compiled conjunction (state_match.py's steps)."""
    return tuple(Literal(predicate, terms) for kind, predicate, terms, *_ in steps if kind in (STATIC, ENUM_STATIC))
