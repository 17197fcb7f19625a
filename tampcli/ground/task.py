"""The grounded task: what every search and heuristic works on.

Facts are small integers 0..n-1; a state is a Python int used as a bitset (bit i set
means fact i holds), so applicability is `state & pre == pre and not state & neg`
and progression is `(state & ~delete) | add`, all in C. Derived facts (axiom heads)
are part of the state: after every progression `Task.close` recomputes them from
the basic facts, layer by layer (the axioms are stratified).

Actions keep their schema name and object arguments for output. Costs are integers
when the task has them and 1 for every action otherwise.
"""
from __future__ import annotations

from dataclasses import dataclass, field


def mask_of(facts) -> int:
    m = 0
    for f in facts:
        m |= 1 << f
    return m


def facts_of(mask: int) -> list[int]:
    """The fact ids set in a bitset, ascending."""
    out = []
    i = 0
    while mask:
        low = mask & -mask
        i = low.bit_length() - 1
        out.append(i)
        mask ^= low
    return out


@dataclass(frozen=True, slots=True)
class ConditionalEffect:
    """`(when (and cond.. (not neg)..) (and add.. (not del)..))`, evaluated in the state before the action."""
    condition: tuple[int, ...]
    condition_neg: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]
    condition_mask: int = field(init=False, compare=False, repr=False)
    condition_neg_mask: int = field(init=False, compare=False, repr=False)
    add_mask: int = field(init=False, compare=False, repr=False)
    delete_mask: int = field(init=False, compare=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "condition_mask", mask_of(self.condition))
        object.__setattr__(self, "condition_neg_mask", mask_of(self.condition_neg))
        object.__setattr__(self, "add_mask", mask_of(self.add))
        object.__setattr__(self, "delete_mask", mask_of(self.delete))


@dataclass(frozen=True, slots=True)
class GroundAction:
    """An instantiated action over fact ids: precondition, effects, cost; the masks are its bitsets."""
    name: str
    args: tuple[str, ...]
    pre: tuple[int, ...]
    pre_neg: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]
    conditional: tuple[ConditionalEffect, ...] = ()
    cost: int = 1
    pre_mask: int = field(init=False, compare=False, repr=False)
    pre_neg_mask: int = field(init=False, compare=False, repr=False)
    add_mask: int = field(init=False, compare=False, repr=False)
    delete_mask: int = field(init=False, compare=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "pre_mask", mask_of(self.pre))
        object.__setattr__(self, "pre_neg_mask", mask_of(self.pre_neg))
        object.__setattr__(self, "add_mask", mask_of(self.add))
        # add wins over delete (PDDL semantics: deletes first, then adds)
        object.__setattr__(self, "delete_mask", mask_of(self.delete) & ~self.add_mask)

    @property
    def label(self) -> str:
        return f"({' '.join((self.name, *self.args))})"

    def applicable(self, state: int) -> bool:
        return state & self.pre_mask == self.pre_mask and not state & self.pre_neg_mask

    def apply_basic(self, state: int) -> int:
        """Progression without axioms: the successor's basic facts (derived bits are stale)."""
        add = self.add_mask
        delete = self.delete_mask
        for ce in self.conditional:
            if state & ce.condition_mask == ce.condition_mask and not state & ce.condition_neg_mask:
                add |= ce.add_mask
                delete |= ce.delete_mask
        return (state & ~(delete & ~add)) | add


@dataclass(frozen=True, slots=True)
class GroundAxiom:
    """`head <- body, not body_neg`; `layer` orders evaluation (stratification)."""
    head: int
    body: tuple[int, ...]
    body_neg: tuple[int, ...]
    layer: int
    body_mask: int = field(init=False, compare=False, repr=False)
    body_neg_mask: int = field(init=False, compare=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "body_mask", mask_of(self.body))
        object.__setattr__(self, "body_neg_mask", mask_of(self.body_neg))


@dataclass(frozen=True, slots=True)
class Task:
    """The grounded task every planner searches: facts by id, the initial state as a bitset, the goal, actions and axioms."""
    name: str
    facts: tuple[tuple[str, tuple[str, ...]], ...]   # fact id -> (predicate, args)
    init: int                                        # bitset, axioms already closed
    goal: tuple[int, ...]
    goal_neg: tuple[int, ...]
    actions: tuple[GroundAction, ...]
    axioms: tuple[GroundAxiom, ...] = ()             # sorted by layer
    derived: tuple[int, ...] = ()                    # fact ids that are axiom heads
    uses_costs: bool = False                         # the problem minimises total-cost
    goal_mask: int = field(init=False, compare=False, repr=False)
    goal_neg_mask: int = field(init=False, compare=False, repr=False)
    derived_mask: int = field(init=False, compare=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "goal_mask", mask_of(self.goal))
        object.__setattr__(self, "goal_neg_mask", mask_of(self.goal_neg))
        object.__setattr__(self, "derived_mask", mask_of(self.derived))

    # ------------------------------------------------------------------ features, for capability checks
    @property
    def has_conditional_effects(self) -> bool:
        return any(a.conditional for a in self.actions)

    @property
    def has_axioms(self) -> bool:
        return bool(self.axioms)

    @property
    def has_negative_conditions(self) -> bool:
        return bool(self.goal_neg) or any(a.pre_neg for a in self.actions) or any(
            ce.condition_neg for a in self.actions for ce in a.conditional)

    @property
    def has_nonunit_costs(self) -> bool:
        return any(a.cost != 1 for a in self.actions)

    # ------------------------------------------------------------------ reference semantics (not the hot path)
    def fact_name(self, fact: int) -> str:
        pred, args = self.facts[fact]
        return f"({' '.join((pred, *args))})"

    def close(self, state: int) -> int:
        """Recompute derived facts: clear them, then apply each layer's axioms to a fixpoint."""
        if not self.axioms:
            return state
        state &= ~self.derived_mask
        axioms = self.axioms
        i, n = 0, len(axioms)
        while i < n:
            layer = axioms[i].layer
            j = i
            while j < n and axioms[j].layer == layer:
                j += 1
            group = axioms[i:j]
            changed = True
            while changed:
                changed = False
                for ax in group:
                    bit = 1 << ax.head
                    if not state & bit and state & ax.body_mask == ax.body_mask and not state & ax.body_neg_mask:
                        state |= bit
                        changed = True
            i = j
        return state

    def successor(self, state: int, action: GroundAction) -> int:
        return self.close(action.apply_basic(state))

    def is_goal(self, state: int) -> bool:
        return state & self.goal_mask == self.goal_mask and not state & self.goal_neg_mask

    def state_facts(self, state: int) -> list[str]:
        return [self.fact_name(f) for f in facts_of(state)]
