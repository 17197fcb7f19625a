"""Partial-order progression search (in the manner of PANDA's progression planner).

A search node is a state and a task network: task instances with the instances each must
follow. A node's successors progress one *unconstrained* instance (nothing left before it):

* a primitive one is applied, for each of its actions that is applicable;
* one compound instance (the one with the fewest methods) is decomposed by each method:
  it is replaced by the method's subtasks, ordered as the method says, and whatever had to
  follow the task now follows the method's last subtasks. A method's precondition must hold
  somewhere after the task's predecessors and before its first subtask: if it holds now it is
  checked off at once (an effect-free check is never better done later), otherwise it becomes
  a check instance ordered before the subtasks, done when some interleaved action makes it true.

Interleaving tasks of different methods is what the partial order allows and what this planner
searches. Greedy best-first by default, on the relaxed composition heuristic with h_FF, never
below the TDG estimate (see heuristics.py: the relaxation counts each task once, the TDG sum
counts every copy, so a network that grows by recursion does not look free). Duplicates are found
by the state and a canonical form of the network (its tasks with their predecessors' tasks). Two
networks with the same tasks can be wired differently, so when a search that dropped nodes on
their key alone runs out of nodes, it is run again dropping a node only when its network is
isomorphic to one searched with the same key (slower, so not the first time). Nothing else is
pruned but what cannot lead to a plan (dead ends of the heuristic, checks that nothing can make
true, networks whose primitive end no plan can have: regression.py): a search that runs out of
nodes that way has proved that there is no plan.
"""
from __future__ import annotations

import heapq
import itertools
import time

from ..search.heuristics import DEAD_END
from ..search.limits import release
from .decomposition import APPLY, DECOMPOSE
from .dfs import successor_function
from .heuristics import HEURISTICS, NeededFacts, RelaxedComposition, tdg_costs
from .task import HtnTask

PRUNINGS = ("sink-regression", "none")   # what a decomposition's networks are checked with (regression.py)


