"""Backward relevance: take out of a grounded task what cannot matter for reaching its goal.

Relaxed reachability (the grounding) keeps everything the initial state can lead to; much of it
can never help: satellite's images of directions nobody asked for, rovers' analyses of unwanted
samples. Each such action is a branch of every search below it, and a state that differs only
in such facts is a new state. Fast Downward's translator removes them too (its causal-graph
analysis of the variables that influence the goal); this is the same on facts, with polarities.

A literal is relevant when the goal needs it or a relevant rule reads it: the goal's literals;
the precondition of an action with a useful effect; the condition of such an action's conditional
effect that is useful (with the condition's literals as they are) or harmful (with them flipped:
what keeps a harmful effect from firing helps); the bodies of the axioms of a relevant derived
fact (flipped for "not d": d is false when each body fails). An effect is useful when it makes a
relevant literal true (adds a fact needed true, deletes one needed false), harmful when it makes
one false.

What goes:
  - actions with no useful effect: leaving one out of any plan keeps every relevant literal as
    good or better and every condition read in the right direction, so plans stay plans, no
    costlier, and the task stays solvable exactly when it was;
  - facts relevant in neither polarity (nothing reads them), with every effect and axiom on them;
  - conditional effects left with no effect, and effects that change nothing: an add of a fact
    the precondition requires (unless a conditional effect deletes it), a delete of a fact the
    precondition requires false.

Every plan of the pruned task is a plan of the original one with the same cost: the actions
left do the same to every fact that is left, and no condition reads a fact that went.
"""
from __future__ import annotations

from .task import ConditionalEffect, GroundAction, GroundAxiom, Task


def prune_irrelevant(task: Task) -> tuple[Task, tuple[int, int, int]]:
    """The pruned task and how many (facts, actions, axioms) went."""
    n = len(task.facts)
    pos = bytearray(n)           # needed true
    neg = bytearray(n)           # needed false
    for f in task.goal:
        pos[f] = 1
    for f in task.goal_neg:
        neg[f] = 1
    axioms_of: dict[int, list[GroundAxiom]] = {}
    for ax in task.axioms:
        axioms_of.setdefault(ax.head, []).append(ax)
    actions = task.actions
    relevant = bytearray(len(actions))
    # a fact's mark arrives before or after the actions that read it: sweep until nothing changes
    # (a few sweeps: each one follows every chain of preconditions one more step at least)
    changed = True
    while changed:
        changed = False
        for d, axs in axioms_of.items():
            if pos[d] or neg[d]:
                for ax in axs:
                    if pos[d]:
                        changed |= _mark(ax.body, pos) | _mark(ax.body_neg, neg)
                    if neg[d]:
                        changed |= _mark(ax.body, neg) | _mark(ax.body_neg, pos)
        for i, a in enumerate(actions):
            if not relevant[i] and (_useful(a.add, a.delete, pos, neg)
                                    or any(_useful(ce.add, ce.delete, pos, neg) for ce in a.conditional)):
                relevant[i] = 1
                changed = True
                _mark(a.pre, pos)
                _mark(a.pre_neg, neg)
            if relevant[i]:
                for ce in a.conditional:
                    if _useful(ce.add, ce.delete, pos, neg):
                        changed |= _mark(ce.condition, pos) | _mark(ce.condition_neg, neg)
                    if _useful(ce.add, ce.delete, neg, pos):       # harmful
                        changed |= _mark(ce.condition, neg) | _mark(ce.condition_neg, pos)

    keep = [pos[f] or neg[f] for f in range(n)]
    new_id = [-1] * n
    facts = []
    for f in range(n):
        if keep[f]:
            new_id[f] = len(facts)
            facts.append(task.facts[f])

    def ids(fs):
        return tuple(sorted(new_id[f] for f in fs if keep[f]))

    kept_actions = []
    for i, a in enumerate(actions):
        if not relevant[i]:
            continue
        conditional = []
        for ce in a.conditional:
            add, delete = ids(ce.add), ids(ce.delete)
            if add or delete:
                conditional.append(ConditionalEffect(ids(ce.condition), ids(ce.condition_neg), add, delete))
        pre, pre_neg = ids(a.pre), ids(a.pre_neg)
        deleted_somewhere = {f for ce in conditional for f in ce.delete}
        add = tuple(f for f in ids(a.add) if f not in pre or f in deleted_somewhere)
        delete = tuple(f for f in ids(a.delete) if f not in pre_neg)
        if not (add or delete or conditional):
            continue
        kept_actions.append(GroundAction(a.name, a.args, pre, pre_neg, add, delete, tuple(conditional), a.cost))
    kept_axioms = tuple(GroundAxiom(new_id[ax.head], ids(ax.body), ids(ax.body_neg), ax.layer)
                        for ax in task.axioms if keep[ax.head])
    init = 0
    for f in range(n):
        if keep[f] and task.init >> f & 1:
            init |= 1 << new_id[f]
    pruned = Task(task.name, tuple(facts), init, ids(task.goal), ids(task.goal_neg), tuple(kept_actions),
                  kept_axioms, ids(task.derived), task.uses_costs)
    return pruned, (n - len(facts), len(actions) - len(kept_actions), len(task.axioms) - len(kept_axioms))


def _useful(add, delete, pos, neg) -> bool:
    for f in add:
        if pos[f]:
            return True
    for f in delete:
        if neg[f]:
            return True
    return False


def _mark(facts, flags) -> bool:
    new = False
    for f in facts:
        if not flags[f]:
            flags[f] = 1
            new = True
    return new
