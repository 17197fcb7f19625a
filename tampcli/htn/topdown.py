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

from ..ground.datalog import Rule
from .ground import ACTION, METHOD_ATOM, PRIM, TASK, split_literals
from .task import ROOT_TASK

DEMAND = "@demand:"            # Datalog predicate: a compound task is demanded
DEMAND_PRIM = "@demand-prim:"  # Datalog predicate: a primitive task is demanded
CANDIDATE = "@candidate:"      # Datalog predicate: a method instance for a demanded task


def top_down_rules(grounder) -> list[Rule]:
    """The program over `grounder`'s normalised actions and methods (a ground._Grounder)."""
    rules = []
    variants: dict[str, list] = {}
    for a in grounder.norm.actions:
        variants.setdefault(a.name, []).append(a)
    for i, a in enumerate(grounder.norm.actions):
        body, constraints = split_literals(a.precondition)
        if a.name in grounder.networks:
            task, task_args, net, _ = grounder.networks[a.name]
            sigma = grounder.sigma(a)
            first = _first_subtask(net)
            if first is not None:
                s = net.subtasks[first]
                lent = _lent_precondition(variants.get(s.task, ()), [sigma.get(x, x) for x in s.args])
                body += lent[0]
                constraints += lent[1]
            candidate = (f"{CANDIDATE}{i}", a.params)
            rules.append(Rule(candidate[0], a.params, (_demand(grounder, task, task_args, sigma), *body),
                              tuple(constraints)))
            done = []
            for s in net.subtasks:
                rules.append(Rule(*_demand(grounder, s.task, s.args, sigma), (candidate,)))
                done.append(grounder.subtask_atom(s.task, [sigma.get(x, x) for x in s.args]))
            head = f"{METHOD_ATOM}{i}"
            rules.append(Rule(head, a.params, (candidate, *done)))
            rules.append(Rule(TASK + task, tuple([sigma.get(x, x) for x in task_args]), ((head, a.params),)))
            continue
        head = f"{ACTION}{i}"
        rules.append(Rule(head, a.params, ((DEMAND_PRIM + a.name, a.args), *body), tuple(constraints)))
        rules.append(Rule(PRIM + a.name, a.args, ((head, a.params),)))
        rules += grounder.effect_rules(head, a)
    return rules + grounder.axiom_rules()


def _first_subtask(net) -> int | None:
    """The position of the subtask every other one is ordered after (the only one nothing
    precedes), if there is one."""
    later = {b for _, b in net.ordering}
    sources = [k for k, s in enumerate(net.subtasks) if s.id not in later]
    return sources[0] if len(sources) == 1 else None


def _lent_precondition(variants, args):
    """(body atoms, constraints): the positive precondition of a method's first subtask, if it is
    primitive, over the subtask's arguments. Whenever the method is used that action is, in the
    state where the method's precondition holds (no descendant of the method acts before it), so
    its precondition must be reachable from what the rest reaches; asked for here, it binds the
    method's parameters before the method is a candidate (Monroe's methods keep their
    preconditions in such a first action). A later subtask lends nothing: what it needs may be
    what the method's own earlier subtasks make true. Nor does an action with disjunctive
    variants, or whose arguments do not match plainly."""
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
        rename.setdefault(p, f"{p}@first")  # the action's own variables, apart from the method's
    body, constraints = split_literals(a.precondition)
    return ([(pred, tuple([rename.get(t, t) for t in terms])) for pred, terms in body],
            [(rename.get(x, x), rename.get(y, y), equal) for x, y, equal in constraints])


def _demand(grounder, task: str, args, sigma: dict) -> tuple[str, tuple[str, ...]]:
    prefix = DEMAND_PRIM if task in grounder.primitive_names else DEMAND
    return (prefix + task, tuple([sigma.get(x, x) for x in args]))


def seeds() -> dict[str, list[tuple]]:
    """The initial facts the program adds to the problem's: the root task is demanded."""
    return {DEMAND + ROOT_TASK: [()]}
