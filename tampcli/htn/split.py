"""Choosing a subtask's own parameters later: a lifted rewrite of the methods before grounding.

A method parameter that occurs in one subtask only (not in the method's task, its
precondition, its constraints or another subtask) is a choice that concerns that subtask
alone. Grounded as it stands, every combination of such choices is a ground method of its
own: woodworking's initial network has ten of them over five subtasks and grounds into
49,392 networks, all of which a progression planner generates (and evaluates) at its first
step. So each such subtask `(t ?a ?f)`, with `?f` its own parameters, becomes a choice task

    (@choose:METHOD:ID ?a)  with one method  (@choose:METHOD:ID ?a ?f) -> (t ?a ?f)

and the method loses `?f`: the product of the choices becomes their sum, each made when the
planner reaches that subtask. Plans do not change: the decomposition tree splices the choice
tasks out (tampcli/htn/decomposition.py), so it names only the domain's own methods.
"""
from __future__ import annotations

import dataclasses
from dataclasses import replace

from ..lang.hddl_model import (
    HtnDomain,
    HtnProblem,
    Method,
    Subtask,
    TaskDef,
    TaskNetwork,
)
from ..lang.model import Loc, TypedName, is_variable

CHOICE = "@choose:"   # prefix of the choice tasks and their methods


def is_choice(name: str) -> bool:
    return name.startswith(CHOICE)


def _variables(x, out: set[str]) -> set[str]:
    """Every variable written anywhere in `x` (bound ones too: over-counting only splits less)."""
    if isinstance(x, str):
        if is_variable(x):
            out.add(x)
    elif isinstance(x, Loc):
        pass
    elif isinstance(x, (tuple, list, frozenset, set)):
        for y in x:
            _variables(y, out)
    elif dataclasses.is_dataclass(x):
        for f in dataclasses.fields(x):
            _variables(getattr(x, f.name), out)
    return out


def _split_network(owner: str, params: tuple[TypedName, ...], fixed: set[str], net: TaskNetwork):
    """(kept parameters, new network, [(TaskDef, Method)] of the choice tasks) for one network;
    `fixed` are the variables used outside the network's subtasks (task arguments, precondition)."""
    used_outside = set(fixed)
    _variables(net.constraints, used_outside)
    used_outside.update(tc.variable for tc in net.type_constraints)
    occurrences: dict[str, int] = {}
    for s in net.subtasks:
        for v in {a for a in s.args if is_variable(a)}:
            occurrences[v] = occurrences.get(v, 0) + 1
    typed = {p.name: p for p in params}
    own = {v for v, n in occurrences.items() if n == 1 and v not in used_outside and v in typed}
    if not own:
        return params, net, []
    subtasks, choices, moved = [], [], set()
    for s in net.subtasks:
        mine = [a for a in dict.fromkeys(s.args) if a in own]
        if not mine or any(is_variable(a) and a not in typed for a in s.args):
            subtasks.append(s)
            continue
        name = f"{CHOICE}{owner}:{s.id}"
        kept = [a for a in dict.fromkeys(s.args) if is_variable(a) and a not in own]
        task = TaskDef(name, tuple(typed[a] for a in kept))
        method = Method(name, tuple(typed[a] for a in kept + mine), name, tuple(kept),
                        network=TaskNetwork((Subtask("s", s.task, s.args, named=False),), ordered=True))
        choices.append((task, method))
        subtasks.append(Subtask(s.id, name, tuple(kept), s.named, s.loc))
        moved.update(mine)
    return tuple(p for p in params if p.name not in moved), replace(net, subtasks=tuple(subtasks)), choices


def split_choices(domain: HtnDomain, problem: HtnProblem) -> tuple[HtnDomain, HtnProblem]:
    """The domain and problem with each subtask's own parameters moved into a choice task."""
    tasks, methods = list(domain.tasks), []
    for m in domain.methods:
        fixed = _variables(m.precondition, {a for a in m.task_args if is_variable(a)})
        params, net, choices = _split_network(m.name, m.params, fixed, m.network)
        methods.append(replace(m, params=params, network=net) if choices else m)
        for task, method in choices:
            tasks.append(task)
            methods.append(method)
    if problem.htn is not None:
        params, net, choices = _split_network("@root", problem.htn_params, set(), problem.htn)
        if choices:
            problem = replace(problem, htn=net, htn_params=params)
            for task, method in choices:
                tasks.append(task)
                methods.append(method)
    if len(methods) == len(domain.methods):
        return domain, problem
    return replace(domain, tasks=tuple(tasks), methods=tuple(methods)), problem
