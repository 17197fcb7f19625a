"""The Plan: what every planner returns and every consumer (record, validate, replay) reads.

The IPC plan text and the MCAP run file are two views of one Plan.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True, slots=True)
class PlanStep:
    """One action of a plan with its arguments and cost."""
    action: str
    args: tuple[str, ...]
    cost: int | float = 1
    values: dict[str, Any] | None = field(default=None, compare=False)  # continuous values bound by streams

    @property
    def label(self) -> str:
        return f"({' '.join((self.action, *self.args))})"


@dataclass(frozen=True, slots=True)
class Plan:
    """A plan as every output writes it (stdout, --plan-file, the run file), with who found it."""
    steps: tuple[PlanStep, ...]
    unit_cost: bool = True                         # the task has no action costs
    planner: str = ""                              # the configuration that found it, e.g. "astar(lmcut())"
    statistics: dict[str, Any] = field(default_factory=dict, compare=False)
    decomposition: Any = field(default=None, compare=False)  # HTN plans: the decomposition tree (tampcli.htn)

    @property
    def cost(self) -> int | float:
        return sum(s.cost for s in self.steps)

    def __len__(self) -> int:
        return len(self.steps)

    def to_ipc(self) -> str:
        """The IPC / Fast Downward plan format."""
        lines = [s.label for s in self.steps]
        kind = "unit cost" if self.unit_cost else "general cost"
        cost = self.cost
        if isinstance(cost, float) and cost.is_integer():
            cost = int(cost)
        lines.append(f"; cost = {cost} ({kind})")
        return "\n".join(lines) + "\n"


def grounded_plan(task, action_ids, **about) -> Plan:
    """The Plan of a grounded task's actions by id (a tampcli.ground Task: their names, arguments
    and costs), unit cost when the task has no action costs; `about`: planner, statistics."""
    actions = task.actions
    return Plan(tuple(PlanStep(actions[a].name, actions[a].args, actions[a].cost) for a in action_ids),
                unit_cost=not task.uses_costs, **about)
