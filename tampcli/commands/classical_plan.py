"""Classical planning for `tamp plan`: parse, ground, search (tampcli.search); the result for
the writer (plan_output.py). Exit codes follow tampcli/exitcodes.py: 0 with a plan (also when a
limit or Ctrl-C stopped an anytime search after it found one), 11 proved unsolvable, 12 incomplete
search gave up, 22/23 memory/time limit, 34 the planner does not support a feature of the task.
"""
from __future__ import annotations

import time

from .. import exitcodes
from ..console import echo
from ..plan import grounded_plan
from .plan_output import PlanResult, RunContents

STATUS_DELAY = 1.0          # seconds of search before the live status line (or the first progress line) appears
PROGRESS_MAX_INTERVAL = 60.0    # the progress lines' interval doubles up to this (seconds)

MESSAGES = {
    "unsolvable": "no plan: the task is proved unsolvable",
    "incomplete": "no plan: the search gave up without a proof (the planner is incomplete)",
    "out of time": "no plan: time limit reached",
    "out of memory": "no plan: memory limit reached",
    "interrupted": "no plan: interrupted",
}


def plan_classical(domain, problem, output, *, planner, heuristics, search_options: dict, seed, time_limit,
                   memory_limit, memory_bytes, strict, keep_irrelevant, trace, llm=None,
                   explain=False) -> PlanResult:
    """`search_options`: lazy, weight, preferred and the options only an expression sets (None:
    the planner's own); `memory_limit` as given on the command line, `memory_bytes` as read."""
    from ..search.limits import OutOfTime, limits
    from ..search.registry import registry
    from .saycan_plan import plan_saycan, register_saycan_planner

    reg = registry()
    register_saycan_planner(reg)
    for message in reg.plugin_errors:
        echo(f"warning: {message}", err=True)
    reg.resolve(planner, tuple(heuristics))          # unknown names and contradictions fail before parsing
    reg.refuse_overrides(planner, search_options)

    timings: dict[str, float] = {}
    model_notes: list[tuple[str, bool]] = []     # what a model-driven planner says about its choices
    try:
        with limits(time_limit, memory_bytes):
            domain_model, problem_model, task, left_out = _load(domain, problem, strict, timings, output,
                                                                keep_irrelevant)
            output.keep_inputs({"domain": domain, "problem": problem})

            def keep_best(cost, action_ids):
                output.keep_best(grounded_plan(task, action_ids))

            if planner == "llm":        # a driver above search: the model proposes, tamp checks (tampcli/llm)
                result = _plan_with_model(domain_model, problem_model, task, llm, search_options, seed)
            elif planner == "saycan":
                result, model_notes = plan_saycan(domain_model, problem_model, task, llm, search_options, seed, explain)
            else:
                result = _search(task, planner, heuristics, output.quiet,
                                 dict(search_options, seed=seed, on_plan=keep_best if output.plan_file else None))
    except OutOfTime:
        return PlanResult(None, exitcodes.OUT_OF_TIME,
                          notes=[("no plan: time limit reached before the search started", True)])
    except MemoryError:
        return PlanResult(None, exitcodes.OUT_OF_MEMORY,
                          notes=[("no plan: memory limit reached before the search started", True)])

    described = _describe(reg, planner, heuristics, search_options)
    plan = build_plan(task, result, described, timings)
    if plan is None and planner == "llm" and result.message:
        notes = [(f"no plan: {result.message}", True)]
    elif plan is None:
        notes = [(MESSAGES.get(result.status.value, f"no plan: {result.status.value}"), True)]
    elif result.status.value in ("out of time", "interrupted", "out of memory"):
        notes = [(f"search stopped ({result.status.value}); the plan is the best found", True)]
    else:
        notes = []
    notes = model_notes + notes

    def run() -> RunContents:
        settings = {"planner": {"name": planner, "heuristics": list(heuristics), **search_options,
                                "lazy": bool(search_options.get("lazy"))},
                    "limits": {"time": time_limit, "memory": memory_limit}, "timings": timings, "seed": seed,
                    "keep_irrelevant": keep_irrelevant, **({"llm": llm.metadata()} if llm and llm.exchanges else {})}
        states = None
        if trace and plan is not None:      # a run without a plan (a model's refused answers) has no states
            from ..replay import trace as trace_states

            states = trace_states(domain_model, problem_model, plan)
        return RunContents(settings, states)

    stats = result.statistics.as_dict()
    counters = {"facts": len(task.facts), "actions": len(task.actions), "axioms": len(task.axioms),
                "irrelevant_facts": left_out[0], "irrelevant_actions": left_out[1], "optimal": result.optimal,
                **{k: v for k, v in stats.items() if k != "search_time"}}
    rows = _statistics(task, result, plan, timings, left_out, described) + (llm.rows() if llm else [])
    return PlanResult(plan, result.exit_code, rows, notes, run, status=result.status.value, planner=described,
                      counters=counters, timings={**timings, "search": stats["search_time"]},
                      exchanges=llm.exchanges if llm else ())


