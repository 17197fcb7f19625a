"""Landmarks of the delete relaxation, with orderings: facts (and small disjunctions of facts) that
every plan makes true at some point.

Simple landmarks come from Zhu & Givan's label propagation: every fact gets a label, the set of
facts (a bitset) that every relaxed path to it achieves. Initial facts are labelled with
themselves, an operator's label is the union of its preconditions' labels, a fact's label is
itself plus the intersection of its achievers' labels; a worklist reaches the fixpoint, labels
only shrinking once set. The landmarks are the facts in the goals' labels, and l1 in l2's label is
a natural ordering (l1 holds before l2 first does, in every plan).

Then, as in Richter, Helmert & Westphal's RHW method, each landmark is backchained through its
first achievers (achievers whose label does not contain the landmark, so usable before it first
holds): their shared preconditions are landmarks greedy-necessarily ordered before it, and a
precondition predicate that every first achiever needs, with 2 to 4 different facts none of which
holds initially, is a disjunctive landmark ordered before it (`(lifting ?h crate3)` for some hoist).

A landmark's cost is its cheapest achiever's (1 for a derived fact: axioms are free, but a derived
landmark still to reach means work remains).
"""
from __future__ import annotations

from .relaxed import INFINITY, state_facts

MAX_DISJUNCTION = 4


class LandmarkGraph:
    def __init__(self, rt, init: int):
        """Landmarks of reaching rt's goal from `init` (a task state); masks are over rt's facts."""
        task = rt.task
        init = rt.relaxed_state(init)
        label = zhu_givan_labels(rt, init)
        true_bit = 1 << rt.true_fact
        derived = set(task.derived) | {f + rt.n_task_facts for f in task.derived}
        pre_masks = []
        for pre in rt.op_pre:
            m = 0
            for p in pre:
                m |= 1 << p
            pre_masks.append(m & ~true_bit)

        self.reachable = all(label[g] is not None for g in rt.goal)
        self.masks: list[int] = []            # landmark id -> its facts (one for a simple landmark)
        self.parents: list[int] = []          # landmark id -> landmark ids ordered before it (any ordering)
        self.gn_parents: list[int] = []       # landmark id -> landmark ids greedy-necessarily before it
        self.cost: list[int] = []
        self.by_fact: dict[int, int] = {}     # simple landmark fact -> id
        disjunctions: dict[int, int] = {}     # mask -> id
        covered = 0                           # facts in some disjunctive landmark

        def add(mask: int) -> int:
            i = len(self.masks)
            self.masks.append(mask)
            self.parents.append(0)
            self.gn_parents.append(0)
            cheapest = INFINITY
            for f in state_facts(mask):
                if f in derived:
                    cheapest = 1
                    break
                for op in rt.achievers[f]:
                    if rt.op_cost[op] < cheapest and all(label[p] is not None for p in rt.op_pre[op]):
                        cheapest = rt.op_cost[op]
            self.cost.append(0 if cheapest == INFINITY else cheapest)
            return i

        simple = 0
        for g in rt.goal:
            if label[g] is not None:
                simple |= label[g]
        simple &= ~true_bit
        for f in state_facts(simple):
            self.by_fact[f] = add(1 << f)
        for f, i in self.by_fact.items():
            for p in state_facts(label[f] & simple & ~(1 << f)):
                self.parents[i] |= 1 << self.by_fact[p]

        queue = [i for i, mask in enumerate(self.masks) if not mask & init]
        while queue:
            i = queue.pop()
            mask = self.masks[i]
            first = []
            for f in state_facts(mask):
                for op in rt.achievers[f]:
                    if any(label[p] is None for p in rt.op_pre[op]):
                        continue
                    op_label = 0
                    for p in rt.op_pre[op]:
                        op_label |= label[p]
                    if not op_label & mask:
                        first.append(op)
            if not first:
                continue
            shared = pre_masks[first[0]]
            for op in first[1:]:
                shared &= pre_masks[op]
            for f in state_facts(shared):
                j = self.by_fact.get(f)
                if j is None:
                    j = self.by_fact[f] = add(1 << f)
                    if not init >> f & 1:
                        queue.append(j)
                self.gn_parents[i] |= 1 << j
                self.parents[i] |= 1 << j
            groups: dict[str, tuple[int, set]] = {}
            for k, op in enumerate(first):
                for p in rt.op_pre[op]:
                    if init >> p & 1 or p in self.by_fact or p == rt.true_fact:
                        continue
                    predicate = rt.predicate(p)
                    m, users = groups.get(predicate, (0, set()))
                    users.add(k)
                    groups[predicate] = (m | 1 << p, users)
            for m, users in groups.values():
                if len(users) != len(first) or not 1 < m.bit_count() <= MAX_DISJUNCTION:
                    continue
                j = disjunctions.get(m)
                if j is None:
                    if m & covered:
                        continue                  # overlaps another disjunction: keep the graph simple
                    j = disjunctions[m] = add(m)
                    covered |= m
                    queue.append(j)
                self.gn_parents[i] |= 1 << j
                self.parents[i] |= 1 << j

        self.goal = 0                          # landmark ids of the goal facts
        for g in rt.goal:
            if g in self.by_fact:
                self.goal |= 1 << self.by_fact[g]
        self.gn_children = [0] * len(self.masks)
        for i, parents in enumerate(self.gn_parents):
            for j in state_facts(parents):
                self.gn_children[j] |= 1 << i
        self.simple_mask = simple

    def __len__(self) -> int:
        return len(self.masks)

    @property
    def disjunctive(self) -> int:
        return sum(1 for m in self.masks if m.bit_count() > 1)


def zhu_givan_labels(rt, init: int) -> list:
    """Per fact: the bitset of facts on every relaxed path to it, or None where it is unreachable."""
    op_pre, op_eff, fact_ops = rt.op_pre, rt.op_eff, rt.fact_ops
    label: list[int | None] = [None] * rt.n_facts
    start = state_facts(init)
    start.append(rt.true_fact)
    for f in start:
        label[f] = 1 << f
    waiting = list(rt.pre_count)            # unlabelled preconditions per operator
    for f in start:
        for op in fact_ops[f]:
            waiting[op] -= 1
    queue = list(start)
    while queue:
        f = queue.pop()
        for op in fact_ops[f]:
            if waiting[op]:
                continue
            op_label = 0
            for p in op_pre[op]:
                op_label |= label[p]
            for e in op_eff[op]:
                bit = 1 << e
                old = label[e]
                if old is None:
                    label[e] = op_label | bit
                    for later in fact_ops[e]:
                        waiting[later] -= 1
                else:
                    new = old & (op_label | bit)
                    if new == old:
                        continue
                    label[e] = new
                queue.append(e)
    return label
