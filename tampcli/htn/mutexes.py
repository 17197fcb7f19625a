"""Pairs of facts that no reachable state holds together: the h^2 mutexes (Haslum and Geffner 2000).

A pair is reachable if the initial state has it, or some action whose precondition is pairwise
reachable adds both facts, or adds one and leaves the other, which it may hold beside its whole
precondition. The least fixpoint leaves out exactly the h^2 mutexes. Negative preconditions
are ignored and every conditional add counts as an add and no conditional delete as a delete:
relaxing only adds pairs, so a pair left out is still unreachable. States of an HTN problem are
states of its classical task, so the mutexes hold in every network's state too.

`mutexes(task, max_work)` is None for a task with axioms (their derived facts are not added by
actions) or when the fixpoint would cost more than `max_work` action visits (it is run whole or
not at all: pairs not reached yet are not mutexes).
"""
from __future__ import annotations

from ..ground.task import Task, facts_of


def may_add(action) -> int:
    """The facts an action adds, conditionally or not: what it may add."""
    add = action.add_mask
    for ce in action.conditional:
        add |= ce.add_mask
    return add


def mutexes(task: Task, max_work: int = 300_000) -> list[int] | None:
    """Per fact, the bitset of the facts it is mutex with (an unreachable fact is mutex with all)."""
    if task.axioms or len(task.actions) * 8 > max_work:   # a fixpoint takes some rounds: do not start one
        return None
    n = len(task.facts)
    everything = (1 << n) - 1
    actions = []
    for a in task.actions:
        add = may_add(a)
        actions.append((a.pre_mask, facts_of(a.pre_mask), add, facts_of(add), a.delete_mask & ~add))
    reach = task.init
    pair = [0] * n
    for p in facts_of(reach):
        pair[p] = reach
    work = 0
    changed = True
    while changed:
        changed = False
        work += len(actions)
        if work > max_work:
            return None
        for pre, pre_facts, add, add_facts, delete in actions:
            if pre & ~reach:
                continue
            together = reach & ~delete          # what may hold beside the whole precondition
            for p in pre_facts:
                together &= pair[p]
                if pre & ~pair[p]:
                    break
            else:
                for p in add_facts:
                    new = (together | add) & ~pair[p]
                    if new:
                        changed = True
                        pair[p] |= new
                        for q in facts_of(new):
                            pair[q] |= 1 << p
                reach |= add
    return [everything & ~pair[p] for p in range(n)]
