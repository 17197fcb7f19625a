"""The (compound task, state) pairs above a task in its decomposition tree, for the loop check of
htn-dfs and the lifted searches: a task met again inside itself, in the same state, is a loop.

Each decomposition adds one pair to its task's ancestry, and every subtask of the method shares
the result. One frozenset copied at every level costs each decomposition time and memory in
proportion to its depth: on a recursion one level per action, as Towers', that is most of the
lifted search's memory (docs/performance.md, session 21). Here an ancestry is a tuple of frozensets, the newest and
smallest first, whose sizes fall like the digits of a binary counter: adding a pair merges the
newest sets while the one before is no larger than what is being merged. A path of n additions
so copies O(n log n) pairs in all, the versions along it share the older sets, and a lookup asks
O(log n) of them.
"""
from __future__ import annotations

EMPTY: tuple = ()


def add(ancestry: tuple, pair) -> tuple:
    """`ancestry` and `pair` (which it must not hold yet)."""
    merged, k = frozenset((pair,)), 0
    while k < len(ancestry) and len(ancestry[k]) <= len(merged):
        merged = ancestry[k] | merged
        k += 1
    return (merged, *ancestry[k:])


def holds(ancestry: tuple, pair) -> bool:
    for pairs in ancestry:
        if pair in pairs:
            return True
    return False


def depth(ancestry: tuple) -> int:
    """How many pairs: the compound tasks above."""
    return sum(map(len, ancestry))
