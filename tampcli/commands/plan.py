"""`tamp plan DOMAIN PROBLEM`: parse, ground, search; print the plan and statistics.

The command builds one Plan object and hands it to every output: stdout, --plan-file (IPC format)
and -o, the MCAP run file (see `_write_outputs`). HDDL files go to the HTN planners (tampcli.htn),
and a domain with a stream file (or a stream option) to the PDDLStream algorithms (tampcli.streams). Exit codes follow
tampcli/exitcodes.py: 0 with a plan (also when a limit or Ctrl-C stopped an anytime search after
it found one), 11 proved unsolvable, 12 incomplete search gave up, 22/23 memory/time limit,
34 the planner does not support a feature of the task.
"""
from __future__ import annotations

import sys
import time

from .. import exitcodes, startup
from ..console import echo
from ..streams.options import STREAM_OPTIONS
from .options import Argument, InputFile, Integer, Option, OutputFile, Real, click_command

# tampcli/startup.py: this command turns the collector on once it has parsed and grounded (or
# before it hands over to the HTN or stream planners)
LOADS_WITHOUT_COLLECTOR = True

DEFAULT_PLANNER = "lama-first"
STATUS_DELAY = 1.0          # seconds of search before the live status line appears

MESSAGES = {
    "unsolvable": "no plan: the task is proved unsolvable",
    "incomplete": "no plan: the search gave up without a proof (the planner is incomplete)",
    "out of time": "no plan: time limit reached",
    "out of memory": "no plan: memory limit reached",
    "interrupted": "no plan: interrupted",
}


# the command line: data for click and for the plain reader (tampcli/commands/options.py)
PARAMETERS = (
    Argument("domain", InputFile()),
    Argument("problem", InputFile()),
    Option("-p", "--planner", default=DEFAULT_PLANNER, show_default=True, metavar="NAME",
           help="A search (astar, gbfs, ...) or a named configuration (lama, lama-first, seq-opt-lmcut, ...); "
                "`tamp planners` lists them. Or an expression with heuristics and options: 'astar(lmcut())', "
                "'lazy-gbfs(hff, lmcount, preferred=true)'."),
    Option("-H", "--heuristic", dest="heuristics", multiple=True, metavar="NAME",
           help="Heuristic of the search; repeat to alternate several (greedy and lazy searches)."),
    Option("--lazy", flag=True, default=False, help="Lazy evaluation for gbfs and wastar."),
    Option("-w", "--weight", type=Real(min=0), metavar="W",
           help="Weight of h in wastar / lazy-wastar (default 5) or astar (default 1)."),
    Option("--preferred/--no-preferred",
           help="Use the heuristics' preferred operators (configurations choose for themselves)."),
    Option("--time-limit", type=Real(min=0, min_open=True), metavar="SECONDS",
           help="Wall-clock limit for the whole command (parse, ground and search)."),
    Option("--memory-limit", metavar="SIZE", help="Address-space limit, e.g. 4G or 500M (MiB without a unit)."),
    Option("--seed", type=Integer(), help="Shuffle successors with this seed (tie-breaking)."),
    Option("-q", "--quiet", flag=True, default=False, help="Print only the plan: no statistics, no status line."),
    Option("--plan-file", type=OutputFile(), metavar="PATH",
           help="Also write the plan in IPC / Fast Downward format; kept up to date with every better "
                "plan while an anytime search (lama) runs."),
    Option("-o", "--output", dest="run_file", type=OutputFile(), metavar="RUN.mcap",
           help="Also write a run file (MCAP: the plan, the input files, settings, statistics) for "
                "`tamp validate` and `tamp replay`; default: none."),
    Option("--trace", flag=True, default=False, help="With -o, also record the state after every step."),
    Option("--strict", flag=True, default=False, help="Treat the checker's warnings as errors."),
    Option("--keep-irrelevant", flag=True, default=False,
           help="Search the whole grounded task, also the facts and actions that cannot help reach the goal."),
    *STREAM_OPTIONS,
)