def _load(domain, problem, strict, timings, output, keep_irrelevant=False):
    from ..ground import GroundingStats, ground
    from ..lang import load_task

    clock = time.perf_counter
    start = clock()
    domain_model, problem_model, warnings = load_task(domain, problem, strict=strict)
    timings["parse"] = clock() - start
    output.warnings(warnings)
    start = clock()
    stats = GroundingStats()
    task = ground(domain_model, problem_model, stats, keep_irrelevant=keep_irrelevant)
    timings["ground"] = clock() - start
    return domain_model, problem_model, task, (stats.irrelevant_facts, stats.irrelevant_actions)


def _plan_with_model(domain_model, problem_model, task, llm, search_options, seed):
    from ..llm.planner import plan_with_model

    fallback = search_options.get("fallback")
    options = {"seed": seed} if seed is not None else {}
    outcome = plan_with_model(domain_model, problem_model, task, llm.chat(), rounds=llm.rounds,
                              fallback=fallback if isinstance(fallback, str) else None, search_options=options)
    llm.planned = {"proposals": len(outcome.feedback) + outcome.accepted, "plan": outcome.finished_by}
    return outcome.result


def _search(task, planner, heuristics, quiet, options):
    from ..search import Statistics, solve

    from ..console import is_terminal

    stats = Statistics()
    status = None
    if not quiet:           # a live line on a terminal; plain lines for a log file (CI)
        status = (StatusLine if is_terminal(err=True) else ProgressLines)(stats, planner)
        status.start()
    try:
        return solve(task, planner, tuple(heuristics), statistics=stats, **options)
    finally:
        if status is not None:
            status.stop()


def _describe(reg, planner, heuristics, options) -> str:
    """What ran, as an expression `-p` reads back: `lama-first = lazy-gbfs(hff, lmcount, ...)`."""
    from ..search.spec import format_planner

    search, heuristic_entries, fixed = reg.resolve(planner, tuple(heuristics))
    written = {k: v for k, v in options.items() if v is not None and k != "seed"}
    expression = format_planner(search.name, [h.name for h in heuristic_entries], {**written, **fixed})
    return expression if search.name == planner else f"{planner} = {expression}"


def build_plan(task, result, planner: str, timings: dict):
    """The one Plan object every output is written from (None without a plan)."""
    if result.plan is None:
        return None
    stats = result.statistics
    return grounded_plan(task, result.plan, planner=planner,
                         statistics={**timings, "search": stats.search_time, **stats.as_dict(),
                                     "status": result.status.value, "optimal": result.optimal})


