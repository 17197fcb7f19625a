"""PDDLStream planning: streams that sample continuous values, on top of tamp's symbolic planners.

    from tampcli import streams
    solution = streams.solve("examples/continuous-blocks/domain.pddl",
                             "examples/continuous-blocks/problem.pddl", algorithm="focused", seed=0)
    solution.plan            # a Plan; each PlanStep.values holds the continuous values it binds
    solution.statistics      # samples, skeletons, planner calls, times
    solution.report()        # why not, when there is no plan
    report = streams.validate(solution.plan, "examples/continuous-blocks/domain.pddl",
                              "examples/continuous-blocks/problem.pddl")

The stream protocol is in protocol.py, the file conventions in bindings.py, the algorithms in
incremental.py, focused.py and binding.py (binding and adaptive); docs/streams.md has it all.
"""
from __future__ import annotations

import os
from types import ModuleType

from .algorithms import ALGORITHMS, DEFAULT_ALGORITHM


def __getattr__(name):  # the heavier parts load on first use, so `tamp plan --help` stays fast
    if name == "StreamProblem":
        from .stream_code import StreamProblem
        return StreamProblem
    if name == "StreamSolution":
        from .result import StreamSolution
        return StreamSolution
    raise AttributeError(name)

__all__ = ["ALGORITHMS", "DEFAULT_ALGORITHM", "StreamProblem", "StreamSolution", "load_task", "solve", "solve_task",
           "task_geometry", "validate", "validate_run"]

DEFAULT_PLANNER = "lazy-gbfs"
DEFAULT_HEURISTICS = ("hff",)
# A robot task's with many objects (its stream module has GEOMETRY, its scene MANY_OBJECTS movable
# objects or more): with preferred operators and unit costs the plans of many objects stop
# wandering; with two objects (the examples) lazy greedy h_FF loses fewer seeds
# (docs/performance.md, "Robot TAMP at scale").
ROBOT_PLANNER = "seq-sat-ff"
MANY_OBJECTS = 3


def task_geometry(task):
    """The stream module's GEOMETRY (tampcli.geometry.streams.GeometricStreams): a robot task's;
    None for any other task (a stream module without it, a classical task)."""
    return getattr(getattr(getattr(task, "code", None), "module", None), "GEOMETRY", None)


def default_planner(task) -> str:
    """The inner planner when none is named: ROBOT_PLANNER for a robot task with MANY_OBJECTS
    movable objects or more, else DEFAULT_PLANNER."""
    movable = getattr(getattr(task_geometry(task), "scene", None), "movable", ())
    return ROBOT_PLANNER if len(movable) >= MANY_OBJECTS else DEFAULT_PLANNER


def load_task(domain: str | os.PathLike, problem: str | os.PathLike | None = None,
              stream_file: str | os.PathLike | None = None,
              streams: str | ModuleType | None = None, strict: bool = False):
    """Parse, check and bind a PDDLStream problem (files found by the convention unless given)."""
    from .stream_code import find_files
    from .loading import load

    module = streams if isinstance(streams, ModuleType) else None
    code = streams if isinstance(streams, str) else None
    if module is not None:
        code = getattr(module, "__file__", None) or module.__name__
    files = find_files(domain, problem, code, stream_file)
    return load(files, module, strict)


def solve(domain: str | os.PathLike, problem: str | os.PathLike | None = None,
          stream_file: str | os.PathLike | None = None,
          streams: str | ModuleType | None = None, *, algorithm: str = DEFAULT_ALGORITHM,
          planner: str | None = None, heuristics: tuple[str, ...] | None = None, seed: int = 0,
          time_limit: float | None = None, max_samples: int | None = None, tau: float = 1.0,
          initial_limit: int | None = None, strict: bool = False) -> StreamSolution:
    """Plan for a PDDLStream problem; the solution holds the plan, statistics and, without a plan, why.

    `streams` is the stream code: a module, a .py path or a dotted module name (default: the
    `streams.py` next to the domain); `stream_file` the stream declarations (default:
    `stream.pddl` there); `problem` may be None when the module has a `problem()` function."""
    task = load_task(domain, problem, stream_file, streams, strict)
    return solve_task(task, algorithm=algorithm, planner=planner, heuristics=heuristics, seed=seed,
                      time_limit=time_limit, max_samples=max_samples, tau=tau, initial_limit=initial_limit)


