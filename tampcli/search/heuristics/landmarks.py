"""Landmarks of the delete relaxation, with orderings: facts (and small disjunctions of facts) that
every plan makes true at some point.

Zhu & Givan's label propagation gives every fact a label, the set of facts (a bitset) that every
relaxed path to it achieves. Initial facts are labelled with themselves, an operator's label is
the union of its preconditions' labels, a fact's label is itself plus the intersection of its
achievers' labels; a worklist reaches the fixpoint, labels only shrinking once set. l1 in l2's
label is a natural ordering (l1 holds before l2 first does, in every plan).

Then, as in Richter, Helmert & Westphal's RHW method, each landmark is backchained through its
first achievers (achievers whose label does not contain the landmark, so usable before it first
holds): their shared preconditions are landmarks greedy-necessarily ordered before it, and a
precondition predicate that every first achiever needs, with 2 to 4 different facts none of which
holds initially, is a disjunctive landmark ordered before it (`(lifting ?h crate3)` for some hoist).

Which facts are the simple landmarks is the factory's choice (`FACTORIES`): "zg", the default,
takes every fact of the goals' labels and backchains from all of them; "rhw" takes only the goals
and what backchaining from them finds, as RHW (Fast Downward's lm_rhw, which its lama-first uses)
does. The labels order both. On thoughtful-mco14 p13_7_56, "zg" has 24 (talonplayable c) landmarks
no backchaining reaches, and with the greedy-necessary orderings they mislead the count (figures:
docs/performance.md, session 25).

A landmark's cost is its cheapest achiever's (1 for a derived fact: axioms are free, but a derived
landmark still to reach means work remains).

Last, reasonable orderings (Hoffmann, Porteous & Sebastia 2004, as LAMA uses them): a before b when
achieving a would destroy b, so that a plan reaching b first has to reach it again. Between simple
landmarks of the task's own facts: a goal b after every landmark that interferes with it, and any
other b after the landmarks that interfere with it and are ordered before something b is ordered
before. a interferes with b when every action adding a deletes b, when a and b cannot hold at once,
or when something greedy-necessarily before a cannot hold with b. "Cannot hold at once" comes from
the invariants found here: a predicate whose facts, grouped by all arguments but one, have at most
one true member per group initially and after every action (an action adding a member deletes
one it requires), like (at truck ?place) or (pointing sat ?dir); a group may take one fact of
another predicate over exactly its other arguments, like (in pkg) with (at pkg ?place) or
(unused part) with (treatment part ?t). Kept apart from `parents`: they
are heuristic (a plan may well reach b first), and an ordering that would close a cycle is dropped.
"""
from __future__ import annotations

from collections import deque

from .relaxed import INFINITY, state_facts

MAX_DISJUNCTION = 4
FACTORIES = ("zg", "rhw")      # the simple landmarks: every fact of the goals' labels, or the backchained ones


class LandmarkGraph:
    def __init__(self, rt, init: int, factory: str = "zg"):
        """Landmarks of reaching rt's goal from `init` (a task state); masks are over rt's facts."""
        if factory not in FACTORIES:
            from ...lang.errors import UsageError

            raise UsageError(f"landmark factory {factory!r}: one of {', '.join(FACTORIES)}")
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
        goal_facts = set(rt.goal)
        for f in state_facts(simple):
            if factory == "zg" or f in goal_facts:
                self.by_fact[f] = add(1 << f)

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

        # natural orderings between the simple landmarks of the labels (after backchaining: "rhw"
        # finds its landmarks there)
        for f, i in self.by_fact.items():
            if simple >> f & 1:
                for p in state_facts(label[f] & simple & ~(1 << f)):
                    j = self.by_fact.get(p)
                    if j is not None:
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
        self.reasonable: list[int] = [0] * len(self.masks)   # landmark id -> landmark ids reasonably before it
        self._reasonable_orderings(rt, init)

    def _reasonable_orderings(self, rt, init: int) -> None:
        task = rt.task
        n = rt.n_task_facts
        derived = set(task.derived)
        simple = {f: i for f, i in self.by_fact.items() if f < n and f not in derived}
        if len(simple) < 2:
            return
        goal = set(task.goal)
        deleted_by_all = _deleted_by_every_achiever(task, set(simple))
        group = _exclusive_groups(task, init)

        # a interferes with b when every achiever of a deletes b, when a and b share a group, or when
        # a simple landmark greedy-necessarily before a shares one with b; found from b's side, so
        # that many goals do not test every pair of landmarks
        members: dict[tuple, list[int]] = {}    # group -> its facts
        for f, groups in group.items():
            for g in groups:
                members.setdefault(g, []).append(f)
        after: dict[int, list[int]] = {}        # fact c -> the simple landmarks c is greedy-necessarily before
        for f, i in simple.items():
            for j in state_facts(self.gn_parents[i]):
                c = self.masks[j].bit_length() - 1
                if self.masks[j].bit_count() == 1 and c in simple:
                    after.setdefault(c, []).append(f)
        deleting: dict[int, list[int]] = {}     # fact -> the simple landmarks every achiever of which deletes it
        for a, deleted in deleted_by_all.items():
            for f in state_facts(deleted):
                deleting.setdefault(f, []).append(a)

        def interfering(b) -> set[int]:
            """The simple landmarks other than b that interfere with b."""
            out = set(deleting.get(b, ()))
            for g in group.get(b, ()):
                for x in members[g]:
                    if x != b:
                        if x in simple:
                            out.add(x)
                        out.update(after.get(x, ()))
            out.discard(b)
            return out

        # ancestors over every ordering, so that no ordering added closes a cycle
        count = len(self.masks)
        ancestors = [0] * count
        order = _topological(self.parents)
        if order is None:
            return
        for i in order:
            for j in state_facts(self.parents[i]):
                ancestors[i] |= ancestors[j] | 1 << j
        children = [0] * count
        for i, parents in enumerate(self.parents):
            for j in state_facts(parents):
                children[j] |= 1 << i
        # what must hold before a landmark or anything after it, by the sound orderings
        needed_before = ancestors[:]
        for i in reversed(order):
            for k in state_facts(children[i]):
                needed_before[i] |= needed_before[k]

        def order_before(a_id, b_id):
            if a_id == b_id or ancestors[a_id] >> b_id & 1 or ancestors[b_id] >> a_id & 1:
                return                          # already ordered, or the ordering would close a cycle
            if needed_before[a_id] >> b_id & 1:
                # b must hold before a or something after a anyway: gating b on a would hold back
                # whatever needs b first (the truck that must come back where it loads), and b
                # lost again is counted by "needed again" where that applies
                return
            self.reasonable[b_id] |= 1 << a_id
            gained = ancestors[a_id] | 1 << a_id
            for k in range(count):
                if k == b_id or ancestors[k] >> b_id & 1:
                    ancestors[k] |= gained

        position = {f: k for k, f in enumerate(simple)}
        for b, b_id in simple.items():
            if init >> b & 1:
                continue                        # holds already: accepted at the start whatever comes after
            if b in goal:
                candidates = sorted(interfering(b), key=position.__getitem__)
            else:
                candidates = []
                for child in state_facts(children[b_id]):
                    for j in state_facts(self.parents[child]):
                        mask = self.masks[j]
                        if mask.bit_count() == 1 and mask.bit_length() - 1 in simple:
                            candidates.append(mask.bit_length() - 1)
                if candidates:
                    others = interfering(b)
                    candidates = [a for a in candidates if a in others]
            for a in dict.fromkeys(candidates):
                order_before(simple[a], b_id)

    def __len__(self) -> int:
        return len(self.masks)

    @property
    def disjunctive(self) -> int:
        return sum(1 for m in self.masks if m.bit_count() > 1)