def _statistics(task, result, plan, timings, left_out=(0, 0), planner=None) -> list[tuple[str, str]]:
    """The statistics rows; `left_out`: how many facts and actions the grounding took out as irrelevant to the goal."""
    stats = result.statistics
    search = stats.search_time
    rows = [("planner", planner)] if planner else []
    rows += [
        ("status", result.status.value + (", optimal" if plan is not None and result.optimal else "")),
        ("parse time", f"{timings.get('parse', 0):.3f} s"),
        ("ground time", f"{timings.get('ground', 0):.3f} s"),
        ("search time", f"{search:.3f} s"),
        ("facts / actions / axioms", f"{len(task.facts)} / {len(task.actions)} / {len(task.axioms)}"),
    ]
    facts, actions = left_out
    if facts or actions:
        rows.append(("left out as irrelevant", f"{facts} facts, {actions} actions"))
    rows += [
        ("expanded", f"{stats.expanded:,}"),
        ("generated", f"{stats.generated:,}"),
        ("evaluated", f"{stats.evaluated:,}"),
    ]
    if stats.dead_ends:
        rows.append(("dead ends", f"{stats.dead_ends:,}"))
    if stats.reopened:
        rows.append(("reopened", f"{stats.reopened:,}"))
    if stats.plans_found > 1:
        rows.append(("plans found", f"{stats.plans_found}"))
    if stats.initial_h is not None:
        rows.append(("initial h", _number(stats.initial_h)))
    if search > 0 and stats.expanded:
        rows.append(("expansions / s", f"{stats.expanded / search:,.0f}"))
    if plan is not None:
        rows.append(("plan length", str(len(plan))))
        rows.append(("plan cost", f"{plan.cost:g}" + ("" if task.uses_costs else " (unit cost)")))
    return rows


def _number(value) -> str:
    return "dead end" if value == float("inf") else f"{value:g}"


def progress_text(s, planner: str, elapsed: float) -> str:
    """How far a search is: `s` is its Statistics."""
    best = "-" if s.best_h is None else _number(s.best_h)
    layer = "" if s.f is None else f"f {_number(s.f)}, "
    return (f"{planner}: {s.expanded:,} expanded, {s.evaluated:,} evaluated, {layer}best h {best}, "
            f"g {s.g}, {elapsed:.1f} s")


class StatusLine:
    """A transient rich line on stderr: expansions, best h, g, elapsed; appears after STATUS_DELAY s.

    It runs in a background thread and only reads the Statistics counters the search updates."""

    def __init__(self, stats, planner: str, delay: float = STATUS_DELAY):
        self.stats = stats
        self.planner = planner
        self.delay = delay
        import threading  # only on a terminal: a plain run has no other use for it

        self.started = time.monotonic()
        self._lock = threading.Lock()
        self._stopped = False
        self._live = None
        self._timer = threading.Timer(delay, self._show)
        self._timer.daemon = True

    def start(self) -> None:
        self._timer.start()

    def _show(self) -> None:
        from rich.console import Console
        from rich.live import Live

        with self._lock:
            if self._stopped:
                return
            self._live = Live(get_renderable=self.render, console=Console(stderr=True), refresh_per_second=4,
                              transient=True)
            self._live.start()

    def render(self):
        from rich.text import Text

        return Text(progress_text(self.stats, self.planner, time.monotonic() - self.started), style="dim")

    def stop(self) -> None:
        with self._lock:
            self._stopped = True
            self._timer.cancel()
            if self._live is not None:
                self._live.stop()
                self._live = None


class ProgressLines:
    """Plain progress lines on a stderr that is not a terminal (a CI log): the first after
    STATUS_DELAY s, then at doubling intervals up to PROGRESS_MAX_INTERVAL, so a short run prints
    none and a long one a few. A background thread that only reads the counters."""

    def __init__(self, stats, planner: str, delay: float | None = None):
        import threading

        self.stats = stats
        self.planner = planner
        self.delay = STATUS_DELAY if delay is None else delay
        self.started = time.monotonic()
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _run(self) -> None:
        interval = self.delay
        while not self._stopped.wait(interval):
            echo("progress: " + progress_text(self.stats, self.planner, time.monotonic() - self.started), err=True)
            interval = min(2 * interval, PROGRESS_MAX_INTERVAL)

    def stop(self) -> None:
        self._stopped.set()
        self._thread.join()
