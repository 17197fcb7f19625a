"""The atoms a state still needs, and whether a network can add them: pruning for the lifted
HTN planner (htn-dfs's needed facts, heuristics.NeededFacts, done without grounding).

Needed atoms: the goal atoms the state lacks and, backward, the atoms every achiever of a
needed atom needs first that the state lacks too. The achievers of an atom are the action
subtasks the methods name (an action with the terms a method's subtask gives it: Woodworking's
`(do_spray_varnish ?x ?m ?c ?s untreated untreated varnished natural)`) whose add effect
unifies with the atom; what one of them needs is its precondition's ground fluent atoms under
that unifier. Only the atoms all of them need are needed (none where one adds it
conditionally), and one whose static precondition no static fact fits is no achiever. Every
ground action a plan can hold is an instance of such a subtask (the root is a method too), so
the achievers are a superset of the real ones and what all of them need, a plan needs.

A task `(name pattern)` can add an atom where some action it may come to (its methods whose
head and static conditions fit its known arguments, their subtasks with those arguments, down
to the actions, as goal_reach.py follows them) has an add effect that unifies with the atom.
This over-approximates what a decomposition can add (an unknown argument matches any value its
value set allows, a chain too deep for the stack adds every atom, a task met again inside itself
adds what its other ways add: the least fixpoint).

Sound: only the network's actions change the state, and the goal must hold at its end, so a
goal atom the state lacks must be added by one of its tasks, and so must an atom that every
achiever of a needed atom needs (the achiever runs later, the state lacks the atom now); a
network none of whose tasks can add a needed atom has no plan below it. This subsumes a goal atom
deleted that no later task adds back (Blocksworld-GTOHP's `(do_on_table ?y)` unstacking a tower
an earlier task built), and it is what Woodworking needs: a part cut from a board of the wrong
wood is a dead end at once, not after every later part's alternatives.
"""
from __future__ import annotations

from ..ground.normalize import EQUALITY
from ..lang.model import is_variable
from .goal_reach import ACTIVE_MOST, GoalReach
from .lifted_methods import rename_apart
from .read_facts import needed_facts
from .value_sets import fits, meet

MOST_ATOMS = 2000       # the needed atoms followed backward from the goal at most


