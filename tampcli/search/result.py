"""What a search reports: a status, the plan it found (action ids), and counters."""
from __future__ import annotations

import enum
from dataclasses import dataclass, field

from .. import exitcodes


class Status(enum.Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"           # a complete search ran out of states: no plan exists
    INCOMPLETE = "incomplete"           # an incomplete search gave up: nothing is proved
    OUT_OF_TIME = "out of time"
    OUT_OF_MEMORY = "out of memory"
    INTERRUPTED = "interrupted"

    @property
    def exit_code(self) -> int:
        return _EXIT_CODES[self]


_EXIT_CODES = {
    Status.SOLVED: exitcodes.SUCCESS,
    Status.UNSOLVABLE: exitcodes.UNSOLVABLE,
    Status.INCOMPLETE: exitcodes.UNSOLVED_INCOMPLETE,
    Status.OUT_OF_TIME: exitcodes.OUT_OF_TIME,
    Status.OUT_OF_MEMORY: exitcodes.OUT_OF_MEMORY,
    Status.INTERRUPTED: exitcodes.INTERRUPTED,
}


class Statistics:
    """Counters a search updates as it goes; the live status line reads them from another thread."""
    __slots__ = ("expanded", "generated", "evaluated", "reopened", "dead_ends", "initial_h", "best_h",
                 "f", "g", "plans_found", "search_time")

    def __init__(self):
        self.expanded = 0
        self.generated = 0
        self.evaluated = 0
        self.reopened = 0
        self.dead_ends = 0
        self.initial_h = None
        self.best_h = None
        self.f = None                   # A*: the f layer being expanded
        self.g = 0
        self.plans_found = 0
        self.search_time = 0.0

    def as_dict(self) -> dict:
        return {name: getattr(self, name) for name in self.__slots__}


@dataclass
class SearchResult:
    """What a search returns: how it ended, the plan as action indices, its cost, whether it is proved optimal."""
    status: Status
    plan: list[int] | None = None        # indices into task.actions
    cost: int | None = None              # in the task's own costs
    optimal: bool = False                # the configuration proves its plans cost-optimal
    statistics: Statistics = field(default_factory=Statistics)
    message: str = ""

    @property
    def solved(self) -> bool:
        return self.plan is not None

    @property
    def exit_code(self) -> int:
        return exitcodes.SUCCESS if self.plan is not None else self.status.exit_code