def __getattr__(name):
    # the click command, made on first use: a plain `tamp plan` never imports click (options.py)
    if name == "command":
        global command
        command = click_command("plan", run, PARAMETERS)
        return command
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def run(domain, problem, planner, heuristics, lazy, weight, preferred, time_limit, memory_limit, seed,
        quiet, plan_file, run_file, trace, strict, keep_irrelevant, algorithm, streams, stream_file, tau,
        max_samples, explain, motion_planner, motion_time, gui) -> int:
    """Find a plan for PROBLEM of DOMAIN.

    \b
    Examples:
      tamp plan domain.pddl p01.pddl                         # lama-first
      tamp plan domain.pddl p01.pddl -p astar -H lmcut       # optimal
      tamp plan domain.pddl p01.pddl -p gbfs -H hff --lazy --preferred
      tamp plan domain.pddl p01.pddl -p 'wastar(hff, w=3)'   # or FD style: 'eager_wastar([ff()], w=3)'
      tamp plan domain.pddl p01.pddl -p lama --time-limit 60 --plan-file sas_plan
      tamp plan examples/kitchen/domain.pddl examples/kitchen/problem.pddl -o run.mcap
      tamp plan examples/kitchen/domain.pddl examples/kitchen/problem.pddl --motion-planner prm
    """
    from ..lang.errors import UsageError
    from ..search.limits import OutOfTime, limits, parse_memory

    try:
        memory_bytes = parse_memory(memory_limit) if memory_limit is not None else None
    except ValueError as exc:
        raise UsageError(f"--memory-limit: {exc}") from None

    extra_options: dict = {}        # search options only an expression can set (cost_type, boost, ...)
    if "(" in planner:              # an expression: astar(lmcut())
        planner, heuristics, lazy, weight, preferred, extra_options = _from_expression(
            planner, heuristics, lazy, weight, preferred)

    from ..lang.detect import is_hddl

    if is_hddl(domain) or is_hddl(problem):
        from ..htn.commands import plan_command

        startup.loaded()
        ignored = [flag for flag, given in (("--heuristic", heuristics), ("--lazy", lazy), ("--weight", weight),
                                            ("--preferred", preferred is not None), ("--seed", seed is not None),
                                            ("--keep-irrelevant", keep_irrelevant),
                                            *((f"{k}=", True) for k in extra_options))
                   if given]
        if ignored:
            raise UsageError(f"{', '.join(ignored)}: only for classical and stream planning; the HTN planners "
                             f"(`tamp planners`) take none of these")
        try:
            with limits(None, memory_bytes):
                return plan_command(domain, problem, "auto" if planner == DEFAULT_PLANNER else planner, time_limit,
                                    plan_file, quiet, echo, run_file=run_file, trace=trace, strict=strict)
        except MemoryError:
            echo("no plan: memory limit reached", err=True)
            return exitcodes.OUT_OF_MEMORY
    from ..streams.options import wants_streams

    if wants_streams(domain, algorithm, streams, stream_file):
        from ..streams.cli import plan_with_streams

        startup.loaded()
        return plan_with_streams(
            domain, problem, algorithm=algorithm, streams=streams, stream_file=stream_file,
            planner=None if planner == DEFAULT_PLANNER else planner, heuristics=heuristics, seed=seed,
            time_limit=time_limit, memory_limit=memory_bytes, max_samples=max_samples, tau=tau, explain=explain,
            quiet=quiet, plan_file=plan_file, run_file=run_file, strict=strict,
            search_options=dict(lazy=lazy or None, weight=weight, preferred=preferred, **extra_options),
            geometry=dict(motion_planner=motion_planner, motion_time=motion_time, gui=gui))
    robot_flags = [f for f, v in (("--motion-planner", motion_planner), ("--motion-time", motion_time),
                                  ("--gui", gui)) if v]
    if robot_flags:
        raise UsageError(f"{', '.join(robot_flags)}: only for robot problems (streams with a scene); "
                         f"{domain} is a classical problem")
    from ..search.registry import registry

    reg = registry()
    for message in reg.plugin_errors:
        echo(f"warning: {message}", err=True)
    reg.resolve(planner, tuple(heuristics))          # unknown names and contradictions fail before parsing
    reg.refuse_overrides(planner, dict(extra_options, lazy=lazy or None, weight=weight, preferred=preferred))

    timings: dict[str, float] = {}
    try:
        with limits(time_limit, memory_bytes):
            domain_model, problem_model, task, left_out = _load(domain, problem, strict, timings, quiet,
                                                                keep_irrelevant)
            inputs = _read_inputs(domain, problem) if run_file is not None else None
            options = dict(lazy=lazy or None, weight=weight, preferred=preferred, seed=seed, **extra_options)
            result = _search(task, planner, heuristics, quiet,
                             dict(options, on_plan=_plan_file_keeper(task, plan_file)))
    except OutOfTime:
        echo("no plan: time limit reached before the search started", err=True)
        return exitcodes.OUT_OF_TIME
    except MemoryError:
        echo("no plan: memory limit reached before the search started", err=True)
        return exitcodes.OUT_OF_MEMORY

    described = _describe(reg, planner, heuristics, options)
    plan = build_plan(task, result, described, timings)
    if plan is not None:
        _write_outputs(plan, plan_file)
        if run_file is not None:
            settings = {"planner": {"name": planner, "heuristics": list(heuristics), "lazy": lazy, "weight": weight,
                                    "preferred": preferred, **extra_options},
                        "limits": {"time": time_limit, "memory": memory_limit}, "timings": timings, "seed": seed,
                        "keep_irrelevant": keep_irrelevant}
            states = None
            if trace:
                from ..replay import trace as trace_states

                states = trace_states(domain_model, problem_model, plan)
            _write_run(run_file, plan, inputs, settings, states)
    if not quiet:
        _print_statistics(task, result, plan, timings, left_out, described)
    if plan is None:
        echo(MESSAGES.get(result.status.value, f"no plan: {result.status.value}"), err=True)
    elif result.status.value in ("out of time", "interrupted", "out of memory"):
        echo(f"search stopped ({result.status.value}); the plan above is the best found", err=True)
    return result.exit_code


