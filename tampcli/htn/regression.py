"""Pruning by regression from the end of the network ("sink regression").

The last action of a plan for a network is one of the network's last instances (those that
nothing must follow), or comes from a compound one. While every last instance is primitive the
plan's tail can be read backwards: pick a last instance, regress the goal through one of its
actions, drop the instance, and go on with what is last then. Regressing (pos, neg) through an
action fails where the action deletes a needed fact or adds a fact that must be false; otherwise
it leaves (pos - add + pre, neg - delete + pre_neg), which fails if it needs a fact both ways or
two facts that no reachable state holds together (mutexes.py). A precondition check instance
(progression.py) adds its condition. The walk stops with "may be solvable" as soon as a
compound instance is last (its actions may come last), when the budget of regression steps is
spent, or when the network is used up and the condition holds in the node's state. If every
order of every walk fails, no plan has such a tail and the node is pruned: the pruning is sound,
so a search that runs out of nodes still proves that there is no plan.

It pays where the network fixes a long primitive tail before the search reaches it: in PCP, the
two halves of each tile's strings pile up behind the recursive tasks and must match from the end,
which a forward search only finds out when it has chosen every tile.
"""
from __future__ import annotations

from ..ground.task import facts_of
from .mutexes import mutexes
from .task import HtnTask


class SinkRegression:
    """`consistent(state, net)`: False if no plan can end the network (a progression.py network)."""

    def __init__(self, htn: HtnTask, budget: int = 2_000):
        cl = htn.classical
        self.P = htn.n_primitive
        self.budget = budget
        self.classical = cl
        self.mutex = None       # computed when a walk first needs it: most networks end in compound tasks
        self.goal = (cl.goal_mask, cl.goal_neg_mask)
        self.htn = htn
        self.actions = None     # per primitive task, its actions' regression masks (built when first needed)
        self.usable = not cl.axioms     # derived facts are not added by actions: nothing to regress through

    def _regressions(self) -> list:
        cl, htn = self.classical, self.htn
        self.checks = [(m.pre_mask, m.pre_neg_mask) for m in htn.methods]
        actions = []
        for variants in htn.primitive_actions:
            regressions = []
            for i in variants:
                a = cl.actions[i]
                may_add, may_delete = a.add_mask, a.delete_mask
                for ce in a.conditional:   # a conditional effect may or may not happen: weaker either way
                    may_add |= ce.add_mask
                    may_delete |= ce.delete_mask
                regressions.append((a.pre_mask, a.pre_neg_mask, a.add_mask, may_add,
                                    a.delete_mask & ~may_add, may_delete & ~a.add_mask))
            actions.append(tuple(regressions))
        self.actions = actions
        return actions

    def _possible(self, pos: int, neg: int) -> bool:
        if pos & neg:
            return False
        mutex = self.mutex
        if mutex is None:
            mutex = self.mutex = mutexes(self.classical) or ()
        if not mutex:
            return True
        rest = pos
        while rest:
            low = rest & -rest
            if pos & mutex[low.bit_length() - 1]:
                return False
            rest ^= low
        return True

    def consistent(self, state: int, net) -> bool:
        P = self.P
        followed = set().union(*(e[2] for e in net))
        if any(task >= P and uid not in followed for uid, task, _ in net):
            return True       # the common case, settled before building the walk's tables
        tasks, preds, followers = {}, {}, {}
        for uid, task, before in net:
            tasks[uid] = task
            preds[uid] = before
            followers.setdefault(uid, 0)
            for p in before:
                followers[p] = followers.get(p, 0) + 1
        last = [uid for uid, n in followers.items() if not n]
        budget = [self.budget]
        actions = self.actions or self._regressions()
        checks = self.checks

        def walk(pos: int, neg: int, last: list, left: int) -> bool:
            if not left:
                return state & pos == pos and not state & neg
            if budget[0] <= 0:
                return True
            for i, uid in enumerate(last):
                task = tasks[uid]
                if task < 0:
                    c_pos, c_neg = checks[-1 - task]
                    options = ((pos | c_pos, neg | c_neg),)
                else:
                    options = []
                    for pre, pre_neg, add, may_add, delete, may_delete in actions[task]:
                        if pos & delete or neg & add:
                            continue
                        options.append(((pos & ~may_add) | pre, (neg & ~may_delete) | pre_neg))
                if not options:
                    continue
                freed = []
                for p in preds[uid]:
                    followers[p] -= 1
                    if not followers[p]:
                        freed.append(p)
                compound = any(tasks[p] >= P for p in freed)
                rest = last[:i] + last[i + 1:] + freed
                found = False
                for o_pos, o_neg in options:
                    budget[0] -= 1
                    if self._possible(o_pos, o_neg) and (compound or walk(o_pos, o_neg, rest, left - 1)):
                        found = True
                        break
                for p in preds[uid]:
                    followers[p] += 1
                if found:
                    return True
            return False

        return walk(*self.goal, last, len(tasks))
