"""From raw ground actions and axioms to the `Task`: fold constant facts, number the rest.

A basic fact is constant when no action changes it: true if it is initially true and
nothing deletes it (an action that deletes and adds it does not delete it), false if it is initially false and nothing adds it. A derived fact is
constantly false without axioms and constantly true with an axiom whose body is empty.
Constant facts are taken out of every condition (an action, conditional effect or axiom
whose condition they falsify goes with them), which can make more facts constant, so
this runs to a fixpoint. Derived facts that no condition and no goal reads (directly or
through other axioms) are dropped with their axioms. Only the facts left are numbered, in order of their provisional
ids (grouped by predicate, as the domain declares them). Conditional effects with the
same condition are merged, and identical ground actions (disjunctive preconditions can
make them) are kept once; actions with no effect left are dropped, as Fast Downward does.
"""
from __future__ import annotations

from dataclasses import replace

from ..lang.errors import UnsupportedError
from .instantiate import RawTask
from .normalize import FALSE as FALSE_FACT
from .normalize import NormalTask
from .task import GroundAxiom, Task, makers

VARIABLE, TRUE, FALSE = 0, 1, 2


def _statuses(raw: RawTask, actions, axioms) -> bytearray:
    n = len(raw.facts)
    added = bytearray(n)
    deleted = bytearray(n)
    for a in actions:
        adds = a[4]
        for f in adds:
            added[f] = 1
        # add wins over delete: a fact the action also adds unconditionally is not deleted by it
        # (rovers' communicate actions delete and re-add (available ?r): available stays true)
        for f in a[5]:
            if f not in adds:
                deleted[f] = 1
        for _, _, f, is_add in a[6]:
            if is_add:
                added[f] = 1
            elif f not in adds:
                deleted[f] = 1
    status = bytearray(n)
    initial = bytearray(n)
    for f in raw.init:
        initial[f] = 1
    derived = raw.derived
    for f in range(n):
        if f in derived:
            status[f] = FALSE
        elif initial[f]:
            if not deleted[f]:
                status[f] = TRUE
        elif not added[f]:
            status[f] = FALSE
    for head, body, neg, _ in axioms:
        if not body and not neg:
            status[head] = TRUE
        elif status[head] == FALSE:
            status[head] = VARIABLE
    return status


def _fold(status, pos, neg):
    """(positive, negative) without constant facts, or None if the condition cannot hold."""
    pos = _strip(status, pos, FALSE)
    if pos is None:
        return None
    neg = _strip(status, neg, TRUE)
    if neg is None:
        return None
    return pos, neg


def _strip(status, facts, falsifying):
    """`facts` without constant ones, or None if one of them has the status `falsifying`."""
    kept = []
    for f in facts:
        s = status[f]
        if s == VARIABLE:
            kept.append(f)
        elif s == falsifying:
            return None
    return kept


def _fold_actions(status, actions):
    constant = {f for f, s in enumerate(status) if s != VARIABLE}
    untouched = constant.isdisjoint
    out = []
    for a in actions:
        if untouched(a[2]) and untouched(a[3]) and untouched(a[4]) and untouched(a[5]) and not a[6]:
            out.append(a)   # the common case, checked at C speed
            continue
        cond = _fold(status, a[2], a[3])
        if cond is None:
            continue
        add = [f for f in a[4] if status[f] == VARIABLE]
        delete = [f for f in a[5] if status[f] == VARIABLE]
        effects = []
        for c_pos, c_neg, f, is_add in a[6]:
            if status[f] != VARIABLE:
                continue
            c = _fold(status, c_pos, c_neg)
            if c is None:
                continue
            if c[0] or c[1]:
                effects.append((c[0], c[1], f, is_add))
            else:
                (add if is_add else delete).append(f)
        out.append((a[0], a[1], cond[0], cond[1], add, delete, effects, a[7]))
    return out


def _fold_axioms(status, axioms):
    out = []
    for head, body, neg, k in axioms:
        if status[head] != VARIABLE:
            continue
        cond = _fold(status, body, neg)
        if cond is not None:
            out.append((head, cond[0], cond[1], k))
    return out