def _from_expression(expression, heuristics, lazy, weight, preferred):
    """-p 'astar(lmcut())' -> the planner, heuristics, the flags' values and the other options."""
    from ..lang.errors import UsageError
    from ..search.spec import parse_planner

    spec = parse_planner(expression)
    if heuristics:
        raise UsageError(f"--heuristic: {expression!r} names its heuristics already")
    options = dict(spec.options)
    for key, flag in (("lazy", lazy or None), ("weight", weight), ("preferred", preferred)):
        if key in options and flag is not None and flag != options[key]:
            raise UsageError(f"--{key} contradicts {key}= in --planner")
    return (spec.planner, spec.heuristics, options.pop("lazy", lazy), options.pop("weight", weight),
            options.pop("preferred", preferred), options)


def _load(domain, problem, strict, timings, quiet, keep_irrelevant=False):
    from ..ground import GroundingStats, ground
    from ..lang import load_task

    clock = time.perf_counter
    start = clock()
    domain_model, problem_model, warnings = load_task(domain, problem, strict=strict)
    timings["parse"] = clock() - start
    if not quiet:
        for w in warnings:
            echo(w.render(), err=True)
    start = clock()
    stats = GroundingStats()
    task = ground(domain_model, problem_model, stats, keep_irrelevant=keep_irrelevant)
    timings["ground"] = clock() - start
    startup.loaded()
    return domain_model, problem_model, task, (stats.irrelevant_facts, stats.irrelevant_actions)


