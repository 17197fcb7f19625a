"""h_add (Bonet & Geffner): the sum of the goals' relaxed costs, each the cheapest way to reach it
when every precondition is paid for separately. Not admissible, informative, cheap."""
from __future__ import annotations

from collections import Counter, namedtuple
from heapq import heappop, heappush

from . import DEAD_END, Heuristic
from .kernel import compiled_exploration
from .relaxed import INFINITY, relaxed_task, state_facts

ExplorationTables = namedtuple("ExplorationTables", (
    "size",                     # int: facts, then the partial sums
    "singles",                  # tuple: fact -> ((effect, op cost, op), ...)
    "moves",                    # tuple: fact -> the same, for the moves of its group
    "group",                    # list: fact -> its group of moves, -1 if none
    "n_groups",                 # int
    "pairs",                    # tuple: watched fact -> ((other, effect, op cost, op, handed), ...)
    "wide_pairs",               # tuple: the same with the effects of an operator that has several
    "multis",                   # tuple: fact -> operators with more preconditions, counted down
    "counts",                   # list: operator -> how many preconditions it counts down
    "pre_lists",                # tuple: operator -> its preconditions, partial sums in
    "sum_parts",                # tuple: partial sum (by id - n_facts) -> its two parts
), module=__name__)
ExplorationTables.__doc__ = """The trigger lists the exploration walks (see exploration_tables); the compiled kernel
(tampcli/search/heuristics/kernel.py) walks the same lists in the same order."""


def exploration_tables(rt) -> ExplorationTables:
    """The relaxed operators as the lists h_add's exploration triggers from each settled fact.

    It is a generalised Dijkstra over facts, in buckets of equal cost (a heap holds only the distinct
    values, so a push is mostly a list append). Nearly all the time goes to the operators a
    settled fact triggers, so each kind has its own list and the shortest loop it can have: an
    operator with one precondition fires at once; a group of such "moves" is skipped as a whole
    when it can improve nothing (see _moves); one with two preconditions waits on one of them
    (see below). Where operators share two of their preconditions (in gripper every pick with one
    gripper in one room needs "robby there" and "the gripper free"), a pseudo-fact holding the
    sum of the two costs stands for them, so the rest need one precondition fewer; only operators
    left with more than two count their preconditions down.
    """
    n = rt.n_facts
    op_eff = rt.op_eff
    op_cost = rt.op_cost
    goal_op = rt.goal_op

    # fold preconditions into shared partial sums: the most shared facts pair up first, and a sum
    # is kept only where two operators or more need it (a sum costs a bucket push and pop, more
    # than counting down one operator's preconditions)
    pre_lists = [list(pre) for pre in rt.op_pre]
    pre_lists[goal_op] = []
    frequency = Counter(p for pre in pre_lists if len(pre) > 2 for p in pre)
    sums: dict[tuple[int, int], int] = {}
    sum_parts: list[tuple[int, int]] = []
    for _ in range(4):
        wanted = Counter()
        for pre in pre_lists:
            if len(pre) > 2:
                pre.sort(key=lambda p: (-frequency.get(p, 0), p))
                wanted[pre[0], pre[1]] += 1
        shared = {pair for pair, k in wanted.items() if k > 1}
        if not shared:
            break
        for pre in pre_lists:
            if len(pre) > 2 and (pre[0], pre[1]) in shared:
                node = sums.get((pre[0], pre[1]))
                if node is None:
                    node = sums[pre[0], pre[1]] = n + len(sum_parts)
                    sum_parts.append((pre[0], pre[1]))
                    frequency[node] = wanted[pre[0], pre[1]]
                pre[:2] = [node]

    size = n + len(sum_parts)
    # An operator with two preconditions waits on the one that usually settles last (the dearer
    # in the initial state); if the other is not settled yet when it does, it is handed over to
    # that one, which fires it without a look. A wrong guess costs no more than looking from both.
    guess = _initial_costs(rt)
    for p, q in sum_parts:
        guess.append(guess[p] + guess[q])

    def watched(p, q):
        return (p, q) if (guess[p], p) >= (guess[q], q) else (q, p)

    singles = [[] for _ in range(size)]     # fact -> (effect, op cost, op), one per effect
    pairs = [[] for _ in range(size)]       # watched fact -> (other precondition, effect, op cost, op,
    #                                         the entry to hand to the other: (this fact, effects, cost, op))
    wide_pairs = [[] for _ in range(size)]  # the same with all the effects of an operator with several
    multis = [[] for _ in range(size)]      # fact -> ops with more preconditions, counted down
    counts = [0] * len(pre_lists)
    for op, pre in enumerate(pre_lists):
        if op == goal_op:
            continue
        w = op_cost[op]
        if len(pre) == 1:
            for e in op_eff[op]:
                singles[pre[0]].append((e, w, op))
        elif len(pre) == 2:
            p, q = watched(*pre)
            effects = op_eff[op]
            handed = (p, effects, w, op)
            if len(effects) == 1:
                pairs[p].append((q, effects[0], w, op, handed))
            else:
                wide_pairs[p].append((q, effects, w, op, handed))
        else:
            counts[op] = len(pre)
            for p in pre:
                multis[p].append(op)
    for node, parts in enumerate(sum_parts, n):
        # a partial sum has one way to be reached; -1 marks it as no operator of the task
        p, q = watched(*parts)
        pairs[p].append((q, node, 0, -1, (p, (node,), 0, -1)))
    moves, group = _moves(singles)
    n_groups = max(group) + 1
    singles = tuple(map(tuple, singles))
    moves = tuple(map(tuple, moves))
    pairs = tuple(map(tuple, pairs))
    wide_pairs = tuple(map(tuple, wide_pairs))
    multis = tuple(map(tuple, multis))

    return ExplorationTables(size, singles, moves, group, n_groups, pairs, wide_pairs, multis, counts,
                             tuple(map(tuple, pre_lists)), tuple(sum_parts))