def solve_task(task, *, algorithm: str = DEFAULT_ALGORITHM, planner: str | None = None,
               heuristics: tuple[str, ...] | None = None, seed: int = 0, time_limit: float | None = None,
               max_samples: int | None = None, tau: float = 1.0, initial_limit: int | None = None,
               search_options: dict | None = None, memory_limit: int | None = None,
               sampler_source=None, anytime: bool = False, on_plan=None) -> StreamSolution:
    """Plan for a loaded StreamTask (see `load_task`); `time_limit` (seconds) and `memory_limit`
    (bytes) hold for the whole run, which applies them itself (do not nest it in another
    `tampcli.search.limits`: one alarm would cancel the other). `planner` None: `default_planner`
    (lazy-gbfs when `heuristics` are named). `sampler_source`: see Evaluations.sampler_source.
    `anytime`: after the first plan, search on for cheaper ones until a limit or until there is
    none (anytime.py); `on_plan(plan, improvement)` hears of each."""
    from ..search.registry import registry
    from ..search.limits import OutOfTime, limits
    from .algorithms import algorithm as find_algorithm
    from .engine import Run, StreamOptions
    from .result import INTERRUPTED, OUT_OF_MEMORY, OUT_OF_TIME
    from .symbolic import PlannerConfig

    chosen = find_algorithm(algorithm)
    planner = planner or (DEFAULT_PLANNER if heuristics else default_planner(task))   # -H names lazy-gbfs' heuristics
    entry = registry().get(planner, ("search", "configuration"))
    if heuristics is None:
        heuristics = DEFAULT_HEURISTICS if planner == DEFAULT_PLANNER else ()
    if entry.kind == "configuration":
        heuristics = ()
    registry().resolve(planner, tuple(heuristics))       # unknown names fail before any sampling
    config = PlannerConfig(planner, tuple(heuristics), tuple(sorted((search_options or {}).items())))
    options = StreamOptions(algorithm, config, seed, time_limit, max_samples, tau, initial_limit, sampler_source)
    run = Run(task, options)
    try:
        with limits(time_limit, memory_limit):
            if anytime:
                from .anytime import anytime as improve

                return improve(run, chosen.load(), on_plan)
            return chosen.load()(run)
    except OutOfTime:
        return run.failure(OUT_OF_TIME)
    except MemoryError:
        return run.failure(OUT_OF_MEMORY)
    except KeyboardInterrupt:
        return run.failure(INTERRUPTED)


def validate(plan, domain: str | os.PathLike, problem: str | os.PathLike | None = None,
             stream_file: str | os.PathLike | None = None,
             streams: str | ModuleType | None = None, **options):
    """Check a stream plan: the symbolic plan, and every certified fact it relies on, by calling
    the test streams again (see validation.py); returns a StreamValidation."""
    from .validation import validate_plan

    task = load_task(domain, problem, stream_file, streams)
    return validate_plan(task, plan, **options)


def validate_run(run, streams: str | ModuleType | None = None, trust_run_code: bool = False):
    """Validate a stream run file (a `tampcli.record.Run`) from its own attachments.

    The stream code is `streams` if given (a path, a module name or a module); with
    `trust_run_code`, the code the run attaches (or the module it names); otherwise none, and
    the tests that need it are reported as skipped (streams/validation.py)."""
    from .validation import validate_run_file

    return validate_run_file(run, streams, trust_run_code)
