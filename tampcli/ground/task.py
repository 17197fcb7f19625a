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

from dataclasses import dataclass, field, replace
from operator import itemgetter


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


def _action_masks(pre, pre_neg, add, delete) -> tuple[int, int, int, int]:
    """An action's (pre, pre_neg, add, delete) bitsets; add wins over delete (PDDL semantics:
    deletes first, then adds)."""
    add_mask = mask_of(add)
    return mask_of(pre), mask_of(pre_neg), add_mask, mask_of(delete) & ~add_mask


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
        pre_mask, pre_neg_mask, add_mask, delete_mask = _action_masks(self.pre, self.pre_neg, self.add, self.delete)
        object.__setattr__(self, "pre_mask", pre_mask)
        object.__setattr__(self, "pre_neg_mask", pre_neg_mask)
        object.__setattr__(self, "add_mask", add_mask)
        object.__setattr__(self, "delete_mask", delete_mask)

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


# ---------------------------------------------------------------------- drafts, while grounding

class EffectDraft(tuple):
    """(condition, condition_neg, add, delete): a `ConditionalEffect` not made yet, read the same way."""
    __slots__ = ()
    condition = property(itemgetter(0))
    condition_neg = property(itemgetter(1))
    add = property(itemgetter(2))
    delete = property(itemgetter(3))


class ActionDraft(tuple):
    """(name, args, pre, pre_neg, add, delete, conditional, cost), conditional effects as `EffectDraft`s:
    a `GroundAction` not made yet, read the same way. Grounding builds its actions as drafts and
    makes each kept one once, after pruning: making a `GroundAction` (its frozen fields and masks)
    is most of what building and pruning a task cost (satellite p07: 804 built, 587 kept)."""
    __slots__ = ()
    name = property(itemgetter(0))
    args = property(itemgetter(1))
    pre = property(itemgetter(2))
    pre_neg = property(itemgetter(3))
    add = property(itemgetter(4))
    delete = property(itemgetter(5))
    conditional = property(itemgetter(6))
    cost = property(itemgetter(7))


def made(task: Task) -> Task:
    """`task` with its `ActionDraft`s made `GroundAction`s."""
    actions = []
    for a in task.actions:
        if a[6]:
            effects = tuple([ConditionalEffect(*ce) for ce in a[6]])
            actions.append(_new_action(a[0], a[1], a[2], a[3], a[4], a[5], effects, a[7]))
        else:
            actions.append(_new_action(*a))
    return replace(task, actions=tuple(actions))


def _action_maker():
    """A function that makes `GroundAction(name, ..., cost)` by setting its slots directly. The
    dataclass's `__init__` sets each frozen field through `object.__setattr__` and then calls
    `__post_init__`, slower (docs/performance.md, grounding). The masks come from the same
    `_action_masks`; tests/ground/test_ground_build.py compares every slot."""
    setters = {name: getattr(GroundAction, name).__set__ for name in GroundAction.__slots__}
    set_name, set_args, set_pre, set_pre_neg = (setters.pop(n) for n in ("name", "args", "pre", "pre_neg"))
    set_add, set_delete, set_conditional, set_cost = (setters.pop(n) for n in ("add", "delete", "conditional", "cost"))
    set_pre_mask, set_pre_neg_mask, set_add_mask, set_delete_mask = (
        setters.pop(n) for n in ("pre_mask", "pre_neg_mask", "add_mask", "delete_mask"))
    assert not setters, f"GroundAction has slots the maker does not set: {sorted(setters)}"
    new = object.__new__

    def make(name, args, pre, pre_neg, add, delete, conditional=(), cost=1) -> GroundAction:
        action = new(GroundAction)
        set_name(action, name)
        set_args(action, args)
        set_pre(action, pre)
        set_pre_neg(action, pre_neg)
        set_add(action, add)
        set_delete(action, delete)
        set_conditional(action, conditional)
        set_cost(action, cost)
        pre_mask, pre_neg_mask, add_mask, delete_mask = _action_masks(pre, pre_neg, add, delete)
        set_pre_mask(action, pre_mask)
        set_pre_neg_mask(action, pre_neg_mask)
        set_add_mask(action, add_mask)
        set_delete_mask(action, delete_mask)
        return action

    return make


_new_action = _action_maker()


def makers(drafts: bool):
    """(make an action, make a conditional effect), each from its fields as one tuple: `ActionDraft`
    and `EffectDraft` while grounding (`drafts`), `GroundAction` and `ConditionalEffect` otherwise."""
    if drafts:
        return ActionDraft, EffectDraft
    return (lambda fields: GroundAction(*fields)), (lambda fields: ConditionalEffect(*fields))
