"""The HTN planners by name, and the one entry point: files -> Plan + decomposition.

    outcome = plan("domain.hddl", "problem.hddl", planner="auto", time_limit=60)
    outcome.plan              # tampcli.plan.Plan: the primitive steps (None without a plan)
    outcome.decomposition     # tampcli.htn.decomposition.Decomposition: the tree
    outcome.exit_code         # as tampcli/exitcodes.py says

"auto" is a portfolio:
1. htn-lifted and htn-lifted-reverse, on the parsed files, each for a tenth of the time left and
   at most what LIFTED_PORTFOLIO says (0.5 and 1 s): where depth first finds a plan at all it
   mostly does so at once (in one method order or the other), and the grounding is saved (the
   whole cost on Monroe or Minecraft). htn-lifted that has not backtracked yet when its slice ends
   goes on, to at most a third of the time left (DIVE_SHARE): every first choice has led on, as
   on Towers' recursion, where no other order or planner searches a different path; the first backtrack ends it at once.
2. Where the goal needs action landmarks (a plan recognition's observations),
   htn-lifted-landmarks-reverse for a quarter of the time left and at most 8 s: best first on the
   landmarks left, the observations made in turn. Where the initial state needs more landmarks
   than it lacks goal atoms (an ordered chain of them, each made once: Monroe's observations;
   LandmarkChain.leads), the count falls as the plan is made, and best first also runs first,
   for a tenth of the time left and at most 1 s (OBSERVED_PORTFOLIO): there it mostly finds the
   plan in well under that, while depth first mostly finds none in its 1.5 s. It is no more than
   a second because the test is on the count only: Assembly's two landmarks pass it, and there
   the first is the plan's first action and the other its last, the count stays flat in between,
   and depth first finds the plan. Otherwise (a few landmark schemas that each goal atom needs
   an instance of, as Rover's: the count stays flat while they are made) best first comes only
   after 1., which, where it finds a plan, finds it far sooner. Either order runs the same
   searches, so the order costs no plan; a landmark search that needs more than its first turn
   does that turn's work again.
3. Grounding for at most 2 s (a tenth of the time left), then htn-dfs on the grounded task for as
   long, then htn-gbfs for as long (GROUND_PROBE): where grounding is cheap and the lifted search
   lacks the grounded one's pruning, as on Woodworking, that is the plan, and where depth first
   is lost in dead ends that a heuristic sees on a small grounded task, as on Multiarm Blocksworld,
   best first finds it there instead of after the deepening and the grounded portfolio's htn-dfs.
4. htn-lifted-deepening-reverse for 35 % of the time left and at most 8 s: where depth first
   goes deep into the wrong decompositions (every top-level task with every argument), the
   shallow ones come first. A quarter of the time was short for Woodworking's largest problems,
   and the grounded planners after it solve few (docs/performance.md, session 20).
5. Where none found a plan (a long depth-first search, or a partially ordered method), the
   grounded task (grounded again if the probe ran out). When every usable method is totally
   ordered: htn-dfs for a quarter of the time, htn-gbfs for a third of what is left,
   htn-gbfs-tdg for half of the rest and htn-dfs-random for the rest. Where depth first has
   gone this far without a plan, it may be lost in dead ends that a heuristic sees (Multiarm
   Blocksworld, Transport pfile33: docs/performance.md, session 22); depth first in another
   order is the last hedge, as its tails are heavy. Otherwise htn-dfs-linear for an eighth of the
   time (it cuts the sequences that cannot add a fact the goal needs, and then mostly finds a plan
   in a fraction of a second or not at all: Monroe's plan-recognition problems, Woodworking,
   Barman), htn-gbfs-tdg for half of what is left (where the relaxed composition is large, as on
   Monroe, one h_FF costs milliseconds) and htn-gbfs for the rest.

Without a time limit, the slices are shares of what is left of HORIZON_S (htn-dfs gets 15 s,
htn-dfs-linear 7.5 s), and the last planner runs until it ends.
"""
from __future__ import annotations

import importlib
import time
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

from ..lang.errors import UnsupportedError, UsageError
from ..plan import Plan, PlanStep
from ..search.limits import OutOfTime, limits
from ..search.result import Status
from .decomposition import Decomposition, from_trace
if TYPE_CHECKING:   # annotations only: pathlib, and the grounded task on a lifted plan's path
    from pathlib import Path

    from .task import HtnTask