def solve(htn: HtnTask, time_limit: float | None = None, weight: float | None = None, heuristic: str = "rc-ff",
          pruning: str = "sink-regression"):
    """(status, trace, root uid, statistics); status is 'solved', 'unsolvable' (the search space is
    exhausted) or 'timeout'. `weight` None is greedy best-first on h; a number w makes it weighted
    A* on g + w*h (g = actions so far). `heuristic` is one of HEURISTICS, `pruning` one of PRUNINGS."""
    if heuristic not in HEURISTICS:
        raise ValueError(f"unknown HTN heuristic '{heuristic}' (one of {', '.join(HEURISTICS)})")
    if pruning not in PRUNINGS:
        raise ValueError(f"unknown HTN pruning '{pruning}' (one of {', '.join(PRUNINGS)})")
    deadline = None if time_limit is None else time.monotonic() + time_limit
    P = htn.n_primitive
    cl = htn.classical
    prim = htn.primitive_table()
    methods = htn.methods
    m_pre = [m.pre_mask for m in methods]
    m_neg = [m.pre_neg_mask for m in methods]
    m_subs = [m.subtasks for m in methods]
    m_order = [m.ordering for m in methods]
    m_sources = [tuple(j for j in range(len(m.subtasks)) if all(b != j for _, b in m.ordering)) for m in methods]
    m_sinks = [tuple(j for j in range(len(m.subtasks)) if all(a != j for a, _ in m.ordering)) for m in methods]
    methods_of = htn.methods_of
    task_cost, method_cost = tdg_costs(htn)
    progress = successor_function(htn)
    goal, goal_neg = cl.goal_mask, cl.goal_neg_mask
    has_goal = bool(goal or goal_neg)
    empty = frozenset()
    tails = None
    if pruning == "sink-regression":
        from .regression import SinkRegression

        regression = SinkRegression(htn)
        tails = regression.consistent if regression.usable else None
    pruned = 0

    if heuristic == "tdg" and (cl.axioms or not has_goal):
        def estimate(state, net, h):
            return h + ((goal & ~state).bit_count() + (goal_neg & state).bit_count() if has_goal else 0)
    elif heuristic == "tdg":
        facts = NeededFacts(htn)
        needed, producible = facts.needed, facts.producible

        def estimate(state, net, h):
            must = lacking = needed(state)
            for e in net:
                if e[1] >= 0:
                    lacking &= ~producible[e[1]]
                    if not lacking:
                        break
            if lacking:
                return DEAD_END
            return h + must.bit_count() + (goal_neg & state).bit_count()
    else:
        rc = RelaxedComposition(htn, heuristic).evaluate

        def estimate(state, net, h):
            # the relaxation sees each task once: the TDG sum keeps growing networks from looking free
            mask = 0
            for e in net:
                if e[1] >= 0:
                    mask |= 1 << e[1]
            value = rc(state, mask)
            return max(h, value)

    # a network is a tuple of (uid, task, predecessor uids); task < 0 is the precondition check of method -1-task
    root_uid = 0
    next_uid = 1
    start = ((root_uid, htn.root, empty),)
    h0 = task_cost[htn.root]
    f0 = estimate(cl.init, start, h0)
    if f0 == DEAD_END:
        return "unsolvable", None, root_uid, {"expanded": 0, "generated": 0}
    def search(exact: bool):
        """(status, trace, expanded, generated): a best-first search; `exact` merges a node only
        with an isomorphic one."""
        nonlocal next_uid, pruned
        expanded = generated = 0
        heap = [(f0, 0, cl.init, start, None, 0, h0)]
        visited = {(cl.init, _canonical(start)): [start]}     # key -> the networks searched with it
        merged = 0                                            # nodes dropped on their key alone
        newest_first = itertools.count(-1, -1)                # among equals: dives instead of spreading
        while heap:
            _, _, state, net, trace, g, h = heapq.heappop(heap)
            expanded += 1
            if not expanded & 255 and deadline is not None and time.monotonic() > deadline:
                release(heap, visited)
                return "timeout", None, expanded, generated
            if not net:
                if not has_goal or (state & goal == goal and not state & goal_neg):
                    return "solved", trace, expanded, generated
                continue
            children = []
            best = None
            for entry in net:
                uid, task, preds = entry
                if preds:
                    continue
                if task < 0:
                    k = -1 - task
                    if state & m_pre[k] == m_pre[k] and not state & m_neg[k]:
                        children = [(state, _without(net, uid, empty), trace, g, h)]
                        best = None
                        break
                elif task < P:
                    for pre, neg, i in prim[task]:
                        if state & pre == pre and not state & neg:
                            children.append((progress(state, i), _without(net, uid, empty), ((APPLY, uid, i), trace),
                                             g + 1, h - 1))
                elif best is None or len(methods_of[task - P]) < len(methods_of[best[1] - P]):
                    best = entry
            if best is not None:
                uid, task, _ = best
                for k in methods_of[task - P]:
                    subs = m_subs[k]
                    uids = list(range(next_uid, next_uid + len(subs)))
                    next_uid += len(subs)
                    new = [e for e in net if e[0] != uid]
                    preds_of = [set() for _ in subs]
                    for a, b in m_order[k]:
                        preds_of[b].add(uids[a])
                    after = frozenset(uids[j] for j in m_sinks[k])
                    checked = state & m_pre[k] == m_pre[k] and not state & m_neg[k]
                    if not checked:
                        check = next_uid
                        next_uid += 1
                        new.append((check, -1 - k, empty))
                        for j in m_sources[k]:
                            preds_of[j].add(check)
                        if not subs:
                            after = frozenset((check,))
                    new.extend((uids[j], subs[j], frozenset(preds_of[j])) for j in range(len(subs)))
                    new = tuple((e[0], e[1], (e[2] - {uid}) | after) if uid in e[2] else e for e in new)
                    if not checked and not _others_free(new):
                        continue  # only failing checks can go next, and nothing could make them true
                    if tails is not None and not tails(state, new):
                        pruned += 1
                        continue
                    event = (DECOMPOSE, uid, k, tuple(uids))
                    children.append((state, new, (event, trace), g, h - task_cost[task] + method_cost[k]))
            for child in children:
                c_state, c_net, c_trace, c_g, c_h = child
                key = (c_state, _canonical(c_net))
                seen = visited.get(key)
                if seen is not None:
                    if not exact:
                        merged += 1
                        continue
                    if any(_same_network(c_net, other) for other in seen):
                        continue
                    seen.append(c_net)
                else:
                    visited[key] = [c_net] if exact else ()
                generated += 1
                if not generated & 63 and deadline is not None and time.monotonic() > deadline:
                    release(heap, visited)
                    return "timeout", None, expanded, generated
                f = estimate(c_state, c_net, c_h)
                if f == DEAD_END:
                    continue
                if weight is not None:
                    f = c_g + weight * f
                heapq.heappush(heap, (f, next(newest_first), c_state, c_net, c_trace, c_g, c_h))
        return ("unsolvable" if exact or not merged else "exhausted"), None, expanded, generated

    status, trace, expanded, generated = search(exact=False)
    fast = expanded
    if status == "exhausted":          # the fast search may have merged a network it should not have
        status, trace, more, more_generated = search(exact=True)
        expanded, generated = expanded + more, generated + more_generated
    return status, trace, root_uid, {"expanded": expanded, "generated": generated, "pruned": pruned,
                                     "expanded_fast": fast}