def build_task(task: NormalTask, raw: RawTask, layer_of: dict[str, int], drafts: bool = False) -> Task:
    """The task, its actions `ActionDraft`s if `drafts` (see task.made)."""
    make_action, make_effect = makers(drafts)
    actions, axioms = raw.actions, raw.axioms
    status = _statuses(raw, actions, axioms)
    while True:
        actions = _fold_actions(status, actions)
        axioms = _fold_axioms(status, axioms)
        new_status = _statuses(raw, actions, axioms)
        # folding never turns a constant fact back into a variable one
        for f, s in enumerate(status):
            if s != VARIABLE:
                new_status[f] = s
        if new_status == status:
            break
        status = new_status

    goal, goal_neg = _fold(status, raw.goal, raw.goal_neg) or (None, None)
    unsolvable = raw.goal_false or goal is None
    if unsolvable:
        goal, goal_neg = [], []
    keep = _relevant(raw, status, actions, axioms, goal, goal_neg)
    axioms = [ax for ax in axioms if keep[ax[0]]]
    facts = []
    new_id = [-1] * len(raw.facts)
    for f, kept in enumerate(keep):
        if kept:
            new_id[f] = len(facts)
            facts.append(raw.facts[f])

    renumber = new_id.__getitem__

    def ids(fs):
        if not fs:
            return ()
        if len(fs) == 1:
            return (new_id[fs[0]],)
        return tuple(sorted(set(map(renumber, fs))))

    def without(deleted, added):
        # add wins over delete, so a fact both added and deleted is only added
        if deleted and added:
            for f in deleted:
                if f in added:
                    return tuple([f for f in deleted if f not in added])
        return deleted

    if unsolvable:   # a fact that never holds, so that every search reports the task unsolvable
        goal_ids, goal_neg_ids = (len(facts),), ()
        facts.append((FALSE_FACT, ()))
    else:
        goal_ids, goal_neg_ids = ids(goal), ids(goal_neg)

    names = [a.name for a in task.actions]
    ground_actions = []
    seen = set()
    unique = _unique_instances(task)
    for schema, args, pre, pre_neg, add, delete, effects, cost in actions:
        if not (add or delete or effects):
            continue
        conditional = ()
        if effects:
            merged: dict[tuple, tuple[list, list]] = {}
            for c_pos, c_neg, f, is_add in effects:
                slot = merged.setdefault((ids(c_pos), ids(c_neg)), ([], []))
                slot[0 if is_add else 1].append(f)
            conditional = []
            for (c, cn), (fa, fd) in merged.items():
                added = ids(fa)
                conditional.append(make_effect((c, cn, added, without(ids(fd), added))))
            conditional = tuple(conditional)
        if cost.__class__ is float and cost.is_integer():
            cost = int(cost)
        if cost < 0:
            raise UnsupportedError(f"action ({' '.join((names[schema], *args))}) has the negative cost {cost}")
        name = names[schema]
        added = ids(add)
        key = (name, args, ids(pre), ids(pre_neg), added, without(ids(delete), added), conditional, cost)
        if unique:
            ground_actions.append(make_action(key))
        elif key not in seen:
            seen.add(key)
            ground_actions.append(make_action(key))

    ground_axioms = [GroundAxiom(new_id[head], ids(body), ids(neg), layer_of[task.axioms[k].predicate])
                     for head, body, neg, k in axioms]
    ground_axioms.sort(key=lambda ax: ax.layer)
    unique_axioms = tuple(dict.fromkeys(ground_axioms))

    derived = tuple(new_id[f] for f in sorted(raw.derived) if keep[f])
    init = 0
    for f in raw.init:
        if keep[f]:
            init |= 1 << new_id[f]
    result = Task(task.name, tuple(facts), init, goal_ids, goal_neg_ids, tuple(ground_actions),
                  unique_axioms, derived, task.uses_costs)
    if unique_axioms:
        result = replace(result, init=result.close(init))
    return result


def _unique_instances(task: NormalTask) -> bool:
    """Whether no two instances can be the same ground action: true unless an action has several
    variants (a disjunctive precondition) or parameters that its arguments do not show (an
    existential one). Two instances of one variant with the same arguments then have the same
    binding, and the model has each binding once; so the set of seen actions can stay empty."""
    names = [a.name for a in task.actions]
    if len(set(names)) < len(names):
        return False
    return all(set(a.params) <= set(a.args) for a in task.actions)


def _relevant(raw: RawTask, status, actions, axioms, goal, goal_neg) -> bytearray:
    """Which facts to keep: every non-constant basic fact, and the non-constant derived facts
    that some condition or the goal reads, directly or through other axioms."""
    derived = raw.derived
    keep = bytearray(len(raw.facts))
    for f, s in enumerate(status):
        if s == VARIABLE and f not in derived:
            keep[f] = 1
    if not derived:
        return keep
    wanted = [*goal, *goal_neg]
    for a in actions:
        wanted.extend(a[2])
        wanted.extend(a[3])
        for c_pos, c_neg, _, _ in a[6]:
            wanted.extend(c_pos)
            wanted.extend(c_neg)
    by_head: dict[int, list] = {}
    for ax in axioms:
        by_head.setdefault(ax[0], []).append(ax)
    while wanted:
        f = wanted.pop()
        if keep[f] or f not in derived:
            continue
        keep[f] = 1
        for _, body, neg, _ in by_head.get(f, ()):
            wanted.extend(body)
            wanted.extend(neg)
    return keep