@dataclass(frozen=True)
class HtnPlannerInfo:
    """A registered HTN planner: its name, where its code is, and what it handles."""
    name: str
    description: str
    target: str                               # "module:function" taking (htn, time_limit, **options)
    partial_order: bool                       # handles networks whose subtasks are not totally ordered
    complete: bool = False                    # finds a plan whenever one exists
    options: dict[str, Any] = field(default_factory=dict)   # fixed options of this configuration
    features: tuple[str, ...] = ("method preconditions", "negative preconditions", "forall", "constants",
                                 "goal", "conditional effects")
    lifted: bool = False                      # plans on the parsed files: `target` takes (LiftedProblem, time_limit)


PLANNERS: tuple[HtnPlannerInfo, ...] = (
    HtnPlannerInfo("htn-dfs", "total-order forward decomposition, depth first with backtracking and loop "
                   "detection (SHOP-style); methods in domain order", "tampcli.htn.dfs:solve", False),
    HtnPlannerInfo("htn-dfs-short", "htn-dfs trying the methods with the fewest subtasks first",
                   "tampcli.htn.dfs:solve", False, options={"method_order": "fewest-subtasks"}),
    HtnPlannerInfo("htn-dfs-reverse", "htn-dfs trying the methods (and bindings) in reverse order",
                   "tampcli.htn.dfs:solve", False, options={"method_order": "reverse"}),
    HtnPlannerInfo("htn-dfs-random", "htn-dfs trying the methods in a random order (--seed)",
                   "tampcli.htn.dfs:solve", False, options={"method_order": "random"}),
    HtnPlannerInfo("htn-dfs-linear", "htn-dfs on partial-order domains, each method's subtasks in one order its "
                   "ordering allows: fast, finds no plan that needs interleaving", "tampcli.htn.dfs:solve", True,
                   options={"linearize": True}),
    HtnPlannerInfo("htn-lifted", "htn-dfs without grounding: binds each method's and action's parameters by "
                   "matching its precondition in the current state (no recursive derived predicates)",
                   "tampcli.htn.lifted:search", False, lifted=True),
    HtnPlannerInfo("htn-lifted-reverse", "htn-lifted trying the methods in reverse order", "tampcli.htn.lifted:search",
                   False, options={"method_order": "reverse"}, lifted=True),
    HtnPlannerInfo("htn-lifted-deepening", "htn-lifted bounded by the decomposition's depth, the bound raised "
                   "1, 2, ... (the shallowest decompositions first; the goal must be reachable within the bound)",
                   "tampcli.htn.lifted:search", False, options={"deepening": True}, lifted=True),
    HtnPlannerInfo("htn-lifted-deepening-reverse", "htn-lifted-deepening trying the methods in reverse order",
                   "tampcli.htn.lifted:search", False, options={"deepening": True, "method_order": "reverse"},
                   lifted=True),
    HtnPlannerInfo("htn-lifted-landmarks", "htn-lifted best first: the fewest action landmarks left (a plan "
                   "recognition's observations still to make), then the fewest actions; depth first once the goal "
                   "holds", "tampcli.htn.lifted:search", False, options={"landmarks": True}, lifted=True),
    HtnPlannerInfo("htn-lifted-landmarks-reverse", "htn-lifted-landmarks trying the methods in reverse order",
                   "tampcli.htn.lifted:search", False, options={"landmarks": True, "method_order": "reverse"},
                   lifted=True),
    HtnPlannerInfo("htn-gbfs", "partial-order progression search (interleaves subtasks of different methods), "
                   "greedy best-first on the relaxed-composition h_FF heuristic; running out of networks proves "
                   "that no plan exists (exit 11)", "tampcli.htn.progression:solve",
                   True),
    HtnPlannerInfo("htn-gbfs-tdg", "htn-gbfs on the TDG estimate alone: blind to the state, O(1) a network, for "
                   "tasks whose relaxed composition is dear to evaluate", "tampcli.htn.progression:solve", True,
                   options={"heuristic": "tdg"}),
    HtnPlannerInfo("htn-wastar", "htn-gbfs as weighted A* (g + 2h): shorter plans, slower",
                   "tampcli.htn.progression:solve", True, options={"weight": 2.0}),
)
AUTO = "auto"
LIFTED = "htn-lifted"
# what "auto" tries before grounding, in turn: (planner, at most seconds, share of the time left)
# (without a time limit, the seconds)
LIFTED_PORTFOLIO = ((LIFTED, 0.5, 0.1), ("htn-lifted-reverse", 1.0, 0.1), ("htn-lifted-landmarks-reverse", 8.0, 0.25),
                    ("htn-lifted-deepening-reverse", 8.0, 0.35))
