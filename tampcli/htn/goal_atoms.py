"""Whether a network can add a goal atom back: pruning for the lifted HTN planner.

An action that deletes a goal atom the state held leaves a network that must add it again,
or the goal fails at the end. goal_reach.py's test is on predicates (some action of the
network adds an `on` atom), too coarse where the goal is a configuration: Blocksworld-GTOHP's
`(do_on_table ?y)` may unstack a block from the tower an earlier task built, and only the one
`(do_put_on x y)` task could stack it there again. Here a task `(name pattern)` can add an atom
where some action it may come to (its methods whose head and static conditions fit its known
arguments, their subtasks with those arguments, down to the actions, as goal_reach.py follows
them) has an add effect that unifies with the atom. This over-approximates what a
decomposition can add (an unknown argument matches any value its value set allows, a chain
too deep for the stack adds every goal atom, a task met again inside itself adds what its
other ways add: the least fixpoint), so a network none of whose tasks can add a deleted goal
atom has no plan below it: pruning it is sound.
"""
from __future__ import annotations

from ..lang.model import is_variable
from .goal_reach import ACTIVE_MOST, GoalReach
from .value_sets import fits, meet


class GoalAtoms:
    """`restorable(lost, network)`: whether the network's tasks can add each goal atom in `lost`
    (bits of the matcher's atoms) back."""

    def __init__(self, reach: GoalReach):
        self.reach = reach
        self.schemas = reach.schemas
        bit = self.schemas.matcher.bit
        self.by_predicate: dict[str, list] = {}
        for p, args in reach.goal:
            self.by_predicate.setdefault(p, []).append((args, 1 << bit(p, args)))
        self.goal_mask = sum(b for atoms in self.by_predicate.values() for _, b in atoms)
        self.cache: dict[tuple, int] = {}
        self.open: dict[tuple, int] = {}        # the tasks being answered, at their depth
        self.open_answers: dict[tuple, int] = {}
        self.low = ACTIVE_MOST

    def restorable(self, lost: int, network) -> bool:
        cell = network
        while cell is not None and lost:
            lost &= ~self.adds(*cell[0])
            cell = cell[2]
        return not lost

    def adds(self, name: str, pattern: tuple) -> int:
        """The goal atoms that the task `(name pattern)` (pattern: value_sets.py's) may add."""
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
            return self.goal_mask       # too deep for Python's stack: any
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
            for values, bit in self.by_predicate.get(lit.predicate, ()):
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
