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

from .task import GroundAxiom, Task, makers


def prune_irrelevant(task: Task, ascending: bool = False, drafts: bool = False) -> tuple[Task, tuple[int, int, int]]:
    """The pruned task and how many (facts, actions, axioms) went. `ascending`: every fact tuple of
    the task is in ascending order (build_task makes them so); where no fact goes then, an action
    that loses nothing is kept as it is instead of being made again (freecell p08: 64 of 9,558 go).
    `drafts`: the task's actions are `ActionDraft`s, and so are those of the result."""
    make_action, make_effect = makers(drafts)
    n = len(task.facts)
    actions = task.actions
    pos, neg, relevant = relevance_marks(task)
    keep = [pos[f] or neg[f] for f in range(n)]
    new_id = [-1] * n
    facts = []
    for f in range(n):
        if keep[f]:
            new_id[f] = len(facts)
            facts.append(task.facts[f])

    if ascending and len(facts) == n:
        def ids(fs):
            return fs
    elif ascending:
        # renumbering keeps the order of the facts left, so an ascending tuple stays ascending;
        # actions share many tuples (an action's delete is often its precondition)
        renumbered, left = new_id.__getitem__, (-1).__ne__
        known: dict[tuple, tuple] = {}

        def ids(fs):
            out = known.get(fs)
            if out is None:
                out = known[fs] = tuple(filter(left, map(renumbered, fs)))
            return out
    else:
        def ids(fs):
            out = [new_id[f] for f in fs if keep[f]]
            if len(out) > 1:
                out.sort()
            return tuple(out)

    kept_actions = []
    for a, is_relevant in zip(actions, relevant):
        if not is_relevant:
            continue
        conditional = []
        for ce in a.conditional:
            add, delete = ids(ce.add), ids(ce.delete)
            if add or delete:
                condition, condition_neg = ids(ce.condition), ids(ce.condition_neg)
                same = (add is ce.add and delete is ce.delete and condition is ce.condition
                        and condition_neg is ce.condition_neg)
                conditional.append(ce if same else make_effect((condition, condition_neg, add, delete)))
        old_pre, old_pre_neg, old_add, old_delete = a.pre, a.pre_neg, a.add, a.delete
        pre, pre_neg, add, delete = ids(old_pre), ids(old_pre_neg), ids(old_add), ids(old_delete)
        if pre and add and not set(pre).isdisjoint(add):
            deleted_somewhere = {f for ce in conditional for f in ce.delete}
            add = tuple(f for f in add if f not in pre or f in deleted_somewhere)
        if pre_neg and delete and not set(pre_neg).isdisjoint(delete):
            delete = tuple(f for f in delete if f not in pre_neg)
        if not (add or delete or conditional):
            continue
        if (pre is old_pre and pre_neg is old_pre_neg and add is old_add and delete is old_delete
                and len(conditional) == len(a.conditional)
                and all(new is old for new, old in zip(conditional, a.conditional))):
            kept_actions.append(a)
        else:
            kept_actions.append(make_action((a.name, a.args, pre, pre_neg, add, delete, tuple(conditional), a.cost)))
    kept_axioms = tuple(GroundAxiom(new_id[ax.head], ids(ax.body), ids(ax.body_neg), ax.layer)
                        for ax in task.axioms if keep[ax.head])
    init = 0
    for f in range(n):
        if keep[f] and task.init >> f & 1:
            init |= 1 << new_id[f]
    pruned = Task(task.name, tuple(facts), init, ids(task.goal), ids(task.goal_neg), tuple(kept_actions),
                  kept_axioms, ids(task.derived), task.uses_costs)
    return pruned, (n - len(facts), len(actions) - len(kept_actions), len(task.axioms) - len(kept_axioms))


def relevance_marks(task: Task) -> tuple[bytearray, bytearray, bytearray]:
    """(needed true, needed false, relevant action) flags: the least marking closed under the rules
    of the module docstring, found with a worklist (each fact enters it at most once a polarity),
    so the cost is the size of the task rather than a sweep over it per step of the longest chain."""
    n = len(task.facts)
    actions = task.actions
    pos = bytearray(n)
    neg = bytearray(n)
    relevant = bytearray(len(actions))
    # which actions add / delete each fact unconditionally, and which (action, conditional effect)
    adders: list[list[int]] = [[] for _ in range(n)]
    deleters: list[list[int]] = [[] for _ in range(n)]
    effect_adders: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    effect_deleters: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for i, a in enumerate(actions):
        for f in a.add:
            adders[f].append(i)
        for f in a.delete:
            deleters[f].append(i)
        for c, ce in enumerate(a.conditional):
            for f in ce.add:
                effect_adders[f].append((i, c))
            for f in ce.delete:
                effect_deleters[f].append((i, c))
    axioms_of: dict[int, list[GroundAxiom]] = {}
    for ax in task.axioms:
        axioms_of.setdefault(ax.head, []).append(ax)
    useful_done: set[tuple[int, int]] = set()
    harmful_done: set[tuple[int, int]] = set()
    todo: list[tuple[int, bool]] = []          # (fact, needed true) newly marked

    def mark(facts, flags, polarity):
        for f in facts:
            if not flags[f]:
                flags[f] = 1
                todo.append((f, polarity))

    def useful(i, c):                   # conditional effect c of relevant action i helps
        if (i, c) not in useful_done:
            useful_done.add((i, c))
            ce = actions[i].conditional[c]
            mark(ce.condition, pos, True)
            mark(ce.condition_neg, neg, False)

    def harmful(i, c):                  # it hurts: what keeps it from firing helps
        if (i, c) not in harmful_done:
            harmful_done.add((i, c))
            ce = actions[i].conditional[c]
            mark(ce.condition, neg, False)
            mark(ce.condition_neg, pos, True)

    def make_relevant(i):
        if relevant[i]:
            return
        relevant[i] = 1
        a = actions[i]
        mark(a.pre, pos, True)
        mark(a.pre_neg, neg, False)
        for c, ce in enumerate(a.conditional):     # marks made before it was relevant count too
            if _useful(ce.add, ce.delete, pos, neg):
                useful(i, c)
            if _useful(ce.add, ce.delete, neg, pos):
                harmful(i, c)

    mark(task.goal, pos, True)
    mark(task.goal_neg, neg, False)
    while todo:
        f, needed_true = todo.pop()
        for ax in axioms_of.get(f, ()):
            if needed_true:
                mark(ax.body, pos, True)
                mark(ax.body_neg, neg, False)
            else:
                mark(ax.body, neg, False)
                mark(ax.body_neg, pos, True)
        if needed_true:
            helping, effects_helping, effects_hurting = adders[f], effect_adders[f], effect_deleters[f]
        else:
            helping, effects_helping, effects_hurting = deleters[f], effect_deleters[f], effect_adders[f]
        for i in helping:
            if not relevant[i]:
                make_relevant(i)
        for i, c in effects_helping:
            make_relevant(i)
            useful(i, c)
        for i, c in effects_hurting:
            if relevant[i]:
                harmful(i, c)
    return pos, neg, relevant


def _useful(add, delete, pos, neg) -> bool:
    for f in add:
        if pos[f]:
            return True
    for f in delete:
        if neg[f]:
            return True
    return False