# htn-lifted while it has not backtracked: at most this share of the time left (of HORIZON_S without a limit)
DIVE_SHARE = 1 / 3
# in its place where the initial state needs more action landmarks than it lacks goal atoms
# (LandmarkChain.leads): best first for at most 1 s first, then depth first, then best first
# again for the rest of its slice (a search that needs more loses that second, one that depth
# first solves loses at most it)
OBSERVED_PORTFOLIO = (("htn-lifted-landmarks-reverse", 1.0, 0.1), *LIFTED_PORTFOLIO)
# before a lifted portfolio's slice GROUND_PROBE_AT (counted from the end): grounding for at most
# GROUND_PROBE (seconds, share of the time left), then htn-dfs and htn-gbfs for as long each
# (where grounding is cheap, as on Woodworking and Multiarm Blocksworld)
GROUND_PROBE_AT, GROUND_PROBE = -1, (2.0, 0.1)
HORIZON_S = 60.0            # without a time limit, what the slices of "auto" are shares of
# past the deadline before an alarm ends what has no clock (grounding, a heuristic's setup): a
# search that stops itself at the deadline frees its tables before it returns its counts, and
# that takes a while on a large one; the command's own alarm (commands/htn_plan.py) is as late
STOP_GRACE_S = 1.0
PORTFOLIOS = {              # (planner, share of the time left when it starts; None: all of it)
    True: (("htn-dfs", 1 / 4), ("htn-gbfs", 1 / 3), ("htn-gbfs-tdg", 1 / 2), ("htn-dfs-random", None)),
    False: (("htn-dfs-linear", 1 / 8), ("htn-gbfs-tdg", 1 / 2), ("htn-gbfs", None)),
}


def lifted_portfolio(lifted) -> tuple:
    """OBSERVED_PORTFOLIO where the initial state needs more action landmarks than it lacks goal
    atoms (landmark_chain.py), else LIFTED_PORTFOLIO; `lifted` is a lifted.LiftedProblem."""
    if lifted.reach.goal and lifted.chain.leads(lifted.schemas.initial_state()):
        return OBSERVED_PORTFOLIO
    return LIFTED_PORTFOLIO


def planner_info(name: str) -> HtnPlannerInfo:
    for p in PLANNERS:
        if p.name == name:
            return p
    raise UsageError(f"unknown HTN planner '{name}' (one of {AUTO}, {', '.join(p.name for p in PLANNERS)})")


def takes_seed(name: str) -> bool:
    """Whether the planner orders anything by a seed: htn-dfs-random, and auto, whose last grounded
    planner on a totally ordered domain it is."""
    return name == AUTO or planner_info(name).options.get("method_order") == "random"


@dataclass(frozen=True)
class HtnOutcome:
    """What a planner returned: its status, plan and decomposition, and its counts and timings."""
    status: Status
    plan: Plan | None
    decomposition: Decomposition | None
    planner: str
    statistics: dict

    @property
    def exit_code(self) -> int:
        return self.status.exit_code


_STATUS = {"solved": Status.SOLVED, "timeout": Status.OUT_OF_TIME, "exhausted": Status.INCOMPLETE,
           "unsolvable": Status.UNSOLVABLE}
_PLAN_HAS_DECOMPOSITION = any(f.name == "decomposition" for f in fields(Plan))


def choose(htn: HtnTask, planner: str) -> list[tuple[HtnPlannerInfo, float | None]]:
    """The planners to run in turn, each with its share of the time (None: what is left)."""
    if planner == AUTO:
        return [(planner_info(name), share) for name, share in PORTFOLIOS[htn.total_order]]
    info = planner_info(planner)
    if info.lifted:
        raise UsageError(f"planner '{info.name}' plans on the parsed files, not on a grounded task: use plan() "
                         "or plan_loaded()")
    if not info.partial_order and not htn.total_order:
        raise UnsupportedError(f"planner '{info.name}' needs totally ordered methods, and this domain has "
                               "partially ordered ones; use htn-gbfs")
    return [(info, None)]