def additive_exploration(rt, tables: ExplorationTables | None = None):
    """A closure `explore(state)` -> the (cost, supporter) lists, or None when the goal is unreachable.

    cost[f] is f's h_add value, exact for every fact no dearer than the dearest goal. supporter[f]
    is an operator that reaches f at that cost (-1 for facts of the state), chosen by a rule that
    does not depend on the order in which the exploration meets them: the one that fires first,
    that is whose last precondition settles cheapest, then the lowest-numbered. (Where a partial
    sum (see exploration_tables) stands in for some preconditions, it settles at their sum, and the
    operator fires when its last stand-in does.) Preferring the operator that could fire first is what makes a
    relaxed plan follow what is close to the state; ties by number alone guide greedy search much
    worse (satellite p09: some 2000 expansions instead of 122). Free operators (axioms, actions of
    cost 0) take part only by reaching a fact first: a free tie could close a cycle of supporters,
    each justified by the next. `explore.stand_ins` is (the operators' preconditions with the
    partial sums in, each partial sum's two parts), for tests that check the rule.

    `tables`: what exploration_tables(rt) returns, when the caller has it already.
    """
    t = tables or exploration_tables(rt)
    size, singles, moves, group, n_groups = t.size, t.singles, t.moves, t.group, t.n_groups
    pairs, wide_pairs, multis, counts = t.pairs, t.wide_pairs, t.multis, t.counts
    true_fact = rt.true_fact
    op_eff = rt.op_eff
    op_cost = rt.op_cost
    base_values = list(op_cost)
    is_goal = [False] * size
    for g in rt.goal:
        is_goal[g] = True
    n_goals = len(rt.goal)
    infinite_costs = [INFINITY] * size
    unsettled = [False] * size
    nothing_waits = [None] * size
    no_supporters = [-1] * size
    negative, offset = rt.neg_mask, rt.n_task_facts

    def explore(state):
        cost = infinite_costs[:]
        settled = unsettled[:]
        waiting = nothing_waits[:]              # fact -> entries handed over to it, or None
        supporter = no_supporters[:]
        level = infinite_costs[:]               # fact -> the cost its supporter fired at
        unsatisfied = value = None
        first = [true_fact]
        first += state_facts(state | (negative & ~state) << offset if negative else state)
        for f in first:
            cost[f] = 0
        if not n_goals:
            return cost, supporter
        remaining = n_goals
        buckets = {0: first}
        values = [0]
        moved = [INFINITY] * n_groups if n_groups else None     # group -> the cost its first fact settled at
        while values:
            c = heappop(values)
            for f in buckets[c]:                # grows while we iterate when free operators fire
                if cost[f] < c:
                    continue                    # settled before, at a lower cost
                settled[f] = True
                if is_goal[f]:
                    remaining -= 1
                    if not remaining:
                        return cost, supporter
                # most facts trigger one or two of these kinds: an empty one is not looped over.
                # Every kind improves an effect the same way: an operator firing now fires at c,
                # so a tie counts only against a supporter that fired at c too
                some = moves[f]
                if some:
                    g = group[f]
                    first_cost = moved[g]
                    if first_cost == INFINITY:
                        moved[g] = c
                    elif first_cost < c:
                        some = None             # a cheaper fact of its group got them all already
                    if some:
                        for e, w, op in some:
                            v = c + w
                            if v <= cost[e]:
                                if v < cost[e]:
                                    cost[e] = v
                                    supporter[e] = op
                                    level[e] = c
                                    bucket = buckets.get(v)
                                    if bucket is None:
                                        buckets[v] = [e]
                                        heappush(values, v)
                                    else:
                                        bucket.append(e)
                                elif w and c == level[e] and op < supporter[e]:
                                    supporter[e] = op
                some = singles[f]
                if some:
                    for e, w, op in some:
                        v = c + w
                        if v <= cost[e]:
                            if v < cost[e]:
                                cost[e] = v
                                supporter[e] = op
                                level[e] = c
                                bucket = buckets.get(v)
                                if bucket is None:
                                    buckets[v] = [e]
                                    heappush(values, v)
                                else:
                                    bucket.append(e)
                            elif w and c == level[e] and op < supporter[e]:
                                supporter[e] = op
                some = pairs[f]
                if some:
                    for other, e, w, op, handed in some:
                        if settled[other]:
                            v = c + cost[other] + w
                            if v <= cost[e]:
                                if v < cost[e]:
                                    cost[e] = v
                                    supporter[e] = op
                                    level[e] = c
                                    bucket = buckets.get(v)
                                    if bucket is None:
                                        buckets[v] = [e]
                                        heappush(values, v)
                                    else:
                                        bucket.append(e)
                                elif w and c == level[e] and op < supporter[e]:
                                    supporter[e] = op
                        else:
                            later = waiting[other]
                            if later is None:
                                waiting[other] = [handed]
                            else:
                                later.append(handed)
                some = wide_pairs[f]
                if some:
                    for other, effects, w, op, handed in some:
                        if settled[other]:
                            v = c + cost[other] + w
                            for e in effects:
                                if v <= cost[e]:
                                    if v < cost[e]:
                                        cost[e] = v
                                        supporter[e] = op
                                        level[e] = c
                                        bucket = buckets.get(v)
                                        if bucket is None:
                                            buckets[v] = [e]
                                            heappush(values, v)
                                        else:
                                            bucket.append(e)
                                    elif w and c == level[e] and op < supporter[e]:
                                        supporter[e] = op
                        else:
                            later = waiting[other]
                            if later is None:
                                waiting[other] = [handed]
                            else:
                                later.append(handed)
                some = waiting[f]
                if some:                        # handed over: the other precondition is settled
                    for other, effects, w, op in some:
                        v = c + cost[other] + w
                        for e in effects:
                            if v <= cost[e]:
                                if v < cost[e]:
                                    cost[e] = v
                                    supporter[e] = op
                                    level[e] = c
                                    bucket = buckets.get(v)
                                    if bucket is None:
                                        buckets[v] = [e]
                                        heappush(values, v)
                                    else:
                                        bucket.append(e)
                                elif w and c == level[e] and op < supporter[e]:
                                    supporter[e] = op
                some = multis[f]
                if some:
                    if unsatisfied is None:
                        unsatisfied = counts[:]
                        value = base_values[:]
                    for op in some:
                        u = unsatisfied[op] - 1
                        unsatisfied[op] = u
                        v = value[op] + c
                        value[op] = v
                        if not u:
                            w = op_cost[op]
                            for e in op_eff[op]:
                                if v <= cost[e]:
                                    if v < cost[e]:
                                        cost[e] = v
                                        supporter[e] = op
                                        level[e] = c
                                        bucket = buckets.get(v)
                                        if bucket is None:
                                            buckets[v] = [e]
                                            heappush(values, v)
                                        else:
                                            bucket.append(e)
                                    elif w and c == level[e] and op < supporter[e]:
                                        supporter[e] = op
            del buckets[c]
        return None if remaining else (cost, supporter)

    explore.stand_ins = (t.pre_lists, t.sum_parts)
    return explore


