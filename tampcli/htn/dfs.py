"""Total-order forward decomposition, depth first (SHOP-style).

The network is a sequence; the planner always works on its first task, so every action is
planned in execution order and method preconditions are evaluated in the state where the
method's first subtask will run. A primitive task is applied (or the branch fails), a
compound task is replaced by one of its methods' subtasks, the methods tried in the chosen
order, backtracking on failure.

Loops: a search node is (state, remaining sequence); each is expanded once (a closed set of
the state and the sequence's id, kept in each cell of the sequence's linked list so that
extending it costs O(1): a cell is numbered by its task and the id of the sequence after it, so
two sequences have one id exactly when they hold the same tasks). And a compound task is not
decomposed inside itself in the state where its ancestor was decomposed: whatever the inner one
could do, the outer one could have done directly; this cuts left recursion and recursion that
cycles through states.

With a goal, each cell also holds what the tasks from it to the end can add
(heuristics.NeededFacts, OR-ed in as the cell is made, so O(1) too): a sequence that cannot
add a fact the rest of the plan must add is a dead end, however deep its recursion goes. And
each cell holds what those tasks can read (read_facts.py): the closed set keeps of a state only
those facts and the goal's, the others cannot make a difference below.
"""
from __future__ import annotations

import time

from ..search.limits import release
from . import ancestry as anc
from .decomposition import APPLY, DECOMPOSE
from .read_facts import read_masks
from .task import HtnTask

METHOD_ORDERS = ("domain", "reverse", "fewest-subtasks", "random")


def ordered_methods(htn: HtnTask, order: str, seed: int = 0) -> list[tuple[int, ...]]:
    """The methods of each compound task (index task - P), in the order they are tried."""
    if order == "random":
        import random   # (only here: the default orders would pay for its import in every `tamp plan`)

        rng = random.Random(seed)
    out = []
    for ks in htn.methods_of:
        ks = list(ks)
        if order == "reverse":
            ks.reverse()
        elif order == "fewest-subtasks":
            ks.sort(key=lambda k: len(htn.methods[k].subtasks))
        elif order == "random":
            rng.shuffle(ks)
        elif order != "domain":
            raise ValueError(f"unknown method order '{order}' (one of {', '.join(METHOD_ORDERS)})")
        out.append(tuple(ks))
    return out


def successor_function(htn: HtnTask):
    """progress(state, action index) -> state; plain bit operations when there is nothing else to do."""
    cl = htn.classical
    if cl.axioms or any(a.conditional for a in cl.actions):
        actions = cl.actions
        return lambda state, i: cl.successor(state, actions[i])
    adds = [a.add_mask for a in cl.actions]
    deletes = [~a.delete_mask for a in cl.actions]
    return lambda state, i: (state & deletes[i]) | adds[i]