def plan_task(htn: HtnTask, planner: str = AUTO, time_limit: float | None = None, *, statistics: dict | None = None,
              **options) -> HtnOutcome:
    """Run a planner on a grounded HTN task; `statistics` are figures of what ran before it."""
    import inspect

    schedule = choose(htn, planner)
    stats = {**(statistics or {}), **htn.statistics}
    if not htn.methods_for(htn.root):
        # grounding proved that the initial network cannot be decomposed into reachable actions
        return HtnOutcome(Status.UNSOLVABLE, None, None, schedule[-1][0].name, stats)
    start = time.perf_counter()
    deadline = None if time_limit is None else start + time_limit
    horizon = start + HORIZON_S if deadline is None else deadline
    for info, share in schedule:
        left = None if deadline is None else max(0.0, deadline - time.perf_counter())
        budget = left if share is None else max(0.0, horizon - time.perf_counter()) * share
        solve = _solver(info)
        accepted = inspect.signature(solve).parameters
        given = {k: v for k, v in options.items() if k in accepted or len(schedule) == 1}  # a portfolio drops
        status, trace, root_uid, search_stats = solve(htn, budget, **{**info.options, **given})  # what one lacks
        stats.update(search_stats)
        if status in ("solved", "unsolvable") or (deadline is not None and time.perf_counter() >= deadline):
            break   # (no planner starts past the deadline: its setup has no clock)
    stats["search_s"] = time.perf_counter() - start
    if status != "solved":
        if status == "timeout" and deadline is not None and time.perf_counter() < deadline:
            status = "exhausted"  # an earlier planner's share ran out, the last one gave up
        return HtnOutcome(_STATUS[status], None, None, info.name, stats)
    return _solved(from_trace(htn, trace, root_uid), info.name, stats)


def _solver(info: HtnPlannerInfo):
    """The function `info.target` names ("module:function"), imported when first run."""
    module, _, function = info.target.partition(":")
    return getattr(importlib.import_module(module), function)


def _solved(decomposition: Decomposition, planner: str, stats: dict) -> HtnOutcome:
    steps = tuple(PlanStep(s.action, s.args) for s in decomposition.steps)
    extra = {"decomposition": decomposition} if _PLAN_HAS_DECOMPOSITION else {}
    result = Plan(steps, unit_cost=True, planner=planner, statistics=stats, **extra)
    return HtnOutcome(Status.SOLVED, result, decomposition, planner, stats)


def plan_lifted(domain, problem, planner: str = LIFTED, time_limit: float | None = None,
                fallback: bool = False, lifted=None, **options) -> HtnOutcome | None:
    """Run a lifted planner on the parsed domain and problem (`lifted`: their lifted.LiftedProblem,
    made here if not given); with `fallback`, None (instead of an error or a failure) where it does
    not support the domain or finds no plan in the time; `options` go to lifted.search (`dive`)."""
    info = planner_info(planner)
    solve = _solver(info)
    start = time.perf_counter()
    try:
        if lifted is None:
            from .lifted import LiftedProblem
            lifted = LiftedProblem(domain, problem)
        status, decomposition, stats = solve(lifted, time_limit, **info.options, **options)
    except UnsupportedError:
        if fallback:
            return None
        raise
    stats["search_s"] = time.perf_counter() - start
    if status == "solved":
        return _solved(decomposition, info.name, stats)
    return None if fallback else HtnOutcome(_STATUS[status], None, None, info.name, stats)


def plan(domain_path: str | Path, problem_path: str | Path, planner: str = AUTO, time_limit: float | None = None,
         **options) -> HtnOutcome:
    """Parse, check, ground and solve an HDDL problem; `split=False` grounds without choice tasks
    (tampcli/htn/split.py), `top_down=False` grounds bottom up (tampcli/htn/topdown.py), the other
    options go to the planner."""
    from .load import load_htn

    start = time.perf_counter()
    domain, problem, _ = load_htn(domain_path, problem_path)
    parsed = time.perf_counter()
    outcome = plan_loaded(domain, problem, planner, time_limit, started=start, **options)
    outcome.statistics.update(parse_s=parsed - start)
    return outcome


