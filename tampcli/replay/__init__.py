"""Stepping through a recorded run: what each step adds and deletes, and a replay log.

The run's own domain and problem (its attachments) are executed by the validator's
simulator, so a replay shows what the plan does, not what the planner believed it did.
For runs with geometry, the robot issue re-simulates the trajectories as well.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..record import LogLine, Run, StateRecord, write_run
from ..streams.facts import fact_text
from ..validate import Execution, ValidationReport, execute
from ..validate.report import number_text
from ..validate.runs import task_of_run


@dataclass(frozen=True)
class ReplayStep:
    index: int                                  # 1-based
    label: str                                  # "(drive truck0 depot0 depot1)"
    cost: int | float
    added: tuple[str, ...]                      # basic facts made true
    deleted: tuple[str, ...]                    # basic facts made false
    derived_added: tuple[str, ...]              # derived facts that start to hold
    derived_deleted: tuple[str, ...]            # derived facts that stop holding
    fluents: tuple[tuple[str, float | None, float], ...]   # (fluent, before, after)


@dataclass(frozen=True)
class Replay:
    run: Run
    steps: tuple[ReplayStep, ...]               # the steps that could be applied
    states: tuple[StateRecord, ...]             # initial state, then after each applied step
    report: ValidationReport


def state_records(execution: Execution) -> tuple[StateRecord, ...]:
    """The states a plan passes through (derived facts included), as a run file records them:
    what `write_run(..., states=...)` takes, e.g. for `tamp plan --trace`."""
    return tuple(StateRecord(tuple(sorted(fact_text(f) for f in state.full.facts)),
                             {fact_text(key): v for key, v in state.fluents.items()})
                 for state in execution.states)


def trace(domain, problem, plan) -> tuple[StateRecord, ...]:
    """The states `plan` passes through, from the lifted model (up to a step that fails)."""
    return state_records(execute(domain, problem, plan))


def replay_run(run: Run) -> Replay:
    if "stream" in run.inputs:
        return _replay_stream_run(run)
    domain, problem = task_of_run(run)
    execution = execute(domain, problem, run.plan, claimed_cost=run.claimed_cost, check_step_costs=True,
                        name=run.path)
    sim = execution.simulator
    steps = []
    for k, change in enumerate(execution.changes, 1):
        before, after = sim.derived(execution.states[k - 1]), sim.derived(execution.states[k])
        steps.append(ReplayStep(
            k, run.plan.steps[k - 1].label.lower(), change.cost,
            tuple(fact_text(f) for f in change.added), tuple(fact_text(f) for f in change.deleted),
            tuple(sorted(fact_text(f) for f in after - before)), tuple(sorted(fact_text(f) for f in before - after)),
            tuple((fact_text(key), old, new) for key, old, new in change.fluents)))
    return Replay(run, tuple(steps), state_records(execution), execution.report)


def _replay_stream_run(run: Run) -> Replay:
    """A stream run, stepped as its validation applies it: with the objects the streams made and
    the facts they certified (no stream code runs: tampcli/streams/validation.py)."""
    from ..streams import validate_run
    from ..validate.stream_report import stream_report

    validation = validate_run(run)
    states = validation.trace.states
    steps = []
    for k in range(1, len(states)):
        before, after = states[k - 1], states[k]
        derived_before, derived_after = set(before.derived), set(after.derived)
        steps.append(ReplayStep(
            k, run.plan.steps[k - 1].label.lower(), run.plan.steps[k - 1].cost,
            tuple(sorted(fact_text(f) for f in after.basic - before.basic)),
            tuple(sorted(fact_text(f) for f in before.basic - after.basic)),
            tuple(sorted(fact_text(f) for f in derived_after - derived_before)),
            tuple(sorted(fact_text(f) for f in derived_before - derived_after)), ()))
    records = tuple(StateRecord(tuple(sorted(fact_text(f) for f in {*s.basic, *s.derived})), {})
                    for s in states)
    return Replay(run, tuple(steps), records, stream_report(validation, run.path, run.plan))


def step_summary(step: ReplayStep) -> str:
    """One line for a log viewer: '(drive t a b): +(at t b) -(at t a)'."""
    parts = [f"+{f}" for f in (*step.added, *step.derived_added)]
    parts += [f"-{f}" for f in (*step.deleted, *step.derived_deleted)]
    parts += [f"{name} {number_text(old)} -> {number_text(new)}" for name, old, new in step.fluents]
    return f"step {step.index} {step.label}: " + (" ".join(parts) or "no change")


def write_replay(path: str | Path, replay: Replay) -> Path:
    """A run file with the state after every step on /state, one log line per step on /log.

    Only the applied steps are written: a plan that fails at step k replays steps 1..k-1.
    """
    run = replay.run
    plan = run.plan
    applied = len(replay.steps)
    if applied < len(plan.steps):
        from dataclasses import replace

        plan = replace(plan, steps=plan.steps[:applied])
    log = [LogLine(step_summary(s), time=float(s.index), name="tamp replay") for s in replay.steps]
    if not replay.report.valid:
        log.append(LogLine(replay.report.headline, level="error", time=float(applied + 1), name="tamp replay"))
    metadata = {name.removeprefix("tamp."): values for name, values in run.metadata.items()
                if name not in ("tamp.run", "tamp.statistics")}
    metadata["replay"] = {"source": run.path, "valid": replay.report.valid, "steps_applied": applied}
    claimed = None if applied < len(run.plan.steps) else run.claimed_cost
    return write_run(path, plan, dict(run.inputs), metadata, states=replay.states, log=log, claimed_cost=claimed)
