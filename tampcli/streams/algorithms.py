"""The stream algorithms by name, each with a one-line description (for `--algorithm` and `tamp planners`)."""
from __future__ import annotations

import importlib
from dataclasses import dataclass

from ..lang.errors import UsageError


@dataclass(frozen=True)
class Algorithm:
    """A PDDLStream algorithm as `tamp planners` lists it and `--algorithm` picks it."""
    name: str
    description: str
    target: str                 # "module:function", the function taking a Run

    def load(self):
        module, _, attribute = self.target.partition(":")
        return getattr(importlib.import_module(module), attribute)


ALGORITHMS = {a.name: a for a in (
    Algorithm("incremental", "sample every stream instance up to a complexity level, plan, raise the level; "
                             "complete but slow", "tampcli.streams.incremental:incremental"),
    Algorithm("focused", "plan with placeholders for values not made yet, sample exactly the stream plan the "
                         "skeleton needs; on failure block what was called and plan again",
              "tampcli.streams.focused:focused"),
    Algorithm("binding", "focused, with a queue of skeletons whose bindings share samples",
              "tampcli.streams.adaptive:binding"),
    Algorithm("adaptive", "binding, choosing between planning and sampling by time spent and by "
                          "p ~ exp(-failures / tau)", "tampcli.streams.adaptive:adaptive"),
)}

# focused by default: on the robot examples its worst cases are far shorter (benchmarks/bench_robot.py),
# and it depends on no clock, so --seed reproduces a run exactly
DEFAULT_ALGORITHM = "focused"


def algorithm(name: str) -> Algorithm:
    try:
        return ALGORITHMS[name]
    except KeyError:
        raise UsageError(f"unknown stream algorithm {name!r}; choose one of {', '.join(ALGORITHMS)}") from None