def _search(task, planner, heuristics, quiet, options):
    from ..search import Statistics, solve

    stats = Statistics()
    status = None
    if not quiet and sys.stderr.isatty():
        status = StatusLine(stats, planner)
        status.start()
    try:
        return solve(task, planner, tuple(heuristics), statistics=stats, **options)
    finally:
        if status is not None:
            status.stop()


def _plan_file_keeper(task, plan_file):
    """With --plan-file, the file holds the best plan so far while an anytime search goes on: a
    run killed outright (SIGKILL, a batch system's limit) still leaves its best plan behind."""
    if plan_file is None:
        return None
    from ..atomic import OutputError, write_text_atomically
    from ..plan import Plan

    failed = []

    def keep(cost, action_ids):
        if failed:
            return
        try:
            write_text_atomically(plan_file, Plan(_steps(task, action_ids), unit_cost=not task.uses_costs).to_ipc())
        except OutputError:
            failed.append(True)         # the search goes on; the write at the end reports why

    return keep


def _describe(reg, planner, heuristics, options) -> str:
    """What ran, as an expression `-p` reads back: `lama-first = lazy-gbfs(hff, lmcount, ...)`."""
    from ..search.spec import format_planner

    search, heuristic_entries, fixed = reg.resolve(planner, tuple(heuristics))
    written = {k: v for k, v in options.items() if v is not None and k != "seed"}
    expression = format_planner(search.name, [h.name for h in heuristic_entries], {**written, **fixed})
    return expression if search.name == planner else f"{planner} = {expression}"


def _steps(task, action_ids) -> tuple:
    from ..plan import PlanStep

    actions = task.actions
    return tuple(PlanStep(actions[a].name, actions[a].args, actions[a].cost) for a in action_ids)


def build_plan(task, result, planner: str, timings: dict):
    """The one Plan object every output is written from (None without a plan)."""
    from ..plan import Plan

    if result.plan is None:
        return None
    stats = result.statistics
    return Plan(
        steps=_steps(task, result.plan),
        unit_cost=not task.uses_costs,
        planner=planner,
        statistics={**timings, "search": stats.search_time, **stats.as_dict(), "status": result.status.value,
                    "optimal": result.optimal},
    )


def _write_outputs(plan, plan_file) -> None:
    """Every view of the plan. The MCAP issue adds its run file here (`-o run.mcap`), from the same Plan."""
    width = len(str(len(plan)))
    label_width = max((len(s.label) for s in plan.steps), default=0)
    for i, step in enumerate(plan.steps, 1):
        echo(f"{i:>{width}}  {step.label:<{label_width}}  {step.cost:g}")
    if plan_file is not None:
        from ..atomic import write_text_atomically

        write_text_atomically(plan_file, plan.to_ipc())


def _read_inputs(domain, problem):
    from ..record import read_inputs

    return read_inputs({"domain": domain, "problem": problem})


def _write_run(run_file, plan, inputs, settings, states) -> None:
    from ..record import write_run

    write_run(run_file, plan, inputs, settings, states)


def _print_statistics(task, result, plan, timings, left_out=(0, 0), planner=None) -> None:
    """`left_out`: how many facts and actions the grounding took out as irrelevant to the goal."""
    from ..console import print_rows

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
    print_rows(rows)


def _number(value) -> str:
    return "dead end" if value == float("inf") else f"{value:g}"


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

        s = self.stats
        best = "-" if s.best_h is None else _number(s.best_h)
        layer = "" if s.f is None else f"f {_number(s.f)}, "
        return Text(f"{self.planner}: {s.expanded:,} expanded, {s.evaluated:,} evaluated, {layer}best h {best}, "
                    f"g {s.g}, {time.monotonic() - self.started:.1f} s", style="dim")

    def stop(self) -> None:
        with self._lock:
            self._stopped = True
            self._timer.cancel()
            if self._live is not None:
                self._live.stop()
                self._live = None
