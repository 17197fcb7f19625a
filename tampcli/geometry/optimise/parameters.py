"""Motion planner expressions: `trajopt(iterations=50, margin=0.02)` for --motion-planner and --smooth.

A planner declares its parameters as OMPL declares them on a planner object: a name, a type, a
range (or, for a word, its choices) and a default (`Parameter`). The optimisers' come from their Settings dataclasses and the
ranges they declare beside them; every planner also takes the query's own: `time` (TIME), and an
optimiser `margin` and `waypoints` (OPTIMISER_MOTION). `parse_expression` reads `name` or
`name(key=value, ...)`; an unknown key, a value of the wrong type or out of its range is a
UsageError (exit 2) naming what the planner takes.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

from ...lang.errors import UsageError


@dataclass(frozen=True, slots=True)
class Parameter:
    name: str
    kind: type                     # int or float
    default: float
    low: float = -math.inf         # the range, inclusive unless open
    high: float = math.inf
    low_open: bool = False
    description: str = ""
    choices: tuple[str, ...] = ()  # a str parameter's values

    def parse(self, written: str, context: str):
        if self.choices:
            if written not in self.choices:
                raise UsageError(f"{context}: '{self.name}' is one of {', '.join(self.choices)}, not {written!r}")
            return written
        try:
            value = self.kind(written)
        except ValueError:
            raise UsageError(f"{context}: '{self.name}' takes {'an integer' if self.kind is int else 'a number'}, "
                             f"not {written!r}") from None
        if isinstance(value, float) and not math.isfinite(value):
            raise UsageError(f"{context}: '{self.name}' takes a finite number, not {written!r}")
        if value < self.low or (self.low_open and value == self.low) or value > self.high:
            raise UsageError(f"{context}: '{self.name}' must be in {self.range_text()}, not {written}")
        return value

    def range_text(self) -> str:
        if self.choices:
            return "{" + "|".join(self.choices) + "}"
        low = "(" if self.low_open else "["
        return f"{low}{_number(self.low)}, {_number(self.high)}]"

    def describe(self) -> str:
        default = self.default if self.choices else _number(self.default)
        return f"{self.name}={default} {self.kind.__name__} {self.range_text()}"


def _number(v) -> str:
    if v == math.inf:
        return "inf"
    return str(int(v)) if float(v).is_integer() and abs(v) < 1e15 else f"{v:g}"


# the query's own settings (MotionSettings' fields they set): every planner's, and the optimisers'
TIME = Parameter("time", float, 2.0, 0.0, low_open=True, description="s: the time limit of one query")
OPTIMISER_MOTION = (
    Parameter("margin", float, 0.03, 0.0, 1.0, description="m: the clearance the optimiser aims for"),
    Parameter("waypoints", int, 32, 2, 1000, description="the trajectory's free configurations"),
)
MOTION_FIELDS = {"time": "time_limit", "margin": "margin", "waypoints": "waypoints"}

_EXPRESSION = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_\-]*)\s*(?:\((.*)\))?\s*\Z", re.S)


def parse_expression(text: str, flag: str = "--motion-planner") -> tuple[str, dict[str, str]]:
    """`name(key=value, ...)` -> (name in lower case, {key: value as written})."""
    m = _EXPRESSION.match(text)
    if m is None:
        raise UsageError(f"{flag} {text!r}: expected NAME or NAME(key=value, ...)")
    arguments: dict[str, str] = {}
    for item in filter(None, (a.strip() for a in (m.group(2) or "").split(","))):
        key, equals, value = item.partition("=")
        key, value = key.strip(), value.strip()
        if not equals or not key.isidentifier() or not value:
            raise UsageError(f"{flag} {text!r}: arguments are key=value, not {item!r}")
        if key in arguments:
            raise UsageError(f"{flag} {text!r}: {key!r} given twice")
        arguments[key] = value
    return m.group(1).lower(), arguments


def typed_arguments(declared: dict[str, Parameter], name: str, arguments: dict[str, str],
                    flag: str = "--motion-planner") -> dict:
    """The arguments parsed by their declarations; a UsageError for an unknown key or a bad value."""
    unknown = sorted(set(arguments) - set(declared))
    if unknown:
        takes = ", ".join(p.describe() for p in declared.values()) or "nothing"
        raise UsageError(f"{flag}: {name!r} takes no {', '.join(repr(k) for k in unknown)}; it takes {takes}")
    return {k: declared[k].parse(v, f"{flag} {name}") for k, v in arguments.items()}
