"""The typed, immutable model of HDDL: compound tasks, methods and task networks.

An HDDL domain is a PDDL domain plus task declarations and methods, so `HtnDomain`
extends `Domain` (every PDDL consumer reads it unchanged: checks, normalisation,
grounding of the actions); an HDDL problem is a PDDL problem plus an initial task
network (`HtnProblem`). As in `model.py`, locations are carried along and ignored by
equality, names are lower-case, and terms are plain strings.

A task network is its subtasks with ids, the pairs (before, after) of its ordering, and its
constraints. `:ordered-subtasks` is stored as the chain of its ids, so consumers see one
representation; `total_order` says whether the ordering is a chain through every subtask.
"""
from __future__ import annotations

from dataclasses import dataclass

from .model import TRUE, Domain, Formula, Loc, Problem, TypedName, loc_field


@dataclass(frozen=True, slots=True)
class TaskDef:
    """`(:task name :parameters (...))`: a compound (abstract) task."""
    name: str
    params: tuple[TypedName, ...] = ()
    loc: Loc | None = loc_field()

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass(frozen=True, slots=True)
class Subtask:
    """One task of a network: `(id (task args))`; `named` is false for an id the parser made up."""
    id: str
    task: str
    args: tuple[str, ...]
    named: bool = True
    loc: Loc | None = loc_field()

    def __str__(self) -> str:
        return f"({' '.join((self.task, *self.args))})"


@dataclass(frozen=True, slots=True)
class TypeConstraint:
    """PANDA's `(sortof ?x - type)` in :constraints: the variable's value has that type."""
    variable: str
    type: str
    loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class TaskNetwork:
    """A method's or the problem's subtasks, their ordering pairs and constraints."""
    subtasks: tuple[Subtask, ...] = ()
    ordering: tuple[tuple[str, str], ...] = ()      # (before, after) subtask ids
    constraints: Formula = TRUE                     # (not (= ..)) and (= ..) literals, as a conjunction
    type_constraints: tuple[TypeConstraint, ...] = ()
    ordered: bool = False                           # written as :ordered-subtasks
    # where each ordering pair stands, parallel to `ordering` (for messages about one pair)
    ordering_locs: tuple[Loc | None, ...] = loc_field()

    @property
    def total_order(self) -> bool:
        """Whether the ordering admits exactly one linearisation (a chain through every subtask)."""
        return self._linearise()[1]

    def linear_order(self) -> list[str] | None:
        """The subtask ids in an order compatible with the ordering (None if it is cyclic)."""
        return self._linearise()[0]

    def _linearise(self) -> tuple[list[str] | None, bool]:
        ids = [s.id for s in self.subtasks]
        index = {i: k for k, i in enumerate(ids)}
        pairs = [(index[a], index[b]) for a, b in self.ordering if a in index and b in index]
        order, unique = linearise(len(ids), pairs)
        if len(order) != len(ids):
            return None, False
        return [ids[k] for k in order], unique


def linearise(n: int, ordering) -> tuple[list[int], bool]:
    """Positions 0..n-1 in an order compatible with `ordering` (pairs (before, after); ties by
    position), and whether it is the only such order. With a cycle, the order is short."""
    preds = [0] * n
    succ: list[list[int]] = [[] for _ in range(n)]
    for a, b in set(ordering):
        preds[b] += 1
        succ[a].append(b)
    ready = [i for i in range(n) if preds[i] == 0]
    out, unique = [], True
    while ready:
        unique = unique and len(ready) == 1
        ready.sort()
        i = ready.pop(0)
        out.append(i)
        for j in succ[i]:
            preds[j] -= 1
            if preds[j] == 0:
                ready.append(j)
    return out, unique


@dataclass(frozen=True, slots=True)
class Method:
    """`(:method name :parameters (...) :task (t args) :precondition f <network>)`."""
    name: str
    params: tuple[TypedName, ...]
    task: str
    task_args: tuple[str, ...]
    precondition: Formula = TRUE
    network: TaskNetwork = TaskNetwork()
    loc: Loc | None = loc_field()
    task_loc: Loc | None = loc_field()


@dataclass(frozen=True, slots=True)
class HtnDomain(Domain):
    """A PDDL domain with HDDL's compound tasks and methods."""
    tasks: tuple[TaskDef, ...] = ()
    methods: tuple[Method, ...] = ()

    def task(self, name: str) -> TaskDef | None:
        for t in self.tasks:
            if t.name == name:
                return t
        return None

    def methods_for(self, task: str) -> list[Method]:
        return [m for m in self.methods if m.task == task]

    def is_primitive(self, name: str) -> bool:
        return self.action(name) is not None


@dataclass(frozen=True, slots=True)
class HtnProblem(Problem):
    """A problem with an initial task network; `htn` is None for a file without `(:htn ...)`.
    `htn_params` are the network's variables (existentially quantified: the planner chooses them)."""
    htn: TaskNetwork | None = None
    htn_params: tuple[TypedName, ...] = ()
    htn_loc: Loc | None = loc_field()

    @property
    def has_goal(self) -> bool:
        return self.goal != TRUE