def _initial_costs(rt) -> list[int]:
    """h_add of every fact in the initial state (a plain Dijkstra with counters): only a guess of
    which precondition of an operator tends to be reached last."""
    cost = [INFINITY] * rt.n_facts
    start = state_facts(rt.relaxed_state(rt.task.init)) + [rt.true_fact]
    for f in start:
        cost[f] = 0
    unsatisfied = list(rt.pre_count)
    value = list(rt.op_cost)
    heap = [(0, f) for f in start]
    done = [False] * rt.n_facts
    while heap:
        c, f = heappop(heap)
        if done[f]:
            continue
        done[f] = True
        for op in rt.fact_ops[f]:
            unsatisfied[op] -= 1
            value[op] += c
            if not unsatisfied[op]:
                for e in rt.op_eff[op]:
                    if value[op] < cost[e]:
                        cost[e] = value[op]
                        heappush(heap, (value[op], e))
    return cost


def _moves(singles):
    """Split off the one-precondition operators that move something: where x, y, z, ... each
    reach all the others at one cost (at-robot x -> at-robot y for every y), the first of them
    to settle, at cost c, reaches the rest at c + w; one settled later, at a higher cost, can
    improve none of them and need not look (one settled at c itself may still tie). Returns the
    moves per fact (taken out of `singles`) and each fact's group (-1: none)."""
    size = len(singles)
    by_cost = [{} for _ in range(size)]         # fact -> op cost -> its single-precondition effects
    for f, some in enumerate(singles):
        for e, w, _ in some:
            by_cost[f].setdefault(w, set()).add(e)
    moves = [[] for _ in range(size)]
    group = [-1] * size
    groups = 0
    for f in range(size):
        if group[f] >= 0:
            continue
        for w, targets in by_cost[f].items():
            if len(targets) < 3:
                continue
            members = targets | {f}
            if any(group[e] >= 0 or by_cost[e].get(w) != members - {e} for e in targets):
                continue
            for m in members:
                group[m] = groups
                moves[m] = [t for t in singles[m] if t[1] == w]
                singles[m] = [t for t in singles[m] if t[1] != w]
            groups += 1
            break
    return moves, group


class HAdd(Heuristic):
    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type)
        tables = exploration_tables(rt)
        compiled = compiled_exploration(rt, tables)
        if compiled is not None:
            hadd, relaxed = compiled.hadd, rt.relaxed_state
            self.evaluate = hadd if not rt.neg_mask else lambda state: hadd(relaxed(state))
            return
        explore = additive_exploration(rt, tables)
        goal = rt.goal

        def evaluate(state):
            result = explore(state)
            if result is None:
                return DEAD_END
            cost = result[0]
            return sum([cost[g] for g in goal])

        self.evaluate = evaluate
