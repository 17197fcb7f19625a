"""Which facts a task network can read: duplicate detection up to the facts that still matter.

htn-dfs expands each (state, network) once. Two states that differ only in facts the network
can neither read nor must make true behave alike: every decomposition of the network applies
in one exactly when it applies in the other (method and action preconditions, and the
conditions of conditional effects, read only facts in `read[task]` of some task of the
network), it writes the same facts in both, and at the end the goal holds in both or in
neither (goal facts are always kept). So a node whose state, cut down to
`read(network) | goal facts`, was seen with the same network before has nothing new below it:
pruning it is sound and loses no plan (a plan below it is, step for step, a plan below the
first). Two states differ in such facts where the network has moved on: Woodworking's
colour of a part already done, machines chosen for it. Not for tasks with axioms (a derived
fact reads its axioms' bodies).

`read[task]`, like heuristics.NeededFacts' `producible`, is a least fixpoint up the task
decomposition graph (`up_the_hierarchy`), and each cell of htn-dfs's network ORs in its task's,
so a network's mask costs O(1).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:      # the lifted planner's needed_facts has no use for the grounded task
    from .task import HtnTask


def up_the_hierarchy(htn: HtnTask, own: list[int], of_method=None) -> list[int]:
    """Per task, `own[task]` OR-ed with that of every task some decomposition of it may reach
    (and with `of_method(method)` of every method it may use)."""
    masks = list(own)
    usable = [htn.methods[k] for ks in htn.methods_of for k in ks]
    changed = True
    while changed:   # decomposition graph fixpoint
        changed = False
        for m in usable:
            new = masks[m.task] | (of_method(m) if of_method else 0)
            for sub in m.subtasks:
                new |= masks[sub]
            if new != masks[m.task]:
                masks[m.task] = new
                changed = True
    return masks


def read_masks(htn: HtnTask) -> list[int] | None:
    """Per task, the facts that it or anything it decomposes into reads (None with axioms)."""
    cl = htn.classical
    if cl.axioms:
        return None
    own = [0] * (htn.n_primitive + len(htn.compound))
    for t, variants in enumerate(htn.primitive_actions):
        for i in variants:
            a = cl.actions[i]
            own[t] |= a.pre_mask | a.pre_neg_mask
            for ce in a.conditional:
                own[t] |= ce.condition_mask | ce.condition_neg_mask
    return up_the_hierarchy(htn, own, lambda m: m.pre_mask | m.pre_neg_mask)


def common_precondition(achievers, fact: int) -> int:
    """The facts every one of `achievers` needs to add `fact` (a bit): sound to require before the
    fact is added, whichever of them adds it. 0 where one adds it only conditionally."""
    common = -1
    for a in achievers:
        if not a.add_mask & fact:
            return 0
        common &= a.pre_mask
    return common if achievers else 0


def needed_facts(goal: int, state: int, before: dict, cache: dict) -> int:
    """The facts of `goal` that `state` lacks and, backward, what `before` (a fact's bit -> what every
    achiever of it needs first) says they need and the state lacks: each must be added later.
    Memoised in `cache` per state (up to 100,000 states)."""
    found = cache.get(state)
    if found is not None:
        return found
    needed = todo = goal & ~state
    while todo:
        low = todo & -todo
        todo ^= low
        new = before.get(low, 0) & ~state & ~needed
        needed |= new
        todo |= new
    if len(cache) < 100_000:
        cache[state] = needed
    return needed
