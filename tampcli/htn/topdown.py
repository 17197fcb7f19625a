"""Top-down reachability of an HTN problem: the Datalog program that grounds only what the
initial network can be decomposed into.

The bottom-up program of ground.py derives every method whose subtasks can be derived, from
any arguments; a method whose task is never asked for (Minecraft's `build-house-1` over six
free locations, three numbers and a block type) is ground in every combination before the
decomposition graph throws it away. Here the task network drives the grounding, as in
pandaPI's and Lilotane's grounders: a task is *demanded* if the initial network or a demanded
method names it, and

    demand(@root)                                          (the initial network)
    candidate(params) <- demand(its task's args), its precondition's positive literals
    demand(subtask)   <- candidate                         (each subtask, its arguments bound)
    action(params)    <- demand(its primitive task), its precondition's positive literals
    fact              <- action                            (delete-relaxed effects)

so a method's parameters are bound by the task's arguments first and by the reachable facts
next, and the facts are those that demanded actions reach: one least model is the fixpoint
of both. It is sound for progression: every task a decomposition creates and every fact a
plan's prefix makes true is derived (by induction along the plan). The bottom-up condition is
kept in the same program, so that what cannot be decomposed all the way down is dropped too
(Monroe's methods carry their preconditions in a first primitive subtask: demanded alone, they
would be candidates in every combination of their parameters, see `_lent_precondition`):

    prim(a) <- action a;  method <- candidate, each subtask prim(..) or task(..);  task(t) <- method
"""
from __future__ import annotations

from typing import NamedTuple

from ..ground.datalog import Rule
from ..ground.normalize import TYPE_PREFIX
from .rules import ACTION, METHOD_ATOM, PRIM, TASK, axiom_rules, effect_rules, split_literals
from .task import ROOT_TASK

DEMAND = "@demand:"            # Datalog predicate: a compound task is demanded
DEMAND_PRIM = "@demand-prim:"  # Datalog predicate: a primitive task is demanded
CANDIDATE = "@candidate:"      # Datalog predicate: a method instance for a demanded task
ANY = "*"                      # a demanded argument the demanding method leaves open (no object's name)


def top_down_rules(grounder) -> list[Rule]:
    """The program over `grounder`'s normalised actions and methods (a ground._Grounder: its
    `norm`, `networks`, `sigma`, `primitive_names` and `subtask_atom`)."""
    variants: dict[str, list] = {}
    for a in grounder.norm.actions:
        variants.setdefault(a.name, []).append(a)
    schemas: dict[tuple, list] = {}     # demand predicate -> [(index, _Schema)] of what carries it out
    for i, a in enumerate(grounder.norm.actions):
        body, constraints = split_literals(a.precondition)
        if a.name not in grounder.networks:
            schemas.setdefault(DEMAND_PRIM + a.name, []).append((i, _Schema(a.args, body, constraints, ())))
            continue
        task, task_args, net, _ = grounder.networks[a.name]
        sigma = grounder.sigma(a)
        first = _first_subtask(net)
        subtasks = []
        for k, s in enumerate(net.subtasks):
            args = tuple([sigma.get(x, x) for x in s.args])
            lent = _lent_precondition(variants.get(s.task, ()), args, k,
                                      None if k == first else grounder.norm.is_static)
            body += lent[0]
            constraints += lent[1]
            subtasks.append((s.task, args))
        body = list(dict.fromkeys(body))  # a lent type atom is often the method's own
        template = tuple([sigma.get(x, x) for x in task_args])
        schemas.setdefault(DEMAND + task, []).append((i, _Schema(template, body, constraints, tuple(subtasks))))
    open_of = _open_positions(grounder, schemas)
    rules: list[Rule] = []
    for demand, open_positions in open_of.items():
        for i, schema in schemas.get(demand, ()):
            a = grounder.norm.actions[i]
            rules += _projection_rules(grounder, i, a, schema)
            rules += _instance_rules(grounder, i, a, schema, demand, open_of)
    return rules + axiom_rules(grounder.norm.axioms)


def _open_positions(grounder, schemas: dict) -> dict[str, frozenset]:
    """Demand predicate -> the argument positions some demanding method leaves open (its variable
    there bound by nothing but a type), for every predicate the root demands, transitively.
    One set per predicate (the union), so that each method is a candidate once."""
    open_of = {DEMAND + ROOT_TASK: frozenset()}
    todo = [DEMAND + ROOT_TASK]
    while todo:
        demand = todo.pop()
        for _, schema in schemas.get(demand, ()):
            bound = _bound(schema, open_of[demand])
            for task, args in schema.subtasks:
                sub = _demand_predicate(grounder, task)
                wild = open_of.get(sub, frozenset()).union(
                    k for k, t in enumerate(args) if t.startswith("?") and t not in bound)
                if open_of.get(sub) != wild:
                    open_of[sub] = wild
                    todo.append(sub)
    return open_of


