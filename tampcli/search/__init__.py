"""Classical heuristic search over grounded tasks (tampcli.ground.task.Task).

Each search is a plugin named in tampcli.search.registry; `solve(task, planner, heuristics, **options)`
runs one by name. Searches work on int bitset states through the successor generator
(successors.py) and know heuristics only through the protocol of tampcli.search.heuristics.
"""
from __future__ import annotations

import importlib

__all__ = ["SearchContext", "SearchOptions", "SearchResult", "Statistics", "Status", "solve"]

# name -> its module; imported when first asked for: `tamp plan` of an HDDL file needs
# tampcli.search.result and .limits alone, and would pay for the searches' context and driver
_EXPORTS = {"SearchContext": "context", "SearchOptions": "context", "SearchResult": "result",
            "Statistics": "result", "Status": "result", "solve": "run"}


def __getattr__(name):
    if name in _EXPORTS:
        value = globals()[name] = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_EXPORTS])
