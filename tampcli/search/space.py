"""The search space: states by id, with parent pointers to read a plan back."""
from __future__ import annotations


class SearchSpace:
    """Parallel lists indexed by state id; searches bind the lists to locals in their loops."""
    __slots__ = ("index", "states", "parent", "via", "g")

    def __init__(self):
        self.index: dict[int, int] = {}
        self.states: list[int] = []
        self.parent: list[int] = []
        self.via: list[int] = []          # the action id that reached the state from its parent
        self.g: list[int] = []

    def add(self, state: int, parent: int, action: int, g: int) -> int:
        sid = len(self.states)
        self.index[state] = sid
        self.states.append(state)
        self.parent.append(parent)
        self.via.append(action)
        self.g.append(g)
        return sid

    def plan(self, sid: int) -> list[int]:
        parent, via = self.parent, self.via
        out = []
        while parent[sid] >= 0:
            out.append(via[sid])
            sid = parent[sid]
        out.reverse()
        return out