def _others_free(net) -> bool:
    """Whether some unconstrained instance is not a precondition check (so something can happen)."""
    return any(not e[2] and e[1] >= 0 for e in net)


def _without(net, uid: int, empty):
    """The network with instance `uid` done: removed, and no longer a predecessor of anything."""
    return tuple((e[0], e[1], e[2] - {uid} or empty) if uid in e[2] else e for e in net if e[0] != uid)


def _same_network(a, b, budget: int = 10_000) -> bool:
    """Whether networks `a` and `b` are the same up to their instances' uids: a map of a's instances
    onto b's that keeps every task and every predecessor. a's instances are matched in an order
    where predecessors come first, so each candidate is checked against what is already mapped;
    candidates must also have the same tasks after them. Past `budget` tries the answer is no:
    the network is then searched again, which costs time but loses nothing."""
    if len(a) != len(b):
        return False
    order, placed, todo = [], set(), list(a)
    while todo:                                  # predecessors first (a network's order is acyclic)
        ready = [e for e in todo if e[2] <= placed]
        order.extend(ready)
        placed.update(e[0] for e in ready)
        todo = [e for e in todo if e[0] not in placed]
    after_a, after_b = _followers(a), _followers(b)
    candidates: dict = {}
    for e in b:
        candidates.setdefault((e[1], after_b[e[0]]), []).append(e)
    image: dict = {}
    used: set = set()
    tries = [0] * len(order)                     # the next candidate to try at each position
    i = 0
    while 0 <= i < len(order):
        uid, task, preds = order[i]
        pool = candidates.get((task, after_a[uid]), ())
        if uid in image:                         # back here: undo this position's choice
            used.discard(image.pop(uid))
        wanted = {image[p] for p in preds}
        while tries[i] < len(pool) and (pool[tries[i]][0] in used or pool[tries[i]][2] != wanted):
            tries[i] += 1
        budget -= 1
        if tries[i] == len(pool) or budget < 0:
            if budget < 0:
                return False
            tries[i] = 0
            i -= 1                               # no candidate left here: back to the previous one
            continue
        image[uid] = pool[tries[i]][0]
        used.add(image[uid])
        tries[i] += 1
        i += 1
    return i == len(order)


def _followers(net) -> dict:
    """uid -> the sorted tasks of the instances that must follow it directly."""
    tasks = {e[0]: e[1] for e in net}
    out: dict = {e[0]: [] for e in net}
    for e in net:
        for p in e[2]:
            out[p].append(tasks[e[0]])
    return {uid: tuple(sorted(ts)) for uid, ts in out.items()}


def _canonical(net) -> tuple:
    tasks = {e[0]: e[1] for e in net}
    return tuple(sorted((e[1], tuple(sorted(tasks[p] for p in e[2]))) for e in net))
