"""The decomposition tree of an HTN plan: which method decomposed each task into which subtasks.

It is the HTN part of a Plan (the primitive steps are the other part) and what the IPC 2020
plan format prints. Ids follow the format's habit: primitive steps are 0..n-1 in plan order,
compound tasks come after them; `root` lists the tasks of the initial network.

Planners record a trace while they search (`Trace`, a linked list shared between search
nodes, so recording costs one tuple per step); `from_trace` turns the trace of the solution
into the tree.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:   # the grounded task's: the lifted planners do not import it
    from .task import HtnTask


@dataclass(frozen=True, slots=True)
class Step:
    id: int
    action: str
    args: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Decomposed:
    id: int
    task: str
    args: tuple[str, ...]
    method: str
    children: tuple[int, ...]


@dataclass(frozen=True)
class Decomposition:
    steps: tuple[Step, ...]        # in plan order
    nodes: tuple[Decomposed, ...]  # compound tasks, in the order they were decomposed
    root: tuple[int, ...]          # the initial network's tasks
    # lower-case name -> as the files spell it, for printing (tampcli/lang/spelling.py); None: as is
    spelling: dict[str, str] | None = field(default=None, compare=False)


# A trace is None or (event, previous trace); an event is
#   (DECOMPOSE, node uid, method index, child uids)   or   (APPLY, node uid, action index)
DECOMPOSE = 0
APPLY = 1


def from_trace(htn: HtnTask, trace, root_uid: int) -> Decomposition:
    from .split import is_choice    # a grounded task's: the lifted planners build their tree themselves

    events = []
    while trace is not None:
        events.append(trace[0])
        trace = trace[1]
    events.reverse()
    # a choice task (tampcli/htn/split.py) is not the domain's: its one subtask takes its place
    choice: dict[int, int] = {}
    for event in events:
        if event[0] == DECOMPOSE and is_choice(htn.methods[event[2]].name):
            choice[event[1]] = event[3][0]

    def real(uid: int) -> int:
        while uid in choice:
            uid = choice[uid]
        return uid

    events = [e for e in events if not (e[0] == DECOMPOSE and e[1] in choice)]
    ids: dict[int, int] = {}
    steps = []
    actions = htn.classical.actions
    for event in events:
        if event[0] == APPLY:
            ids[event[1]] = len(steps)
            a = actions[event[2]]
            steps.append(Step(len(steps), a.name, a.args))
    next_id = len(steps)
    for event in events:
        if event[0] == DECOMPOSE and event[1] != root_uid:
            ids[event[1]] = next_id
            next_id += 1
    nodes, root = [], ()
    for event in events:
        if event[0] != DECOMPOSE:
            continue
        _, uid, k, children = event
        child_ids = tuple(ids[real(c)] for c in children)
        if uid == root_uid:
            root = child_ids
            continue
        method = htn.methods[k]
        name, args = htn.task_name(method.task)
        nodes.append(Decomposed(ids[uid], name, args, method.name, child_ids))
    return Decomposition(tuple(steps), tuple(nodes), root)


def to_json(d: Decomposition) -> dict:
    """The tree as plain data, for the run file's /htn/decomposition channel.

    The primitive steps are given by id only, in plan order: their names and arguments are the
    run's /plan steps, so a run file says each step once."""
    return {"root": list(d.root),
            "steps": [s.id for s in d.steps],
            "nodes": [{"id": n.id, "task": n.task, "args": list(n.args), "method": n.method,
                       "subtasks": list(n.children)} for n in d.nodes]}


def from_json(data: dict, steps) -> Decomposition:
    """The inverse of to_json; `steps` are the primitive steps in plan order (anything with
    `action` and `args`, e.g. the run's PlanSteps). Raises ValueError (KeyError, TypeError) on
    data of another shape."""
    ids = [_int(i) for i in data["steps"]]
    steps = list(steps)
    if len(ids) != len(steps):
        raise ValueError(f"it lists {len(ids)} step ids for {len(steps)} plan steps")
    nodes = tuple(Decomposed(_int(n["id"]), _name(n["task"]), tuple(_name(a) for a in n["args"]),
                             _name(n["method"]), tuple(_int(c) for c in n["subtasks"])) for n in data["nodes"])
    return Decomposition(tuple(Step(i, s.action, tuple(s.args)) for i, s in zip(ids, steps)), nodes,
                         tuple(_int(r) for r in data["root"]))


def _int(x) -> int:
    if isinstance(x, bool) or not isinstance(x, int):
        raise TypeError(f"the id {x!r} is not a whole number")
    return x


def _name(x) -> str:
    if not isinstance(x, str):
        raise TypeError(f"{x!r} is not a name")
    return x