def _demand_predicate(grounder, task: str) -> str:
    return (DEMAND_PRIM if task in grounder.primitive_names else DEMAND) + task


def _bound(schema, open_positions) -> set[str]:
    """The variables a candidate binds: the task's arguments but the open ones, and those of the
    precondition's atoms but types (a type binds nothing worth asking for)."""
    bound = _variables(t for k, t in enumerate(schema.template) if k not in open_positions)
    for pred, args in schema.body:
        if not pred.startswith(TYPE_PREFIX):
            bound |= _variables(args)
    return bound


class _Schema(NamedTuple):
    template: tuple[str, ...]                  # the task's (or action's) arguments
    body: list                                 # positive precondition atoms, the lent ones included
    constraints: list
    subtasks: tuple[tuple[str, tuple[str, ...]], ...]   # () for an action


def _variables(terms) -> set[str]:
    return {t for t in terms if t.startswith("?")}


def _instance_rules(grounder, i, a, schema: _Schema, demand: str, open_of: dict) -> list[Rule]:
    """The rules of method (or action) `i` for its demand, whose open positions are ANY."""
    open_positions = open_of[demand]
    demand_atom = (demand, tuple([ANY if k in open_positions else t for k, t in enumerate(schema.template)]))
    if not schema.subtasks and demand.startswith(DEMAND_PRIM):
        return [Rule(f"{ACTION}{i}", a.params, (demand_atom, *schema.body), tuple(schema.constraints))]
    bound = _bound(schema, open_positions)
    body = [atom for atom in schema.body if _variables(atom[1]) <= bound]
    rest = [atom for atom in schema.body if not _variables(atom[1]) <= bound]
    constraints = [c for c in schema.constraints if _variables(c[:2]) <= bound]
    later = [c for c in schema.constraints if not _variables(c[:2]) <= bound]
    candidate = (f"{CANDIDATE}{i}", tuple(p for p in a.params if p in bound))
    rules = [Rule(candidate[0], candidate[1], (demand_atom, *body), tuple(constraints))]
    done = []
    for task, args in schema.subtasks:
        sub = _demand_predicate(grounder, task)
        wild = open_of[sub]
        rules.append(Rule(sub, tuple([ANY if k in wild else t for k, t in enumerate(args)]), (candidate,)))
        done.append(grounder.subtask_atom(task, args))
    rules.append(Rule(f"{METHOD_ATOM}{i}", a.params, (candidate, *done, *rest), tuple(later)))
    return rules


def _projection_rules(grounder, i, a, schema: _Schema) -> list[Rule]:
    """What a derived method or action instance means, whatever demanded it: its task can be done
    (and an action's effects are reachable)."""
    if schema.subtasks or a.name in grounder.networks:
        task = grounder.networks[a.name][0]
        return [Rule(TASK + task, schema.template, ((f"{METHOD_ATOM}{i}", a.params),))]
    head = f"{ACTION}{i}"
    return [Rule(PRIM + a.name, a.args, ((head, a.params),)), *effect_rules(head, a)]


def _first_subtask(net) -> int | None:
    """The position of the subtask every other one is ordered after (the only one nothing
    precedes), if there is one."""
    later = {b for _, b in net.ordering}
    sources = [k for k, s in enumerate(net.subtasks) if s.id not in later]
    return sources[0] if len(sources) == 1 else None


def _lent_precondition(variants, args, position: int, keep=None):
    """(body atoms, constraints): the positive precondition of a method's primitive subtask over
    the subtask's arguments, its atoms those `keep` accepts (None: all). Whenever the method is
    used that action is, so its precondition must be reachable too; asked for here, it binds the
    method's parameters before the method is a candidate. Of a later subtask only the static
    atoms can be asked for: the others may be what the method's own earlier subtasks make true.
    The first subtask (the one every other is ordered after) acts in the state where the method's
    precondition holds, before any descendant of the method, so all of its precondition can
    (Monroe's methods keep their preconditions in such a first action). An action with
    disjunctive variants, or whose arguments do not match plainly, lends nothing."""
    if len(variants) != 1:
        return [], []
    a = variants[0]
    rename = {}
    for term, arg in zip(a.args, args):
        if not term.startswith("?"):
            if term != arg:
                return [], []
        elif rename.setdefault(term, arg) != arg:
            return [], []
    for p in a.params:
        rename.setdefault(p, f"{p}@{position}")  # the action's own variables, apart from the method's
    body, constraints = split_literals(a.precondition)
    if keep is not None:
        body = [atom for atom in body if keep(atom[0])]
    return ([(pred, tuple([rename.get(t, t) for t in terms])) for pred, terms in body],
            [(rename.get(x, x), rename.get(y, y), equal) for x, y, equal in constraints])


def seeds() -> dict[str, list[tuple]]:
    """The initial facts the program adds to the problem's: the root task is demanded."""
    return {DEMAND + ROOT_TASK: [()]}