def _topological(parents: list[int]) -> list[int] | None:
    """Landmark ids, each after its parents; None if the orderings have a cycle."""
    left = [p.bit_count() for p in parents]
    children = [[] for _ in parents]
    for i, p in enumerate(parents):
        for j in state_facts(p):
            children[j].append(i)
    ready = [i for i, k in enumerate(left) if not k]
    out = []
    while ready:
        i = ready.pop()
        out.append(i)
        for c in children[i]:
            left[c] -= 1
            if not left[c]:
                ready.append(c)
    return out if len(out) == len(parents) else None


def _achieving(task):
    """(fact, the facts deleted when an action adds it) for every way an action adds a fact."""
    for a in task.actions:
        for f in a.add:
            yield f, a.delete_mask
        for ce in a.conditional:
            for f in ce.add:
                yield f, (a.delete_mask | ce.delete_mask) & ~ce.add_mask


def _deleted_by_every_achiever(task, facts: set) -> dict[int, int]:
    out: dict[int, int] = {}
    for f, deleted in _achieving(task):
        if f in facts:
            out[f] = out.get(f, deleted) & deleted
    return out


def _exclusive_groups(task, init: int) -> dict[int, set]:
    """fact -> its groups, each a set of facts of which at most one can hold (see the module doc)."""
    derived = set(task.derived)
    groups: dict[tuple, list[int]] = {}
    for f, (pred, args) in enumerate(task.facts):
        if f not in derived:
            for k in range(len(args)):
                groups.setdefault((pred, k, args[:k] + args[k + 1:]), []).append(f)
    # a group may also take one fact of another predicate over exactly the group's other arguments,
    # (unused p) with (treatment p *): the action that makes a part adds its first treatment
    by_args: dict[tuple, list[int]] = {}
    for f, (pred, args) in enumerate(task.facts):
        if f not in derived:
            by_args.setdefault(args, []).append(f)
    for (pred, k, rest), members in list(groups.items()):
        for f in by_args.get(rest, ()):
            if task.facts[f][0] != pred:
                groups[(pred, k, rest, task.facts[f][0])] = members + [f]
    candidates = {g: members for g, members in groups.items()
                  if len(members) > 1 and sum(init >> f & 1 for f in members) <= 1}
    group_of: dict[int, list[tuple]] = {}
    for g, members in candidates.items():
        for f in members:
            group_of.setdefault(f, []).append(g)
    broken = set()
    for a in task.actions:
        for ce in a.conditional:
            for f in ce.add:
                broken.update(group_of.get(f, ()))   # conditional adds: not worth the analysis
        added: dict[tuple, int] = {}
        for f in a.add:
            for g in group_of.get(f, ()):
                added[g] = added.get(g, 0) + 1
        if not added:
            continue
        # an action adding a member must delete one it requires, and add only one
        required = {g for p in a.pre if a.delete_mask >> p & 1 for g in group_of.get(p, ())}
        for g, k in added.items():
            if k > 1 or g not in required:
                broken.add(g)
    out: dict[int, set] = {}
    for g, members in candidates.items():
        if g not in broken:
            for f in members:
                out.setdefault(f, set()).add(g)
    return out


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
    queue = deque(start)        # first in first out: labels set from short relaxed paths seldom shrink
    while queue:
        f = queue.popleft()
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