def solve(htn: HtnTask, time_limit: float | None = None, method_order: str = "domain", seed: int = 0,
          linearize: bool = False, needed_facts: bool | None = None, relevant_only: bool = True):
    """(status, trace, root uid, statistics); status is 'solved', 'exhausted' or 'timeout'.

    With `linearize`, a partially ordered method's subtasks are done in one order compatible with
    its ordering (the order in which the method lists them, where it may): plans stay valid, but
    plans that need the subtasks of different methods interleaved are not found.

    With `needed_facts` (default: on a task with a goal and no axioms), a sequence none of whose
    tasks can add a fact that a later action must add (heuristics.NeededFacts) is cut: sound, so
    the plan found is the one found without, after fewer nodes. With `relevant_only`, a node is a
    duplicate of one seen before with the same sequence and the same facts the sequence can read
    or the goal names (read_facts.py): sound too."""
    if not htn.total_order and not linearize:
        raise ValueError("the total-order planner needs every method to order its subtasks totally")
    deadline = None if time_limit is None else time.monotonic() + time_limit
    P = htn.n_primitive
    cl = htn.classical
    prim = htn.primitive_table()
    methods = htn.methods
    comp = []
    for ks in ordered_methods(htn, method_order, seed):
        comp.append(tuple((methods[k].pre_mask, methods[k].pre_neg_mask,
                           tuple(methods[k].subtasks[j] for j in reversed(methods[k].linear)), k) for k in ks))
    progress = successor_function(htn)
    goal, goal_neg = cl.goal_mask, cl.goal_neg_mask
    if needed_facts is None:
        needed_facts = bool(goal or goal_neg) and not cl.axioms
    if needed_facts:
        from .heuristics import NeededFacts

        facts = NeededFacts(htn)
        needed, producible = facts.needed, facts.producible
    else:
        producible = [0] * (P + len(htn.compound))

        def needed(state):
            return 0

    read = read_masks(htn) if relevant_only else None
    if read is None:
        read, kept = [0] * (P + len(htn.compound)), -1      # every fact is kept
    else:
        kept = goal | goal_neg

    # A sequence is None or a cell (task, uid, rest, the sequence's id, ancestors, what its tasks
    # can add, what they can read): `ancestors` are the (compound task, state) pairs above this one in
    # the decomposition tree (ancestry.py).
    root_uid = 0
    next_uid = 1
    sequence_ids: dict[tuple, int] = {}     # (task, the rest's id) -> the sequence's id; 0: empty
    root = (htn.root, root_uid, None, sequence_ids.setdefault((htn.root, 0), 1), anc.EMPTY, producible[htn.root], read[htn.root])
    if needed(cl.init) & ~root[5]:
        return "exhausted", None, root_uid, {"expanded": 0, "generated": 0, "cut": 1}
    stack = [(cl.init, root, None)]
    visited = set()
    expanded = generated = cut = 0
    pop, push = stack.pop, stack.append
    while stack:
        state, seq, trace = pop()
        expanded += 1
        if not expanded & 1023 and deadline is not None and time.monotonic() > deadline:
            release(stack, visited, sequence_ids)
            return "timeout", None, root_uid, {"expanded": expanded, "generated": generated, "cut": cut}
        if seq is None:
            if state & goal == goal and not state & goal_neg:
                return "solved", trace, root_uid, {"expanded": expanded, "generated": generated, "cut": cut}
            continue
        task, uid, rest, _, ancestors, _, _ = seq
        rest_id, rest_can, rest_reads = (0, 0, kept) if rest is None else (rest[3], rest[5], rest[6] | kept)
        children = []
        if task < P:
            for pre, neg, i in prim[task]:
                if state & pre == pre and not state & neg:
                    nxt = progress(state, i)
                    key = (nxt & rest_reads, rest_id)
                    if key not in visited:
                        visited.add(key)
                        if needed(nxt) & ~rest_can:
                            cut += 1
                            continue
                        children.append((nxt, rest, ((APPLY, uid, i), trace)))
        else:
            here = (task, state)
            if anc.holds(ancestors, here):
                continue  # the task again, inside itself, in the same state: a loop
            inner = anc.add(ancestors, here)
            lacking = needed(state)
            for pre, neg, subtasks, k in comp[task - P]:
                if state & pre == pre and not state & neg:
                    new_seq, uids = rest, []
                    for sub in subtasks:
                        uids.append(next_uid)
                        tail = 0 if new_seq is None else new_seq[3]
                        new_seq = (sub, next_uid, new_seq, sequence_ids.setdefault((sub, tail), len(sequence_ids) + 1), inner,
                                   producible[sub] | (0 if new_seq is None else new_seq[5]),
                                   read[sub] | (0 if new_seq is None else new_seq[6]))
                        next_uid += 1
                    reads, seq_id = (kept, 0) if new_seq is None else (kept | new_seq[6], new_seq[3])
                    key = (state & reads, seq_id)
                    if key in visited:
                        continue
                    visited.add(key)
                    if lacking & ~(0 if new_seq is None else new_seq[5]):
                        cut += 1
                        continue
                    uids.reverse()
                    event = (DECOMPOSE, uid, k, _in_method_order(methods[k], uids))
                    children.append((state, new_seq, (event, trace)))
        generated += len(children)
        for child in reversed(children):  # the first method ends on top: it is tried first
            push(child)
    return "exhausted", None, root_uid, {"expanded": expanded, "generated": generated, "cut": cut}


def _in_method_order(method, uids_in_linear_order: list[int]) -> tuple[int, ...]:
    """Child uids listed as the method lists its subtasks (the plan format's convention)."""
    out = [0] * len(uids_in_linear_order)
    for pos, uid in zip(method.linear, uids_in_linear_order):
        out[pos] = uid
    return tuple(out)