def plan_loaded(domain, problem, planner: str = AUTO, time_limit: float | None = None, *,
                started: float | None = None, split: bool = True, top_down: bool = True, **options) -> HtnOutcome:
    """Ground and solve a domain and problem that `load_htn` parsed and checked. The time limit
    counts from `started` (a time.perf_counter() reading; default now), so that a caller who
    parsed first can keep the limit for the whole command."""
    start = time.perf_counter() if started is None else started
    deadline = None if time_limit is None else start + time_limit
    tried, htn = {}, None
    if planner == AUTO or planner_info(planner).lifted:
        left = None if deadline is None else max(0.0, deadline - time.perf_counter())
        if planner != AUTO:
            return plan_lifted(domain, problem, planner, left)
        # lifted_s: the lifted slices that found no plan; probe_s: the grounding probe (less its
        # grounding where the grounded planners below use it)
        from .lifted import LiftedProblem
        try:
            lifted = LiftedProblem(domain, problem)
        except UnsupportedError:
            lifted = None       # partially ordered: no lifted slice, the grounded planners at once
        portfolio = () if lifted is None else lifted_portfolio(lifted)
        for k, (name, most, share) in enumerate(portfolio):
            if k == GROUND_PROBE_AT % len(portfolio):
                probe_start = time.perf_counter()
                htn, outcome = _ground_probe(domain, problem, deadline, split, top_down, dict(tried))
                if outcome is not None:
                    return outcome
                tried["probe_s"] = time.perf_counter() - probe_start
            slice_start = time.perf_counter()
            left = None if deadline is None else max(0.0, deadline - slice_start)
            budget = most if left is None else min(most, left * share)
            dive = {"dive": (HORIZON_S if left is None else left) * DIVE_SHARE} if name == LIFTED else {}
            outcome = plan_lifted(domain, problem, name, budget, fallback=True, lifted=lifted, **dive)
            if outcome is not None:
                outcome.statistics.update(tried)
                return outcome
            tried["lifted_s"] = tried.get("lifted_s", 0.0) + time.perf_counter() - slice_start
    if htn is not None:
        tried["probe_s"] -= htn.statistics["ground_s"]     # counted as the grounded task's ground_s
    else:
        left = None if deadline is None else max(0.0, deadline - time.perf_counter())
        htn = _ground(domain, problem, left, split, top_down)
        if htn is None:
            return HtnOutcome(Status.OUT_OF_TIME, None, None, planner, dict(tried))
    remaining = None if deadline is None else max(0.0, deadline - time.perf_counter())
    # the planners' setup (a heuristic's tables on a large task) has no clock either
    outcome, late = _under_alarm(None if remaining is None else remaining + STOP_GRACE_S,
                                 lambda: plan_task(htn, planner, remaining, statistics=tried, **options))
    return HtnOutcome(Status.OUT_OF_TIME, None, None, planner, {**tried, **htn.statistics}) if late else outcome


def _ground(domain, problem, budget: float | None, split: bool, top_down: bool) -> HtnTask | None:
    """The grounded task, or None where `budget` seconds ran out first."""
    from .ground import ground_htn      # only where no lifted planner found a plan

    # grounding has no clock of its own
    htn, _ = _under_alarm(budget, lambda: ground_htn(domain, problem, split=split, top_down=top_down))
    return htn


def _under_alarm(seconds: float | None, work):
    """(work(), False) under an alarm of `seconds` (tampcli.search.limits; None: no alarm), or
    (None, True) where that alarm rang. Nested in a caller's alarm, the earlier holds, and the
    caller's OutOfTime is theirs to answer."""
    alarm = None
    try:
        with limits(seconds) as alarm:
            return work(), False
    except OutOfTime:
        if alarm is None or not alarm.rang:
            raise
        return None, True


def _ground_probe(domain, problem, deadline: float | None, split: bool, top_down: bool, tried: dict):
    """(the grounded task or None, an outcome or None): grounding for at most GROUND_PROBE, then
    htn-dfs and htn-gbfs on a total-order task for as long each; an outcome where one found a plan
    (or proved there is none)."""
    most, share = GROUND_PROBE
    left = None if deadline is None else max(0.0, deadline - time.perf_counter())
    htn = _ground(domain, problem, most if left is None else min(most, left * share), split, top_down)
    if htn is None or not htn.total_order:
        return htn, None
    for name in ("htn-dfs", "htn-gbfs"):
        left = None if deadline is None else max(0.0, deadline - time.perf_counter())
        outcome = plan_task(htn, name, most if left is None else min(most, left * share), statistics=tried)
        if outcome.status in (Status.SOLVED, Status.UNSOLVABLE):
            return htn, outcome
    return htn, None
