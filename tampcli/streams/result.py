"""What a stream planning run returns: the plan (with its continuous values), counts, and why not."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .. import exitcodes
from ..plan import Plan

SOLVED = "solved"
UNSOLVABLE = "unsolvable"          # no plan even if every stream gave every value it could
OUT_OF_TIME = "out of time"
OUT_OF_MEMORY = "out of memory"
INTERRUPTED = "interrupted"
SAMPLE_LIMIT = "sample limit"      # --max-samples reached
EXHAUSTED = "exhausted"            # every stream instance is used up, no plan
STALLED = "stalled"                # the planner keeps proposing skeletons that no sampling can advance

_EXIT = {
    SOLVED: exitcodes.SUCCESS,
    UNSOLVABLE: exitcodes.UNSOLVABLE,
    OUT_OF_TIME: exitcodes.OUT_OF_TIME,
    OUT_OF_MEMORY: exitcodes.OUT_OF_MEMORY,
    INTERRUPTED: exitcodes.INTERRUPTED,
    SAMPLE_LIMIT: exitcodes.UNSOLVED_INCOMPLETE,
    EXHAUSTED: exitcodes.UNSOLVABLE,
    STALLED: exitcodes.UNSOLVED_INCOMPLETE,
}


@dataclass
class SkeletonRecord:
    """One skeleton tried, in words, and what became of it."""
    number: int
    lines: list[str]
    outcome: str = "not sampled"


@dataclass
class StreamSolution:
    status: str
    plan: Plan | None
    statistics: dict[str, Any]
    explanation: list[str] = field(default_factory=list)     # why there is no plan, in sentences
    skeletons: list[SkeletonRecord] = field(default_factory=list)
    streams: dict[str, dict[str, Any]] = field(default_factory=dict)   # per stream: calls, successes ...

    @property
    def solved(self) -> bool:
        return self.plan is not None

    @property
    def exit_code(self) -> int:
        return _EXIT.get(self.status, exitcodes.UNSOLVED_INCOMPLETE)

    def report(self, explain: bool = False) -> str:
        """The explanation (and with `explain`, the skeletons and stream statistics) as text."""
        lines = []
        if not self.solved:
            lines.append(f"no plan: {self.status}")
            lines.extend(f"  {sentence}" for sentence in self.explanation)
        if explain or not self.solved:
            shown = self.skeletons if explain else self.skeletons[-3:]
            if shown:
                lines.append("skeletons tried" + ("" if explain else " (the last ones)") + ":")
                for s in shown:
                    lines.extend("  " + line for line in s.lines)
                    lines.append(f"    -> {s.outcome}")
        if explain:
            lines.append("streams:          calls  successes  outputs  time (ms)")
            for name, st in self.streams.items():
                lines.append(f"  {name:<16}{st['calls']:>6}  {st['successes']:>9}  {st['outputs']:>7}  "
                             f"{st['time'] * 1000:>9.2f}")
        return "\n".join(lines)
