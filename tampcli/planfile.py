"""Reading plan files into a Plan: the IPC / Fast Downward form and VAL's timestamped form.

    (unstack b a)                      one step per line, any case
    ; cost = 6 (unit cost)             the cost the plan claims (Fast Downward writes it)
    ; value t5 = {"value": [...], "stream": "plan-motion", "inputs": ["q0", "q4"], ...}
                                       a stream plan's bound value, after the first step using it
    0.00100: (load hoist0 crate1 truck1 depot0) [1.0]    VAL's timestamped form, durations ignored

The value lines are what `tamp plan` writes for a stream plan (the JSON form of each value and
where it came from, as the run file's steps hold them, docs/streams.md), so a plan file alone is
validated as a stream plan; other planners and validators read them as comments. Other `;` comments and blank lines are skipped; `sas_plan.N` files are read the same way.
Timestamped steps are ordered by their time (stable, so equal times keep file order). A
line that is none of these is a located error.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

from .lang.errors import Diagnostic, SourceError, source_line
from .lang.model import Loc
from .lang.parser import read_source
from .plan import Plan, PlanStep

_STEP = re.compile(
    r"""\s*(?:(?P<time>[0-9]+(?:\.[0-9]*)?|\.[0-9]+)\s*:\s*)?   # VAL's `0.001:`
        \(\s*(?P<body>[^()\s;][^();]*?)\s*\)                    # (action arg ...)
        \s*(?:\[[^\]]*\])?\s*$                                  # VAL's `[duration]`""",
    re.VERBOSE,
)
_COST = re.compile(r";\s*cost\s*=\s*(?P<cost>[^\s(]+)\s*(?:\((?P<kind>[^)]*)\))?", re.IGNORECASE)
_VALUE = re.compile(r";\s*value\s+(?P<name>[^\s=]+)\s*=\s*(?P<entry>\{.*\})\s*$")
_NAME = re.compile(r"[^\s()]+")


@dataclass(frozen=True)
class PlanFile:
    """A classical plan file as read: the plan, its claimed cost, where each step stands."""
    path: str
    plan: Plan
    claimed_cost: int | float | None          # from a `; cost = N` line
    step_locs: tuple[Loc, ...]                # where each step of `plan` stands
    cost_loc: Loc | None = None


def first_values(step: PlanStep, shown: set[str]) -> list[tuple[str, dict]]:
    """(name, entry) of the stream-made values `step` uses and no step before it (`shown`: those
    already written, updated)."""
    first = []
    for name, entry in (step.values or {}).items():
        if name in shown or not isinstance(entry, dict) or "stream" not in entry:
            continue
        shown.add(name)
        first.append((name, entry))
    return first


def value_lines(step: PlanStep, shown: set[str]) -> list[str]:
    """The `; value` lines of `first_values(step, shown)`."""
    return [f"; value {name} = {json.dumps(entry, separators=(', ', ': '))}"
            for name, entry in first_values(step, shown)]


def read_plan_file(path: str | Path) -> PlanFile:
    """A plan file as a Plan (steps cost 1: plan files do not say what each step costs)."""
    return parse_plan_text(read_source(path), str(path))


def _number(text: str) -> int | float:
    value = float(text)
    return int(value) if value.is_integer() and "." not in text and "e" not in text.lower() else value


def parse_plan_text(text: str, name: str = "<plan>") -> PlanFile:
    steps: list[tuple[float, int, PlanStep, Loc]] = []
    claimed = kind = cost_loc = None
    values: dict[int, dict] = {}            # step (in file order) -> its bound values
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith(";"):
            v = _VALUE.match(stripped)
            if v and steps:
                try:
                    entry = json.loads(v["entry"])
                except ValueError as exc:
                    raise _error(name, text, number, line.index(";") + 1, f"the value of {v['name']} is not JSON: {exc}",
                                 "a value line is '; value NAME = {\"value\": ..., \"stream\": ...}'") from None
                values.setdefault(len(steps) - 1, {})[v["name"].lower()] = entry
                continue
            m = _COST.match(stripped)
            if m:
                try:
                    claimed = _number(m["cost"])
                except ValueError:
                    raise _error(name, text, number, line.index(";") + 1, f"'{m['cost']}' is not a number",
                                 "write the cost line as '; cost = 12 (unit cost)'") from None
                kind, cost_loc = m["kind"], Loc(name, number, line.index(";") + 1)
            continue
        code = stripped.split(";", 1)[0] if ";" in stripped else stripped  # a comment after the step
        m = _STEP.fullmatch(code)
        if not m:
            col = len(line) - len(line.lstrip()) + 1
            raise _error(name, text, number, col, "expected a plan step like '(action arg1 arg2)'",
                         "a plan file has one step per line; ';' starts a comment")
        words = _NAME.findall(m["body"].lower())
        time = float(m["time"]) if m["time"] else 0.0
        loc = Loc(name, number, line.index("(") + 1)
        steps.append((time, len(steps), PlanStep(words[0], tuple(words[1:])), loc))
    if values:
        # a value is written after the first step using it: the later steps naming it get it too
        known: dict[str, dict] = {}
        for i, (_, _, step, _) in enumerate(steps):
            known.update(values.get(i, {}))
            reused = {a: known[a] for a in step.args if a in known and a not in values.get(i, {})}
            if reused:
                values[i] = {**values.get(i, {}), **reused}
        steps = [(t, i, PlanStep(step.action, step.args, step.cost, values.get(i)), loc) for t, i, step, loc in steps]
    steps.sort(key=lambda s: (s[0], s[1]))
    unit = kind is None or kind.strip().lower() != "general cost"
    plan = Plan(tuple(s[2] for s in steps), unit_cost=unit)
    return PlanFile(name, plan, claimed, tuple(s[3] for s in steps), cost_loc)


def _error(name: str, text: str, line: int, col: int, message: str, hint: str) -> SourceError:
    return SourceError(Diagnostic(Loc(name, line, col), message, source_line=source_line(text, line), hint=hint))
