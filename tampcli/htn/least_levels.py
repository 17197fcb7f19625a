"""The fewest levels of compound tasks each task needs to become actions: pruning for
htn-lifted-deepening.

An action needs none; a compound task one more than the cheapest of its methods, a method as
many as its dearest subtask (a choice task: its subtask's), the least fixpoint over the task
decomposition graph, blind to the state and to the arguments. A task that can never be
decomposed has none (it is left to the other checks).

Within a depth bound, a method instance with a subtask that needs more levels than the bound
leaves it cannot become a plan within the bound: the network is cut, and, as every cut of the
bound, searched again with a larger one (so the deepening stays complete). Without a bound
nothing is pruned.
"""
from __future__ import annotations


def least_levels(schemas) -> dict[str, int]:
    """Task name -> the fewest compound levels (itself included) it needs; 0 for an action. A task
    that never becomes actions is missing."""
    least = dict.fromkeys(schemas.actions, 0)
    unknown = float("inf")
    changed = True
    while changed:
        changed = False
        for name, (sub, *_) in schemas.choices.items():
            if least.get(sub, unknown) < least.get(name, unknown):
                least[name] = least[sub]
                changed = True
        for name, methods in schemas.methods.items():
            for m in methods:
                levels = 1 + max((least.get(sub, unknown) for sub, _ in m.subtasks), default=0)
                if levels < least.get(name, unknown):
                    least[name] = levels
                    changed = True
    return least
