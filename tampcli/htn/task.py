"""The grounded HTN task: what every HTN planner searches and the verifier reads.

The classical part (facts, actions, initial state, goal, axioms) is a `tampcli.ground.task.Task`,
so states are int bitsets and progression is the classical one. On top of it:

* tasks are ints: primitive tasks are 0..P-1, compound tasks P..P+C-1. A primitive task is
  an action name with its arguments; `primitive_actions[p]` lists the ground actions that
  carry it out (one, unless a disjunctive precondition split the action into variants);
* a ground method decomposes one compound task into subtasks (task ids) with an ordering
  over their positions, and has a precondition (fact ids) evaluated where it is applied;
* the initial task network is the subtasks of an artificial method of an artificial compound
  task (`root`); the method's parameters are those of `(:htn :parameters ...)`, so it has one
  ground instance per binding of them, and every choice a planner makes is a method choice.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field

from ..ground.task import Task, mask_of
from ..lang.hddl_model import linearise
from .method_action import ROOT_METHOD, ROOT_TASK  # noqa: F401  (re-exported)


@functools.lru_cache(maxsize=4096)
def _linearised(n: int, ordering: tuple) -> tuple[tuple[int, ...], bool]:
    """linearise, once per shape: the ground instances of a method share their ordering."""
    linear, unique = linearise(n, ordering)
    return tuple(linear), unique


@dataclass(frozen=True, slots=True)
class GroundMethod:
    """A ground method: the task it decomposes, its subtasks and their order, its precondition."""
    name: str
    args: tuple[str, ...]                  # values of the declared parameters, in order
    task: int                              # the compound task it decomposes
    subtasks: tuple[int, ...]              # task ids, in the order the method lists them
    ordering: tuple[tuple[int, int], ...]  # (before, after) positions in `subtasks`
    pre: tuple[int, ...] = ()
    pre_neg: tuple[int, ...] = ()
    # positions in an order compatible with `ordering` (the only one when `total_order`)
    linear: tuple[int, ...] = field(init=False, compare=False, repr=False)
    total_order: bool = field(init=False, compare=False, repr=False)
    pre_mask: int = field(init=False, compare=False, repr=False)
    pre_neg_mask: int = field(init=False, compare=False, repr=False)

    def __post_init__(self):
        linear, unique = _linearised(len(self.subtasks), self.ordering)
        object.__setattr__(self, "linear", tuple(linear))
        object.__setattr__(self, "total_order", unique)
        object.__setattr__(self, "pre_mask", mask_of(self.pre))
        object.__setattr__(self, "pre_neg_mask", mask_of(self.pre_neg))

    def applicable(self, state: int) -> bool:
        return state & self.pre_mask == self.pre_mask and not state & self.pre_neg_mask

    @property
    def has_precondition(self) -> bool:
        return bool(self.pre or self.pre_neg)


@dataclass(frozen=True)
class HtnTask:
    """The grounded HTN problem: the classical task of its actions, its tasks and methods by id."""
    classical: Task
    primitive: tuple[tuple[str, tuple[str, ...]], ...]   # primitive task -> (action name, args)
    primitive_actions: tuple[tuple[int, ...], ...]       # primitive task -> indices into classical.actions
    compound: tuple[tuple[str, tuple[str, ...]], ...]    # compound task id - P -> (task name, args)
    methods: tuple[GroundMethod, ...]
    methods_of: tuple[tuple[int, ...], ...]              # compound task id - P -> method indices
    root: int                                            # task id of the artificial root task
    statistics: dict = field(default_factory=dict, compare=False)

    @property
    def n_primitive(self) -> int:
        return len(self.primitive)

    def is_primitive(self, task: int) -> bool:
        return task < len(self.primitive)

    def task_name(self, task: int) -> tuple[str, tuple[str, ...]]:
        p = len(self.primitive)
        return self.primitive[task] if task < p else self.compound[task - p]

    def task_label(self, task: int) -> str:
        name, args = self.task_name(task)
        return " ".join((name, *args))

    def primitive_table(self) -> list[tuple[tuple[int, int, int], ...]]:
        """Per primitive task, (precondition mask, negative precondition mask, action index) of each
        of its actions: what a planner's inner loop reads instead of the action objects."""
        acts = self.classical.actions
        return [tuple((acts[i].pre_mask, acts[i].pre_neg_mask, i) for i in v) for v in self.primitive_actions]

    def methods_for(self, task: int) -> tuple[int, ...]:
        return self.methods_of[task - len(self.primitive)]

    @property
    def total_order(self) -> bool:
        """Every usable method (and the initial network) orders its subtasks totally."""
        methods = self.methods
        return all(methods[k].total_order for ks in self.methods_of for k in ks)
