"""Classical heuristic search over grounded tasks (tampcli.ground.task.Task).

Each search is a plugin named in tampcli.search.registry; `solve(task, planner, heuristics, **options)`
runs one by name. Searches work on int bitset states through the successor generator
(successors.py) and know heuristics only through the protocol of tampcli.search.heuristics.
"""
from .context import SearchContext, SearchOptions
from .result import SearchResult, Statistics, Status
from .run import solve

__all__ = ["SearchContext", "SearchOptions", "SearchResult", "Statistics", "Status", "solve"]
