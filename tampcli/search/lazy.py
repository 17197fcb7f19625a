"""Lazy best-first search (Fast Downward's lazy_greedy and lazy_wastar): a state's successors are
queued with the state's own heuristic values and evaluated only when taken from the queue, so
states that are never expanded are never evaluated. With preferred operators, successors reached by
a helpful action also go into preferred lists, which the alternation favours after progress.
Complete: exhausting the queues (with the bound, if any) proves that no (cheaper) plan exists.

Where all successors of a state share their key (greedy search, or every action of one cost),
they go into each queue as one entry, a run: its key is that of its first successor not yet taken,
and taking one puts the run back with the next successor's key. Keys count successors as if each
had its own entry (a run spans as many counter values as it has successors, in order), so the
queues give up successors in the same order as one entry per successor would, for a fraction of
the pushes: most successors of a lazy search are never taken."""
from __future__ import annotations

from heapq import heappop, heapreplace

from .heuristics import DEAD_END, adapt_cost
from .context import weight_ratio
from .openlists import Alternation
from .result import SearchResult, Status
from .space import SearchSpace

POSITION_BITS = 24                      # successor within its run
RUN_BITS = 40
COUNTER_BITS = 40
POSITION_MASK = (1 << POSITION_BITS) - 1
RUN_MASK = (1 << RUN_BITS) - 1
COUNTER_SHIFT = POSITION_BITS + RUN_BITS
KEY_SHIFT = COUNTER_SHIFT + COUNTER_BITS
NEXT = (1 << COUNTER_SHIFT) + 1         # the key of a run's next successor: counter and position + 1


def lazy_greedy(ctx) -> SearchResult:
    return lazy_search(ctx, weight=None)


def lazy_wastar(ctx) -> SearchResult:
    weight = ctx.options.weight
    return lazy_search(ctx, weight=5 if weight is None else weight)


def lazy_search(ctx, weight=None, cost_type=None, bound=None) -> SearchResult:
    """weight None: greedy (key h); otherwise key g + weight * h. `bound` prunes real costs >= bound."""
    task, options, stats = ctx.task, ctx.options, ctx.statistics
    cost_type = cost_type or options.cost_type
    bound = options.bound if bound is None else bound
    heuristics = ctx.heuristics(cost_type)
    n_h = len(heuristics)
    helpers = [i for i, h in enumerate(heuristics) if h.provides_preferred] if options.preferred else []
    evaluators = [h.evaluate_preferred if i in helpers else h.evaluate for i, h in enumerate(heuristics)]
    path_dependent = [h for h in heuristics if h.path_dependent]
    # as Fast Downward: with preferred operators, every heuristic also orders a list of the states
    # they lead to, whichever heuristics named them (lama's landmark count guides among h_FF's
    # helpful actions that way: visitall p09 305 expansions instead of 7,855)
    n_preferred = n_h if helpers else 0
    open_list = Alternation([False] * n_h + [True] * n_preferred, options.boost)
    push, choose = open_list.push, open_list.choose
    if weight is None:
        wn, wd = 1, 0                   # key h
    else:
        wn, wd = weight_ratio(weight)
    costs = [adapt_cost(a.cost, cost_type) for a in task.actions]
    real_costs = [a.cost for a in task.actions]
    applicable, successor = ctx.successors.applicable, ctx.successors.successor
    reopen = options.reopen_closed and weight is not None
    expansion_limit = options.max_expansions if options.max_expansions is not None else float("inf")
    goal, goal_neg = task.goal_mask, task.goal_neg_mask
    if len(task.actions) > POSITION_MASK:
        raise ValueError("too many actions for lazy search's packed queue entries")
    one_key = not wd or len(set(costs)) <= 1        # all successors of a state share their key
    runs: list[tuple[int, list[int]]] = []          # (state id, successors' actions), where one_key

    space = SearchSpace()
    index, states, parent, via, g = space.index, space.states, space.parent, space.via, space.g
    real_g: list[int] = []
    dead: list[bool] = []

    state = task.init
    values = ctx.initial_values(heuristics, evaluators)
    if values is None:
        return SearchResult(Status.UNSOLVABLE, statistics=stats)
    best = list(values)
    sid = space.add(state, -1, -1, 0)
    real_g.append(0)
    dead.append(False)
    counter = 0

    while True:
        # `state` (id `sid`) is evaluated, alive and not yet expanded
        if state & goal == goal and not state & goal_neg:
            return ctx.solution(space.plan(sid))
        stats.expanded += 1
        if stats.expanded > expansion_limit:
            return SearchResult(Status.INCOMPLETE, statistics=stats, message="expansion limit")
        gs, rgs = g[sid], real_g[sid]
        stats.g = gs
        ops = applicable(state)
        stats.generated += len(ops)
        preferred = set()
        for i in helpers:
            preferred.update(heuristics[i].preferred)
        if bound is not None:
            ops = [a for a in ops if rgs + real_costs[a] < bound]
        if not one_key:
            # keys differ by action cost: one entry per successor, the action where a run's
            # position goes and the state id where its run index goes
            for a in ops:
                entry = (counter << RUN_BITS | sid) << POSITION_BITS | a
                counter += 1
                g2 = wd * (gs + costs[a])
                for i in range(n_h):
                    push(i, (g2 + wn * values[i]) << KEY_SHIFT | entry)
                if a in preferred:
                    for i in range(n_h):
                        push(n_h + i, (g2 + wn * values[i]) << KEY_SHIFT | entry)
        elif ops:
            g2 = wd * (gs + costs[ops[0]])
            entry = (counter << RUN_BITS | len(runs)) << POSITION_BITS
            runs.append((sid, ops))
            for i in range(n_h):
                push(i, (g2 + wn * values[i]) << KEY_SHIFT | entry)
            if preferred:
                chosen = [a for a in ops if a in preferred]
                if chosen:
                    entry = (counter << RUN_BITS | len(runs)) << POSITION_BITS
                    runs.append((sid, chosen))
                    for i in range(n_h):
                        push(n_h + i, (g2 + wn * values[i]) << KEY_SHIFT | entry)
            counter += len(ops)

        while True:                     # take the next successor whose state is worth evaluating
            heap = choose()
            if heap is None:
                return SearchResult(Status.UNSOLVABLE, statistics=stats)
            key = heap[0]
            position = key & POSITION_MASK
            if one_key:
                p, run = runs[(key >> POSITION_BITS) & RUN_MASK]
                a = run[position]
                if position + 1 < len(run):
                    heapreplace(heap, key + NEXT)
                else:
                    heappop(heap)
            else:
                heappop(heap)
                a, p = position, (key >> POSITION_BITS) & RUN_MASK
            parent_state = states[p]
            state = successor(parent_state, a)
            g2 = g[p] + costs[a]
            t = index.get(state)
            if t is not None:
                if not (reopen and not dead[t] and g2 < g[t]):
                    continue
                stats.reopened += 1
            for h in path_dependent:
                h.notify_transition(parent_state, a, state)
            values = [e(state) for e in evaluators]
            stats.evaluated += 1
            if t is None:
                t = space.add(state, p, a, g2)
                real_g.append(real_g[p] + real_costs[a])
                dead.append(False)
            else:
                g[t], parent[t], via[t], real_g[t] = g2, p, a, real_g[p] + real_costs[a]
            if DEAD_END in values:
                dead[t] = True
                stats.dead_ends += 1
                continue
            progress = False
            for i in range(n_h):
                if values[i] < best[i]:
                    best[i] = values[i]
                    progress = True
            if progress:
                stats.best_h = best[0]
                open_list.boost()
            sid = t
            break
