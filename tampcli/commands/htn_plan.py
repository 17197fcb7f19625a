"""HTN planning for `tamp plan` on HDDL files (tampcli.htn): the result for the writer
(plan_output.py), whose plan is printed and written in the IPC 2020 HTN format and whose run
file has the decomposition on /htn/decomposition (tampcli/record/htn.py)."""
from __future__ import annotations

import time
from dataclasses import replace

from .. import exitcodes
from .plan_output import PlanResult, RunContents

NO_PLAN = {
    "unsolvable": "no plan: grounding proved that the initial task network cannot be decomposed",
    "unsolvable-searched": "no plan: proved unsolvable (the search went through every task network it could reach)",
    "incomplete": "no plan: the search gave up without a proof (the HTN planners are incomplete)",
    "out of time": "no plan: time limit reached",
}


def plan_htn(domain, problem, output, *, planner: str, time_limit, memory_bytes, strict: bool = False,
             trace: bool = False, seed: int | None = None) -> PlanResult:
    """`trace`: the run file also holds the state after every step; `seed`: htn-dfs-random's method
    order (`takes_seed`)."""
    from ..htn.planners import STOP_GRACE_S
    from ..search.limits import OutOfTime, limits

    try:
        # the planners stop themselves at the deadline and report what they tried; the alarm, a
        # moment later, ends what has no clock of its own (parsing, grounding)
        with limits(None if time_limit is None else time_limit + STOP_GRACE_S, memory_bytes):
            return _plan(domain, problem, output, planner, time_limit, strict, trace, seed)
    except OutOfTime:
        return PlanResult(None, exitcodes.OUT_OF_TIME, notes=[("no plan: time limit reached", True)])
    except MemoryError:
        return PlanResult(None, exitcodes.OUT_OF_MEMORY, notes=[("no plan: memory limit reached", True)])


def _plan(domain, problem, output, planner, time_limit, strict, trace, seed) -> PlanResult:
    from ..htn.load import load_htn
    from ..htn.planners import plan_loaded

    start = time.perf_counter()
    domain_model, problem_model, warnings = load_htn(domain, problem, strict=strict)
    parsed = time.perf_counter()
    output.keep_inputs({"domain": domain, "problem": problem})
    output.warnings(warnings)
    seeded = {} if seed is None else {"seed": seed}
    outcome = plan_loaded(domain_model, problem_model, planner=planner, time_limit=time_limit, started=start, **seeded)
    plan = outcome.plan
    if plan is not None and plan.decomposition is not None:
        # printed with the files' own spelling, which the IPC 2020 verifier compares
        from ..lang import read_sources
        from ..lang.spelling import original_spellings

        # regular files only: a pipe was read once already (its names then print in lower case)
        spelling = original_spellings(*read_sources(domain, problem).values())
        plan = replace(plan, decomposition=replace(plan.decomposition, spelling=spelling))
    s = outcome.statistics
    s.update(parse_s=parsed - start, **seeded)
    rows = [
        ("planner", outcome.planner),
        ("status", outcome.status.value),
        ("parse time", f"{s.get('parse_s', 0):.3f} s"),
    ]
    if "lifted_s" in s:         # auto's lifted planners tried first, without a plan
        rows.append(("lifted time", f"{s['lifted_s']:.3f} s"))
    if "probe_s" in s:          # auto's short grounding and htn-dfs on it, without a plan
        rows.append(("probe time", f"{s['probe_s']:.3f} s"))
    if "methods" in s or "atoms" not in s:     # the task was ground (a lifted plan grounds nothing)
        rows += [("ground time", f"{s.get('ground_s', 0):.3f} s"),
                 ("search time", f"{s.get('search_s', 0):.3f} s"),
                 ("tasks", f"{s.get('primitive_tasks', 0)} primitive, {s.get('compound_tasks', 0)} compound"),
                 ("methods", str(s.get("methods", 0)))]
    else:
        rows += [("search time", f"{s.get('search_s', 0):.3f} s"),
                 ("atoms", f"{s['atoms']:,} met in the search (none ground ahead)")]
    rows.append(("expanded", f"{s.get('expanded', 0):,}"))
    notes = []
    if outcome.plan is None:
        searched = outcome.status.value == "unsolvable" and "expanded" in s
        key = "unsolvable-searched" if searched else outcome.status.value
        notes.append((NO_PLAN.get(key, f"no plan: {outcome.status.value}"), True))
    else:
        rows.append(("plan length", str(len(outcome.plan))))

    def run() -> RunContents:
        from ..record.htn import decomposition_channel

        settings = {"planner": {"name": planner, "used": outcome.planner},
                    "limits": {"time": time_limit},
                    "timings": timings}
        states = None
        if trace:
            from ..replay import trace as trace_states

            states = trace_states(domain_model, problem_model, outcome.plan)
        return RunContents(settings, states, channels=(decomposition_channel(outcome.decomposition),))

    timings = {"parse": s.get("parse_s", 0.0), "lifted": s.get("lifted_s", 0.0), "probe": s.get("probe_s", 0.0),
               "ground": s.get("ground_s", 0.0), "search": s.get("search_s", 0.0)}
    return PlanResult(plan, outcome.exit_code, rows, notes, run, status=outcome.status.value, planner=outcome.planner,
                      counters={k: v for k, v in s.items() if not k.endswith("_s")}, timings=timings)
