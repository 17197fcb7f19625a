"""Open lists as heaps of packed int keys, and FD's alternation between several of them.

Keys pack (priority, tie-breaker, entry) into one int so a push builds no tuple; the entry sits in
the low bits, the priority in the high bits.
"""
from __future__ import annotations

from heapq import heappop, heappush


class Alternation:
    """Pops from the non-empty list used least so far; `boost()` (on heuristic progress) makes the
    preferred-operator lists `boost` pops cheaper, as in Fast Downward's alternation open list."""
    __slots__ = ("heaps", "priorities", "preferred_lists", "boost_amount", "_single")

    def __init__(self, preferred_only: list[bool], boost: int = 1000):
        self.heaps = [[] for _ in preferred_only]
        self.priorities = [0] * len(preferred_only)
        self.preferred_lists = [i for i, p in enumerate(preferred_only) if p]
        self.boost_amount = boost
        self._single = self.heaps[0] if len(self.heaps) == 1 else None

    def push(self, i: int, key: int) -> None:
        heappush(self.heaps[i], key)

    def pop(self) -> int | None:
        heap = self.choose()
        return None if heap is None else heappop(heap)

    def choose(self) -> list | None:
        """The heap whose turn it is (counted as used), or None when all are empty; the caller
        takes its smallest key."""
        single = self._single
        if single is not None:
            return single if single else None
        heaps, priorities = self.heaps, self.priorities
        best = -1
        for i, heap in enumerate(heaps):
            if heap and (best < 0 or priorities[i] < priorities[best]):
                best = i
        if best < 0:
            return None
        priorities[best] += 1
        return heaps[best]

    def boost(self) -> None:
        for i in self.preferred_lists:
            self.priorities[i] -= self.boost_amount

    def __bool__(self) -> bool:
        return any(self.heaps)
