"""The decomposition tree of an HTN plan: which method decomposed each task into which subtasks.

It is the HTN part of a Plan (the primitive steps are the other part) and what the IPC 2020
plan format prints. Ids follow the format's habit: primitive steps are 0..n-1 in plan order,
compound tasks come after them; `root` lists the tasks of the initial network.

Planners record a trace while they search (`Trace`, a linked list shared between search
nodes, so recording costs one tuple per step); `from_trace` turns the trace of the solution
into the tree.
"""
from __future__ import annotations

from dataclasses import dataclass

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

    def to_ipc(self) -> str:
        from .ipc_format import write_plan

        return write_plan(self)


# A trace is None or (event, previous trace); an event is
#   (DECOMPOSE, node uid, method index, child uids)   or   (APPLY, node uid, action index)
DECOMPOSE = 0
APPLY = 1


def from_trace(htn: HtnTask, trace, root_uid: int) -> Decomposition:
    events = []
    while trace is not None:
        events.append(trace[0])
        trace = trace[1]
    events.reverse()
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
        child_ids = tuple(ids[c] for c in children)
        if uid == root_uid:
            root = child_ids
            continue
        method = htn.methods[k]
        name, args = htn.task_name(method.task)
        nodes.append(Decomposed(ids[uid], name, args, method.name, child_ids))
    return Decomposition(tuple(steps), tuple(nodes), root)


def to_json(d: Decomposition) -> dict:
    """The tree as plain data, for the run file's decomposition channel."""
    return {"steps": [[s.id, s.action, list(s.args)] for s in d.steps],
            "nodes": [[n.id, n.task, list(n.args), n.method, list(n.children)] for n in d.nodes],
            "root": list(d.root)}


def from_json(data: dict) -> Decomposition:
    return Decomposition(tuple(Step(i, a, tuple(args)) for i, a, args in data["steps"]),
                         tuple(Decomposed(i, t, tuple(args), m, tuple(c)) for i, t, args, m, c in data["nodes"]),
                         tuple(data["root"]))
