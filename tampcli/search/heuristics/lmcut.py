"""LM-cut (Helmert & Domshlak 2009): repeatedly find a cut of operators that every relaxed plan
must cross, justified by h_max, add its cheapest cost and make that much of each cut operator free.
Admissible and usually far better informed than h_max.

As in Fast Downward: every operator's h_max supporter (its dearest precondition), the goal plateau
reached backwards through free operators, the cut (operators from facts reachable without the
plateau into it), and an incremental h_max update after each cut. The cut differs in how it is
found: instead of sweeping forward over everything reachable from the state, which is most of the
task at every cut, each fact counts its reached achievers and the plateau's deaths are propagated
(a fact dies when its last live achiever does), which touches only what lies behind the plateau.
Where free operators form a cycle that only the plateau feeds, the counts keep the cycle alive, so
the cut may hold a few more operators than FD's: still a landmark, so still admissible.

Where preconditions tie for dearest, the supporter is the one with the highest id, in the first
exploration (it settles last) and in the updates after a cut alike, so an update picks the supporter
an exploration from scratch would. Keeping the old supporter on a tie instead gives much weaker
values where ties abound: 5 instead of 8 (the optimum) in freecell p01's initial state, where A*
then expanded 586 states instead of 8. Among tied goals, the goal operator first prefers one that
fewer free operators reach: the plateau grows backwards through free operators, so a goal that an
earlier cut already paid for would pull the achievers of other goals into one cut, counted once
where they should count apiece (visitall p07's initial state: 16 instead of its optimum 24, and
A* expanded 37,258 states instead of 27; freecell p02 2,914 instead of 142). And while the plateau
is marked, a free operator whose supporter ties with another precondition takes the first one
already in the plateau or reached by no free operator, as Fast Downward does since its goal-zone
and border detection (on by default in the FD we compare with; without them FD gets 5 on mprime
p07's initial state, as tamp did, with them 7): the plateau grows less, the cuts stay apart.
mprime p07 A* 665 -> 46 expansions, satellite p05 640 -> 68, freecell p02 142 -> 32; rovers,
as in FD, loses (p05 26,156 -> 62,169; FD 53,192). Any choice among tied preconditions gives
landmarks, so none of this costs admissibility.

Each fact keeps the list of operators it supports; entries go stale when a supporter changes (they
are skipped by a check, and sets keep an operator from being counted twice).

An action with conditional effects is one relaxed operator adding every effect as if its condition
held, as in Fast Downward (an operator per effect would let one action be counted in several cuts);
that relaxes further, so it stays admissible. Axioms are free operators.
"""
from __future__ import annotations

from heapq import heappop, heappush

from . import DEAD_END, Heuristic
from .kernel import compiled_lmcut
from .relaxed import INFINITY, relaxed_task, state_facts