class GoalAtoms:
    """`needed(state)`: the atoms some later action must add (bits of the matcher's atoms);
    `adds(name, pattern)`: those of the followed atoms a task may add."""

    def __init__(self, reach: GoalReach):
        self.reach = reach
        self.schemas = schemas = reach.schemas
        bit = schemas.matcher.bit
        self.goal_mask = sum(1 << bit(p, args) for p, args in reach.goal)
        self.by_predicate: dict[str, list] = {}     # predicate -> the followed atoms' (args, bit)
        self.before: dict[int, int] = {}            # an atom's bit -> what every achiever needs first
        usages = _usages(schemas)
        todo = list(dict.fromkeys(reach.goal))
        followed = set(todo)
        while todo:
            p, args = atom = todo.pop()
            b = 1 << bit(p, args)
            self.by_predicate.setdefault(p, []).append((args, b))
            needs = {}      # (dicts: the order atoms are numbered in is the order they are followed in)
            for k, common in enumerate(self._needs(atom, usages)):
                needs = common if k == 0 else {other: None for other in needs if other in common}
            for other in needs:
                if other not in followed and len(followed) < MOST_ATOMS:
                    followed.add(other)
                    todo.append(other)
            self.before[b] = sum(1 << bit(*other) for other in needs if other in followed)
        self.by_first: dict[tuple, list] = {}        # (predicate, first argument) -> its followed atoms
        for p, atoms in self.by_predicate.items():
            for args, b in atoms:
                if args:
                    self.by_first.setdefault((p, args[0]), []).append((args, b))
        self.atoms_mask = sum(b for atoms in self.by_predicate.values() for _, b in atoms)
        self.needed_cache: dict[int, int] = {}
        self.cache: dict[tuple, int] = {}
        self.open: dict[tuple, int] = {}        # the tasks being answered, at their depth
        self.open_answers: dict[tuple, int] = {}
        self.low = ACTIVE_MOST

    def needed(self, state: int) -> int:
        """The followed atoms that `state` lacks and some later action must add."""
        return needed_facts(self.goal_mask, state, self.before, self.needed_cache)

    def _needs(self, atom: tuple, usages: list):
        """For each way an action subtask adds `atom`, the ground fluent atoms its precondition needs
        then (an empty set where it adds the atom conditionally)."""
        predicate, values = atom
        schemas = self.schemas
        static, is_static, axioms = schemas.matcher.static, schemas.is_static, schemas.matcher.axioms
        for a, terms in usages:
            if not any(not e.literal.negated and e.literal.predicate == predicate for e in a.effects):
                continue
            effects = tuple(e.literal for e in a.effects)
            renamed = rename_apart(a.args, terms, a.precondition + effects, "@")
            if renamed is None:
                continue
            n = len(renamed) - len(a.precondition) - len(effects)
            equal, pre, added = renamed[:n], renamed[n:n + len(a.precondition)], renamed[n + len(a.precondition):]
            for e, lit in zip(a.effects, added):
                if lit.negated or lit.predicate != predicate:
                    continue
                b = {}
                if not all(_unify(b, x, y) for x, y in (*(q.args for q in equal), *zip(lit.args, values))):
                    continue
                if not all(_unify(b, *q.args) for q in pre if q.predicate == EQUALITY and not q.negated):
                    continue
                needs = {}
                for q in pre:
                    args = tuple(_walk(b, t) for t in q.args)
                    ground = not any(map(is_variable, args))
                    if q.predicate == EQUALITY:
                        if q.negated and ground and args[0] == args[1]:
                            break
                    elif is_static(q.predicate):
                        facts = static.get(q.predicate, ())
                        if ground and (args in facts) == q.negated:
                            break
                        if not ground and not q.negated and not any(
                                all(is_variable(t) or t == v for t, v in zip(args, row)) for row in facts):
                            break
                    elif ground and not q.negated and q.predicate not in axioms:
                        needs[(q.predicate, args)] = None
                else:       # an achiever: what it needs, or nothing where it adds the atom conditionally
                    yield {} if e.params or e.condition else needs

    def adds(self, name: str, pattern: tuple) -> int:
        """The followed atoms that the task `(name pattern)` (pattern: value_sets.py's) may add."""
        key = (name, pattern)
        known = self.cache.get(key, self.open_answers.get(key))
        if known is not None:
            return known
        depth = self.open.get(key)
        if depth is not None:
            self.low = min(self.low, depth)     # a loop adds nothing its task's other ways do not
            return 0
        depth = len(self.open)
        if depth > ACTIVE_MOST:
            return self.atoms_mask      # too deep for Python's stack: any
        self.open[key] = depth
        outer_low, self.low = self.low, depth
        mask = 0
        if name in self.schemas.actions:
            for a in self.schemas.actions[name]:
                mask |= self._adds(a, pattern)
        else:
            for sub, sub_pattern in self.reach.below(name, pattern):
                mask |= self.adds(sub, sub_pattern)
        del self.open[key]
        if self.low >= depth:   # no loop through a task still open above it: the answer is whole
            self.cache[key] = mask
        else:                   # it may lack what that task adds: good until that one is answered
            self.open_answers[key] = mask
        self.low = min(outer_low, self.low)
        if not self.open:
            self.open_answers.clear()
        return mask

    def _adds(self, action, pattern: tuple) -> int:
        binding = fits(action.args, pattern)
        if binding is None:
            return 0
        mask = 0
        for e in action.effects:
            lit = e.literal
            if lit.negated:
                continue
            atoms = self.by_predicate.get(lit.predicate, ())
            first = (binding.get(lit.args[0]) if is_variable(lit.args[0]) else lit.args[0]) if lit.args else None
            if isinstance(first, str):      # the atoms of that first argument only
                atoms = self.by_first.get((lit.predicate, first), ())
            for values, bit in atoms:
                b = dict(binding)
                for t, v in zip(lit.args, values):
                    if is_variable(t):
                        if meet(b.get(t), v) == ():     # (a forall variable binds here too)
                            break
                        b[t] = v
                    elif t != v:
                        break
                else:
                    mask |= bit
        return mask


def _usages(schemas) -> list:
    """(action variant, the terms a method's subtask gives it) for each action subtask of each method."""
    out = []
    for methods in schemas.methods.values():
        for m in methods:
            for sub, terms in m.subtasks:
                if sub in schemas.choices:
                    sub, terms = schemas.choices[sub][:2]
                out.extend((a, terms) for a in schemas.actions.get(sub, ()))
    return list(dict.fromkeys(out))


def _walk(binding: dict, term: str) -> str:
    while term in binding:
        term = binding[term]
    return term


def _unify(binding: dict, x: str, y: str) -> bool:
    x, y = _walk(binding, x), _walk(binding, y)
    if x != y:
        if is_variable(x):
            binding[x] = y
        elif is_variable(y):
            binding[y] = x
        else:
            return False
    return True
