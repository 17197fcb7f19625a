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
    """A primitive step of the plan: its id (its place in the plan) and ground action."""
    id: int
    action: str
    args: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Decomposed:
    """A compound task of the tree: the method that decomposed it and its subtasks' ids."""
    id: int
    task: str
    args: tuple[str, ...]
    method: str
    children: tuple[int, ...]


@dataclass(frozen=True)
class Decomposition:
    """The whole tree: the plan's steps, the compound tasks, and the initial network's ids."""
    steps: tuple[Step, ...]        # in plan order
    nodes: tuple[Decomposed, ...]  # compound tasks, in the order they were decomposed
    root: tuple[int, ...]          # the initial network's tasks
    # lower-case name -> as the files spell it, for printing (tampcli/lang/spelling.py); None: as is
    spelling: dict[str, str] | None = field(default=None, compare=False)


# A trace is None or (event, previous trace); an event is
#   (DECOMPOSE, node uid, method index, child uids)   or   (APPLY, node uid, action index)
DECOMPOSE = 0
APPLY = 1


def fold_up(x, children, known: dict, combine, pending=None):
    """known[x] as `combine([known[c] for c in children(x)])`, children before their parents, for
    x and every node below it not in `known` (the leaves' values are there from the start). On a
    stack of its own, not Python's: a decomposition can be thousands of tasks deep (Towers). A node
    met again on its own way down (a cycle) counts as `pending` there."""
    stack = [(x, False)]
    while stack:
        y, below_done = stack.pop()
        if below_done:
            known[y] = combine([known[c] for c in children(y)])
        elif y not in known:
            known[y] = pending
            stack.append((y, True))
            stack.extend((c, False) for c in children(y) if c not in known)
    return known[x]


def events_of(trace) -> list:
    """The events of a trace, first first."""
    events = []
    while trace is not None:
        events.append(trace[0])
        trace = trace[1]
    events.reverse()
    return events


def assemble(events, root_uid: int, step_of, node_of) -> Decomposition:
    """The tree of a solution's events: `step_of(event)` gives an APPLY event's (action, args),
    `node_of(event)` a DECOMPOSE event's (task, args, method, child uids). Steps are numbered in
    plan order, then the compound tasks in the order they were decomposed."""
    ids: dict[int, int] = {}
    steps = []
    for event in events:
        if event[0] == APPLY:
            ids[event[1]] = len(steps)
            steps.append(Step(len(steps), *step_of(event)))
    decomposed = [e for e in events if e[0] == DECOMPOSE]
    for event in decomposed:
        if event[1] != root_uid:
            ids[event[1]] = len(ids)
    nodes, root = [], ()
    for event in decomposed:
        task, args, method, children = node_of(event)
        child_ids = tuple(ids[c] for c in children)
        if event[1] == root_uid:
            root = child_ids
        else:
            nodes.append(Decomposed(ids[event[1]], task, args, method, child_ids))
    return Decomposition(tuple(steps), tuple(nodes), root)


def from_trace(htn: HtnTask, trace, root_uid: int) -> Decomposition:
    """The tree of a grounded planner's solution (events name actions and methods by index)."""
    from .split import is_choice    # a grounded task's: the lifted planners build their tree themselves

    events = events_of(trace)
    # a choice task (tampcli/htn/split.py) is not the domain's: its one subtask takes its place
    choice: dict[int, int] = {}
    for event in events:
        if event[0] == DECOMPOSE and is_choice(htn.methods[event[2]].name):
            choice[event[1]] = event[3][0]

    def real(uid: int) -> int:
        while uid in choice:
            uid = choice[uid]
        return uid

    actions = htn.classical.actions

    def step_of(event):
        a = actions[event[2]]
        return a.name, a.args

    def node_of(event):
        method = htn.methods[event[2]]
        name, args = htn.task_name(method.task)
        return name, args, method.name, tuple(real(c) for c in event[3])

    events = [e for e in events if not (e[0] == DECOMPOSE and e[1] in choice)]
    return assemble(events, root_uid, step_of, node_of)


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