class LMCut(Heuristic):
    incremental = True

    def __init__(self, task, cost_type="normal"):
        super().__init__(task, cost_type)
        rt = relaxed_task(task, cost_type, unconditional=True)
        compiled = compiled_lmcut(rt)
        if compiled is not None:
            self._use_compiled(compiled, rt)
            return
        goal_fact = rt.n_facts                   # artificial: the goal operator's effect
        n = rt.n_facts + 1
        true_fact = rt.true_fact
        goal_op = rt.goal_op
        op_pre = rt.op_pre
        op_eff = rt.op_eff[:goal_op] + ((goal_fact,),)
        fact_ops = rt.fact_ops + ((),)
        achievers = rt.achievers + ((goal_op,),)
        base_costs = list(rt.op_cost)
        counts = list(rt.pre_count)
        n_ops = len(op_pre)
        infinite = [INFINITY] * n
        no_supporter = [-1] * n_ops
        unmarked = [False] * n
        no_achievers = [0] * n
        negative, offset = rt.neg_mask, rt.n_task_facts

        goal_pre = rt.goal                       # ascending ids; empty: the goal op needs TRUE only

        def dearest_goal(hmax, cost, supporter):
            """The goal operator's supporter: a dearest goal, the one fewest free reached operators add,
            then the highest id."""
            top = max([hmax[g] for g in goal_pre])
            best = -1
            fewest = INFINITY
            for g in goal_pre:
                if hmax[g] == top:
                    k = 0
                    for op in achievers[g]:
                        if not cost[op] and supporter[op] >= 0:
                            k += 1
                    if k <= fewest:
                        best, fewest = g, k
            return best

        def cut_costs(state, cost, found):
            """LM-cut from `state` under `cost` (consumed); each cut is appended to `found` if given."""
            hmax = infinite[:]
            supporter = no_supporter[:]          # op -> its dearest precondition (-1: unreached)
            supports = [[] for _ in range(n)]    # fact -> ops it is (or was) the supporter of
            unsatisfied = counts[:]
            reaching = no_achievers[:]           # fact -> how many reached operators add it
            start = state_facts(state | (negative & ~state) << offset if negative else state)
            start.append(true_fact)
            for f in start:
                hmax[f] = 0
            heap = [(0, f) for f in start]       # ascending: a heap already
            while heap:
                c, f = heappop(heap)
                if hmax[f] < c:
                    continue
                supported = supports[f]
                for op in fact_ops[f]:
                    u = unsatisfied[op] - 1
                    unsatisfied[op] = u
                    if not u:
                        supporter[op] = f
                        supported.append(op)
                        v = c + cost[op]
                        for e in op_eff[op]:
                            reaching[e] += 1
                            if v < hmax[e]:
                                hmax[e] = v
                                heappush(heap, (v, e))
            if hmax[goal_fact] == INFINITY:
                return DEAD_END
            if goal_pre:
                g = dearest_goal(hmax, cost, supporter)
                if g != supporter[goal_op]:
                    supporter[goal_op] = g
                    supports[g].append(goal_op)

            is_start = unmarked[:]
            for f in start:
                is_start[f] = True
            h = 0
            while hmax[goal_fact]:
                zone = unmarked[:]               # the goal plateau
                zone[goal_fact] = True
                plateau = [goal_fact]
                stack = [goal_fact]
                while stack:
                    p = stack.pop()
                    for op in achievers[p]:
                        if not cost[op] and supporter[op] >= 0:
                            s = supporter[op]
                            # a tie goes to a precondition in the plateau already, or one that no
                            # free operator reaches, where the plateau stops (FD's goal-zone and
                            # border detection)
                            c = hmax[s]
                            for q in op_pre[op]:
                                if hmax[q] == c and (zone[q] or all(cost[o] for o in achievers[q])):
                                    if q != s:
                                        supporter[op] = q
                                        supports[q].append(op)
                                        s = q
                                    break
                            if not zone[s]:
                                zone[s] = True
                                plateau.append(s)
                                stack.append(s)

                # A fact is cut off from the state when the plateau holds all that justifies it:
                # count each fact's live achievers, kill the plateau, propagate the deaths.
                live = reaching[:]
                dead = zone[:]
                blocked = {}                     # operators with an effect in the plateau, in the
                #                                  order met (a dict: the cut's order is fixed)
                killed = set()
                doomed = plateau[:]

                def lose(op):
                    # one live achiever fewer for each effect of `op`; a fact left with none dies
                    for e in op_eff[op]:
                        live[e] -= 1
                        if not live[e] and not dead[e] and not is_start[e]:
                            dead[e] = True
                            doomed.append(e)

                for p in plateau:
                    for op in achievers[p]:
                        if supporter[op] >= 0 and op not in blocked:
                            blocked[op] = None
                            lose(op)
                while doomed:
                    f = doomed.pop()
                    for op in supports[f]:
                        if supporter[op] == f and op not in blocked and op not in killed:
                            killed.add(op)
                            lose(op)
                cut = [op for op in blocked if not dead[supporter[op]]]

                least = min([cost[op] for op in cut])
                h += least
                if found is not None:
                    found.append((frozenset(cut), least))
                for op in cut:
                    cost[op] -= least
                # h_max only falls: propagate from the cut operators' effects
                heap = []
                for op in cut:
                    v = hmax[supporter[op]] + cost[op]
                    for e in op_eff[op]:
                        if v < hmax[e]:
                            hmax[e] = v
                            heappush(heap, (v, e))
                goal_moved = False
                while heap:
                    c, f = heappop(heap)
                    if hmax[f] < c:
                        continue
                    for op in supports[f]:
                        if supporter[op] != f:
                            continue
                        if op == goal_op:
                            # nothing needs the goal fact's value before the update ends: choose the
                            # goal operator's supporter once, among final values
                            goal_moved = True
                            continue
                        best = f
                        best_cost = c
                        for p in op_pre[op]:
                            if hmax[p] > best_cost or hmax[p] == best_cost and p > best:
                                best, best_cost = p, hmax[p]
                        if best != f:
                            supporter[op] = best
                            supports[best].append(op)
                        v = best_cost + cost[op]
                        for e in op_eff[op]:
                            if v < hmax[e]:
                                hmax[e] = v
                                heappush(heap, (v, e))
                if goal_moved:
                    best = dearest_goal(hmax, cost, supporter)
                    if best != supporter[goal_op]:
                        supporter[goal_op] = best
                        supports[best].append(goal_op)
                    hmax[goal_fact] = min(hmax[goal_fact], hmax[best] + cost[goal_op])
            return h

        def evaluate(state):
            return cut_costs(state, base_costs[:], None)

        op_of_action = {}
        for op, a in enumerate(rt.op_action):
            if a >= 0:
                op_of_action[a] = op
        parent_cuts = [None, ()]            # the last expanded parent and its cuts

        def evaluate_successor(parent, action_id, state):
            # Pommerening & Helmert's incremental LM-cut: a cut of the parent that does not hold the
            # action just applied is a landmark of the successor too, at the same cost share
            if parent_cuts[0] != parent:
                found = []
                cut_costs(parent, base_costs[:], found)
                parent_cuts[0], parent_cuts[1] = parent, found
            applied = op_of_action.get(action_id, -1)
            cost = base_costs[:]
            kept = 0
            for cut, share in parent_cuts[1]:
                if applied not in cut:
                    kept += share
                    for op in cut:
                        cost[op] -= share
            h = cut_costs(state, cost, None)
            return h if h == DEAD_END else kept + h

        self.evaluate = evaluate
        self.evaluate_successor = evaluate_successor

    def _use_compiled(self, compiled, rt) -> None:
        """The same values from kernel.py's LMCut, which takes relaxed states."""
        self.evaluate = rt.on_states(compiled.evaluate)
        if not rt.neg_mask:
            self.evaluate_successor = compiled.evaluate_successor
            return
        relaxed, evaluate_successor = rt.relaxed_state, compiled.evaluate_successor
        self.evaluate_successor = lambda parent, action_id, state: evaluate_successor(
            relaxed(parent), action_id, relaxed(state))
