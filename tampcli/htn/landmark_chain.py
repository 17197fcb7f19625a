"""The action landmarks a state still needs before the goal, and a best-first order on them:
htn-lifted-landmarks.

A fluent predicate that a goal atom the state lacks needs, and that one action schema alone
adds, can only come from that schema: the schema is a landmark, and the predicates of its
precondition that the state lacks are needed in turn (backward, on predicates, as goal_reach.py
relaxes). In a plan-recognition compilation the landmarks are the observations still to be
made: Monroe Partially-Observable's goal `(l7)` is added by `p_6` alone, which needs `(l6)`,
added by `p_5` alone, ... down to the one whose `(lk)` holds. `remaining(state)` counts them.

htn-lifted's depth first commits to a top-level task and its arguments and then searches below
it whatever it costs; every top-level task can reach every observation in goal_reach.py's
patterns, so it spends its time on the wrong ones. `best_first` expands instead the network
with the least WEIGHT * remaining + the effectful actions applied so far: a decomposition that
makes the next observation with fewer unobserved actions before it comes first, whichever
top-level task it is under. Once the goal holds (nothing remaining) what is left is to finish
the network, and that goes depth first.

Where best first comes first (`leads`, planners.py's "auto"): the count falls as the plan
makes progress only where each landmark stands for about one of its actions. Where the initial
state needs more landmarks than it lacks goal atoms, some landmark is needed behind another, an
ordered chain down to few goal atoms (a plan recognition's observations, each made once, down to
the one marker fact of Monroe's goal): the count falls with each one made, and best first goes
first. Otherwise the landmarks are a few action schemas that each lacking goal atom needs an
instance of (Rover-GTOHP's `communicate_image_data` for each of 19 goal atoms): the count stays
until the last instance is made, best first becomes breadth first on the actions applied, and
depth first goes first. The test sees the count, not where the landmarks fall in the plan
(Assembly's two are its first action and its last: the count is flat in between, as on Rover),
so planners.py gives best first only a short first turn. Either order runs the same planners,
so the choice costs no plan.

Sound: the order is the only change. The networks, their successors and the closed set are
htn-lifted's; nothing is cut that htn-lifted keeps, so a plan found is one htn-lifted could
find, and the search ends without one only where htn-lifted's would.
"""
from __future__ import annotations

import heapq
import itertools
import time

from ..search.limits import release

WEIGHT = 2      # an observation made is worth two unobserved actions


class LandmarkChain:
    """`remaining(state)`: how many action landmarks the state still needs (goal_reach.py's predicates)."""

    def __init__(self, reach):
        self.reach = reach
        self.cache: dict[tuple, int] = {}
        adders: dict[int, list[int]] = {}
        for k, (_, _, _, adds) in enumerate(getattr(reach, "achievers", ())):
            for i in range(adds.bit_length()):
                if adds >> i & 1:
                    adders.setdefault(i, []).append(k)
        self.sole = {i: ks[0] for i, ks in adders.items() if len(ks) == 1}   # predicate -> its only adder

    def remaining(self, state: int) -> int:
        lacking = self.reach.lacking(state) if self.reach.goal else None
        if lacking is None:
            return 0
        need, have = lacking
        key = (need, have)
        count = self.cache.get(key)
        if count is None:
            count = self.cache[key] = self._chain(need & ~have, have)
        return count

    def leads(self, state: int) -> bool:
        """Whether `state` needs more landmarks than it lacks goal atoms (above): then best first
        comes before depth first."""
        return self.remaining(state) > (self.reach.goal_mask & ~state).bit_count()

    def _chain(self, need: int, have: int) -> int:
        """The landmarks backward from the predicates in `need`: each one's sole adder, and what it
        needs that `have` lacks."""
        landmarks, seen, todo = set(), 0, need
        while todo:
            i = todo.bit_length() - 1
            todo &= ~(1 << i)
            if seen >> i & 1:
                continue
            seen |= 1 << i
            k = self.sole.get(i)
            if k is not None and k not in landmarks:
                landmarks.add(k)
                todo |= self.reach.achievers[k][2] & ~have & ~seen
        return len(landmarks)


def best_first(start, children, expandable, goal_holds, remaining, counts: dict, deadline: float | None):
    """(status, trace) of htn-lifted's search in the order above: `start` is the root node (state,
    network, trace), `children` htn-lifted's successors of a node, `expandable(state, network)` its
    loop check. Of equal keys the one with fewer landmarks left goes first (an observation made
    with two more actions before the two actions of a network still short of it: Monroe
    Partially-Observable, docs/performance.md, session 26), then last in first out, a node's
    children in the order they come."""
    tick = itertools.count()
    heap = [(0, 0, 0, 0, *start)]
    while heap:
        _, _, _, done, state, network, trace = heapq.heappop(heap)
        counts["expanded"] += 1
        if not counts["expanded"] & 255 and deadline is not None and time.monotonic() > deadline:
            release(heap)
            return "timeout", None
        if network is None:
            if goal_holds(state):
                return "solved", trace
            continue
        if not expandable(state, network):
            continue
        here = remaining(state)
        for after, rest, t in reversed(list(children(state, network, trace))):
            applied = done + (after != state)
            left = remaining(after) if after != state else here
            heapq.heappush(heap, (WEIGHT * left + applied if left else -1, left, -next(tick), applied, after, rest, t))
    return "exhausted", None
