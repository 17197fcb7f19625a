"""What `tamp plan` and `tamp validate` do with HDDL files, for the commands to call.

    if is_hddl(domain) or is_hddl(problem):
        return plan_command(domain, problem, planner, time_limit, plan_file, quiet, echo, run_file=run_file)
    ...
    return validate_command(domain, problem, plan_file, echo)

`echo(text, err=False)` prints (tampcli.console.echo). The plan goes to stdout in the IPC 2020 HTN
format, and to `plan_file` (written to a temporary name, then renamed), and `run_file` gets the
run (MCAP, with the decomposition on /htn/decomposition); statistics go to stderr.
Both return the exit code of tampcli/exitcodes.py.
"""
from __future__ import annotations

from pathlib import Path

from .. import exitcodes

NO_PLAN = {
    "unsolvable": "no plan: grounding proved that the initial task network cannot be decomposed",
    "incomplete": "no plan: the search gave up without a proof (the HTN planners are incomplete)",
    "out of time": "no plan: time limit reached",
}


def write_atomically(path: str | Path, text: str) -> None:
    from ..atomic import write_text_atomically

    write_text_atomically(path, text)


def plan_command(domain, problem, planner: str, time_limit, plan_file, quiet: bool, echo, *, run_file=None,
                 trace: bool = False, strict: bool = False, **options) -> int:
    """`run_file`: also write the run (MCAP) with the decomposition channel; `trace`: with the
    state after every step in it. Nothing is written without a plan."""
    import time

    from .ipc_format import write_plan
    from .load import load_htn
    from .planners import plan_loaded

    start = time.perf_counter()
    domain_model, problem_model, warnings = load_htn(domain, problem, strict=strict)
    parsed = time.perf_counter()
    inputs = None
    if run_file:
        from ..record import read_inputs

        inputs = read_inputs({"domain": domain, "problem": problem})
    if not quiet:
        for w in warnings:
            echo(w.render(), err=True)
    outcome = plan_loaded(domain_model, problem_model, planner=planner, time_limit=time_limit, started=start,
                          **options)
    outcome.statistics.update(parse_s=parsed - start)
    if outcome.decomposition is not None:
        text = write_plan(outcome.decomposition)
        echo(text.rstrip("\n"))
        if plan_file:
            write_atomically(plan_file, text)
        if run_file:
            states = None
            if trace:
                from ..replay import trace as trace_states

                states = trace_states(domain_model, problem_model, outcome.plan)
            write_run_file(run_file, outcome, inputs, planner, time_limit, states)
    if not quiet:
        s = outcome.statistics
        echo(f"planner {outcome.planner}: {outcome.status.value}; {s.get('primitive_tasks', 0)} primitive and "
             f"{s.get('compound_tasks', 0)} compound tasks, {s.get('methods', 0)} methods; "
             f"{s.get('expanded', 0)} nodes expanded; ground {s.get('ground_s', 0):.2f} s, "
             f"search {s.get('search_s', 0):.2f} s", err=True)
    if outcome.plan is None:
        echo(NO_PLAN.get(outcome.status.value, f"no plan: {outcome.status.value}"), err=True)
    return outcome.exit_code


def write_run_file(path, outcome, inputs, planner: str, time_limit, states=None) -> None:
    """The run of a solved HDDL problem: the steps on /plan, the tree on /htn/decomposition."""
    from ..record import write_run
    from ..record.htn import decomposition_channel

    s = outcome.statistics
    settings = {"planner": {"name": planner, "used": outcome.planner},
                "limits": {"time": time_limit},
                "timings": {"parse": s.get("parse_s", 0.0), "ground": s.get("ground_s", 0.0),
                            "search": s.get("search_s", 0.0)}}
    write_run(path, outcome.plan, inputs, settings, states,
              channels=[decomposition_channel(outcome.decomposition)])


def validate_command(domain, problem, plan_file, echo) -> int:
    from ..validate.htn import verify_htn_plan_file
    from .load import load_htn

    domain_model, problem_model, _ = load_htn(domain, problem)
    report = verify_htn_plan_file(domain_model, problem_model, plan_file)
    echo(report.render())
    return exitcodes.SUCCESS if report.valid else exitcodes.PLAN_INVALID


def is_htn_plan_text(text: str) -> bool:
    """Whether a plan file is in the IPC 2020 HTN format (so `tamp validate` should use the HTN verifier)."""
    return any(line.strip() == "==>" for line in text.splitlines()[:200])
