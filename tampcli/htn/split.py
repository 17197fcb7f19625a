"""Choosing a subtask's own parameters later: a lifted rewrite of the methods before grounding.

A method parameter that occurs in one subtask only (not in the method's task, its
precondition, its constraints or another subtask) is a choice that concerns that subtask
alone. Grounded as it stands, every combination of such choices is a ground method of its
own: woodworking's initial network has ten of them over five subtasks and grounds into
49,392 networks, all of which a progression planner generates (and evaluates) at its first
step. So each such subtask `(t ?a ?f)`, with `?f` its own parameters, becomes a choice task

    (@choose:METHOD:ID ?a)  with one method  (@choose:METHOD:ID ?a ?f) -> (t ?a ?f)

and the method loses `?f`: the product of the choices becomes their sum, each made when the
planner reaches that subtask. A parameter the method's precondition names only in static
literals (no action changes their predicate, so they are as true later as now) over that
subtask's arguments still counts as the subtask's own: those literals go with it into the choice
method's precondition (childsnack's `(no_gluten_bread ?b)` for `(make_sandwich_no_gluten ?s ?b ?c)`).
Plans do not change: the decomposition tree splices the choice tasks out
(tampcli/htn/decomposition.py), so it names only the domain's own methods.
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
from ..lang.model import TRUE, And, Atom, Loc, Not, TypedName, conjuncts, is_variable
from ..lang.stream_checks import changed_predicates
from .method_action import CHOICE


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



def _static_literal(f, changed: frozenset[str]) -> bool:
    atom = f.formula if isinstance(f, Not) else f
    return isinstance(atom, Atom) and atom.predicate not in changed


def _split_network(owner: str, params: tuple[TypedName, ...], fixed: set[str], net: TaskNetwork, movable=()):
    """(kept parameters, new network, [(TaskDef, Method)] of the choice tasks, precondition
    conjuncts moved into them) for one network; `fixed` are the variables used outside the
    network's subtasks (task arguments, precondition), `movable` the static precondition literals
    whose variables are not counted in `fixed`."""
    used_outside = set(fixed)
    _variables(net.constraints, used_outside)
    used_outside.update(tc.variable for tc in net.type_constraints)
    occurrences: dict[str, int] = {}
    home: dict[str, set[str]] = {}          # own candidate -> the variables of its subtask
    for s in net.subtasks:
        args = {a for a in s.args if is_variable(a)}
        for v in args:
            occurrences[v] = occurrences.get(v, 0) + 1
            home[v] = args
    typed = {p.name: p for p in params}
    own = {v for v, n in occurrences.items() if n == 1 and v not in used_outside and v in typed}
    for s in net.subtasks:                  # a subtask with a variable that is no parameter stays
        if any(is_variable(a) and a not in typed for a in s.args):
            own -= set(s.args)
    literal_vars = [_variables(c, set()) for c in movable]
    changed = True
    while changed:                          # a literal reaching beyond its subtask pins its variables
        changed = False
        for vs in literal_vars:
            mine = vs & own
            if mine and not all(vs <= home[v] for v in mine):
                own -= mine
                changed = True
    kept_literals = [c for c, vs in zip(movable, literal_vars) if not vs & own]
    if not own:
        return params, net, [], ()
    subtasks, choices, moved = [], [], set()
    for s in net.subtasks:
        mine = [a for a in dict.fromkeys(s.args) if a in own]
        if not mine:
            subtasks.append(s)
            continue
        name = f"{CHOICE}{owner}:{s.id}"
        kept = [a for a in dict.fromkeys(s.args) if is_variable(a) and a not in own]
        task = TaskDef(name, tuple(typed[a] for a in kept))
        literals = [c for c, vs in zip(movable, literal_vars) if vs & set(mine)]
        method = Method(name, tuple(typed[a] for a in kept + mine), name, tuple(kept),
                        precondition=literals[0] if len(literals) == 1 else And(tuple(literals)),
                        network=TaskNetwork((Subtask("s", s.task, s.args, named=False),), ordered=True))
        choices.append((task, method))
        subtasks.append(Subtask(s.id, name, tuple(kept), s.named, s.loc))
        moved.update(mine)
    return (tuple(p for p in params if p.name not in moved), replace(net, subtasks=tuple(subtasks)), choices,
            tuple(kept_literals))


def split_choices(domain: HtnDomain, problem: HtnProblem) -> tuple[HtnDomain, HtnProblem]:
    """The domain and problem with each subtask's own parameters moved into a choice task."""
    tasks, methods = list(domain.tasks), []
    changed = changed_predicates(domain) | {a.predicate for a in domain.axioms}
    for m in domain.methods:
        fixed = {a for a in m.task_args if is_variable(a)}
        movable, rest = [], []
        for c in conjuncts(m.precondition):
            (movable if _static_literal(c, changed) else rest).append(c)
        _variables(rest, fixed)
        params, net, choices, kept_literals = _split_network(m.name, m.params, fixed, m.network, movable)
        if choices:
            staying = {id(c) for c in (*rest, *kept_literals)}
            parts = [c for c in conjuncts(m.precondition) if id(c) in staying]
            precondition = parts[0] if len(parts) == 1 else And(tuple(parts)) if parts else TRUE
            methods.append(replace(m, params=params, network=net, precondition=precondition))
        else:
            methods.append(m)
        for task, method in choices:
            tasks.append(task)
            methods.append(method)
    if problem.htn is not None:
        params, net, choices, _ = _split_network("@root", problem.htn_params, set(), problem.htn)
        if choices:
            problem = replace(problem, htn=net, htn_params=params)
            for task, method in choices:
                tasks.append(task)
                methods.append(method)
    if len(methods) == len(domain.methods):
        return domain, problem
    return replace(domain, tasks=tuple(tasks), methods=tuple(methods)), problem
