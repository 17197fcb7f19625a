"""What `tamp plan` prints and writes about its result, whichever planner family found it
(classical_plan.py, htn_plan.py, stream_plan.py): the plan on stdout, the plan file (--plan-file:
IPC format, written atomically), the run file (-o: MCAP, tampcli.record) and the statistics.

stdout has one of three forms, chosen once (`PlanOutput.form`):
  table  stdout is a terminal (and no -q, --json): the numbered plan with a stream plan's bound
         values, then the statistics table (rich), the closing notes
  ipc    stdout is a pipe or a file, or -q: exactly the text --plan-file writes, so
         `tamp plan D P > plan.txt && tamp validate D P plan.txt` works; statistics (not with -q)
         and notes go to stderr
  json   --json: one JSON document (docs/cli.md has its schema); notes and warnings on stderr

A family hands over a PlanResult and `PlanOutput.write` makes every output from it, always in
one order: the plan, the plan file, the run file, the statistics, the closing notes (why there is
no plan, ...).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable

from .. import exitcodes
from ..console import echo, is_terminal, print_rows

if TYPE_CHECKING:
    from ..plan import Plan

VALUE_WIDTH = 70        # a bound value longer than this is cut in the table (the plan file and run file keep it whole)
JSON_SCHEMA = "tamp.plan/1"     # the --json document's `schema`; docs/cli.md describes it

# how a run ended when the family names no status (a limit hit while loading, ...)
STATUS_OF_EXIT = {exitcodes.SUCCESS: "solved", exitcodes.UNSOLVABLE: "unsolvable",
                  exitcodes.UNSOLVED_INCOMPLETE: "incomplete", exitcodes.OUT_OF_MEMORY: "out of memory",
                  exitcodes.OUT_OF_TIME: "out of time", exitcodes.INTERRUPTED: "interrupted"}


@dataclass
class RunContents:
    """What a family records in the run file beside the plan and the input files it read at the start."""
    metadata: dict[str, Any]                          # how the plan was found (`write_run`'s metadata)
    states: tuple | None = None                       # --trace: the initial state, then the one after each step
    channels: tuple = ()                              # an HTN decomposition, a robot's motion
    inputs: dict = field(default_factory=dict)        # files known only now (the scene of a robot plan)
    warnings: list[str] = field(default_factory=list)  # what the run file leaves out, and why


@dataclass
class PlanResult:
    """What one planner family's run gives the writer."""
    plan: Plan | None
    exit_code: int
    statistics: list[tuple[str, str]] = field(default_factory=list)    # rows: what, value (as printed)
    notes: list[tuple[str, bool]] = field(default_factory=list)       # closing lines: (text, on stderr)
    run: Callable[[], RunContents] | None = None      # called only when a run file is written
    exchanges: tuple = ()                             # with a language model: every request and answer (/llm)
    # for --json: how the run ended (default: from the exit code), what planned, the counters and
    # the seconds per phase as numbers
    status: str | None = None
    planner: str | None = None
    counters: dict[str, Any] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)


def exit_code(result: PlanResult) -> int:
    """0 whenever there is a plan, whatever stopped the search after it (a limit, Ctrl-C, SIGTERM:
    an anytime search's best plan), for every planner family; the family's code otherwise."""
    return exitcodes.SUCCESS if result.plan is not None else result.exit_code


def _with_exchanges(contents: RunContents, exchanges: tuple) -> RunContents:
    """The run's contents with a language model's exchanges on their /llm channel (tampcli/record/llm.py)."""
    if not exchanges:
        return contents
    from dataclasses import replace

    from ..record.llm import exchanges_channels

    return replace(contents, channels=(*contents.channels, *exchanges_channels(exchanges)))


def plan_text(plan: Plan) -> str:
    """The plan file: the IPC 2020 HTN format for a plan with a decomposition, the IPC / Fast
    Downward one otherwise (a stream plan's bound values in `; value` comments, tampcli/planfile.py)."""
    if plan.decomposition is not None:
        from ..htn.ipc_format import write_plan

        return write_plan(plan.decomposition)
    if not any(step.values for step in plan.steps):
        return plan.to_ipc()
    from ..planfile import value_lines

    lines = plan.to_ipc().splitlines()
    shown: set[str] = set()
    out = []
    for step, line in zip(plan.steps, lines):
        out += [line, *value_lines(step, shown)]
    out += lines[len(plan.steps):]
    return "\n".join(out) + "\n"


class PlanOutput:
    """The outputs of one `tamp plan`: `plan_file` and `run_file` are None when not asked for;
    `quiet`: the plan alone, no statistics, no warnings; `as_json`: one JSON document."""

    def __init__(self, plan_file: str | None = None, run_file: str | None = None, quiet: bool = False,
                 as_json: bool = False):
        self.plan_file = plan_file
        self.run_file = run_file
        self.quiet = quiet
        self.form = "json" if as_json else "table" if not quiet and is_terminal() else "ipc"
        self._inputs: dict = {}
        self._warnings: list = []
        self._best_failed = False

    def warnings(self, warnings) -> None:
        """The checker's warnings about the input files, on stderr (also in the JSON document)."""
        self._warnings += warnings
        if not self.quiet:
            for w in warnings:
                echo(w.render(), err=True)

    def keep_inputs(self, files: dict) -> None:
        """The input files (role -> path) as they are now, for a run file: it holds the text that
        was planned on even if a file changes or disappears while the planner runs."""
        if self.run_file is not None:
            from ..record import read_inputs

            self._inputs = read_inputs(files)

    def keep_best(self, plan: Plan) -> None:
        """An anytime search's best plan so far into the plan file: a run killed outright (SIGKILL,
        a batch system's limit) still leaves its best plan behind. A failed write does not stop the
        search; the write at the end reports why."""
        if self.plan_file is None or self._best_failed:
            return
        from ..atomic import OutputError, write_text_atomically

        try:
            write_text_atomically(self.plan_file, plan_text(plan))
        except OutputError:
            self._best_failed = True

    def improved(self, plan: Plan, text: str) -> None:
        """A plan better than the ones before, found while an anytime run goes on: `text` on stderr
        (not with -q or --json), the plan into the plan file (`keep_best`)."""
        if not self.quiet and self.form != "json":
            echo(text, err=True)
        self.keep_best(plan)

    def write(self, result: PlanResult) -> int:
        """Every output of `result`; its exit code. Ctrl-C or SIGTERM meanwhile waits until they
        are all written, and the exit code stays the result's (0 with a plan)."""
        from .error_handling import held_signals

        with held_signals() as signals:
            self._write(result)
            if signals:
                echo("interrupted while writing the outputs: they were finished first", err=True)
        return exit_code(result)

    def _write(self, result: PlanResult) -> None:
        plan = result.plan
        if plan is not None:
            if self.form == "table":
                self._print_table(plan)
            elif self.form == "ipc":
                echo(plan_text(plan), end="")
            if self.plan_file is not None:
                from ..atomic import write_text_atomically

                write_text_atomically(self.plan_file, plan_text(plan))
            if self.run_file is not None and result.run is not None:
                self.write_run(plan, _with_exchanges(result.run(), result.exchanges))
        elif self.run_file is not None and result.exchanges:
            self.write_run_without_plan(result)
        if self.form == "json":
            import json

            echo(json.dumps(_finite(self.document(result)), indent=2))
        elif result.statistics and not self.quiet:
            print_rows(result.statistics + [_process_row()], err=self.form != "table")
        for text, err in result.notes:
            echo(text, err=err or self.form != "table")

    def write_run(self, plan: Plan, contents: RunContents) -> None:
        from ..record import write_run

        for warning in contents.warnings:
            echo(f"warning: {warning}", err=True)
        write_run(self.run_file, plan, {**self._inputs, **contents.inputs}, contents.metadata, contents.states,
                  channels=contents.channels)

    def write_run_without_plan(self, result: PlanResult) -> None:
        """A run that ended without a plan after asking a language model: its run file holds no
        steps, why there is no plan (`no_plan` and `exit_code` in tamp.run) and every exchange on
        /llm, so what the model was told and answered can still be audited (docs/run-format.md)."""
        from dataclasses import replace

        from ..plan import Plan

        contents = _with_exchanges(result.run() if result.run is not None else RunContents({}), result.exchanges)
        closing = [text for text, _ in result.notes if text.startswith("no plan")] or [t for t, _ in result.notes]
        why = "; ".join(closing) or STATUS_OF_EXIT.get(result.exit_code, "no plan")
        metadata = {**contents.metadata, "no_plan": why, "exit_code": result.exit_code}
        self.write_run(Plan((), planner=result.planner or ""), replace(contents, metadata=metadata))

    def document(self, result: PlanResult) -> dict:
        """The --json document (docs/cli.md: its schema)."""
        plan = result.plan
        return {
            "schema": JSON_SCHEMA,
            "status": result.status or STATUS_OF_EXIT.get(result.exit_code, "error"),
            "exit_code": exit_code(result),
            "planner": result.planner or (plan.planner if plan is not None and plan.planner else None),
            "plan": None if plan is None else [
                {"action": s.action, "args": list(s.args), "cost": s.cost,
                 **({"values": s.values} if s.values else {})} for s in plan.steps],
            "plan_text": None if plan is None else plan_text(plan),
            "length": None if plan is None else len(plan),
            "cost": None if plan is None else plan.cost,
            "unit_cost": None if plan is None else plan.unit_cost,
            "statistics": result.counters,
            "timings": result.timings,
            "plan_file": self.plan_file if plan is not None else None,
            "run_file": self.run_file if (result.run is not None if plan is not None else bool(result.exchanges))
                        else None,
            "warnings": [w.to_json() for w in self._warnings],
            "notes": [text for text, _ in result.notes],
        }

    def _print_table(self, plan: Plan) -> None:
        """The plan for a person at a terminal: numbered steps with their costs, and under each
        step the stream values it uses first."""
        if plan.decomposition is not None:
            echo(plan_text(plan), end="")
            return
        width = len(str(len(plan)))
        label_width = max((len(s.label) for s in plan.steps), default=0)
        from ..planfile import first_values

        shown: set[str] = set()
        for i, step in enumerate(plan.steps, 1):
            echo(f"{i:>{width}}  {step.label:<{label_width}}  {step.cost:g}")
            for name, entry in first_values(step, shown):     # a stream plan's values, each once
                text = str(entry["value"])
                if len(text) > VALUE_WIDTH:
                    text = text[:VALUE_WIDTH - 3] + "..."
                echo(f"{'':>{width}}      {name} = {text}  ({entry['stream']} {' '.join(entry['inputs'])})")


def _process_row() -> tuple[str, str]:
    """The whole command's wall time so far: what the planner's own times leave out (start-up,
    loading, writing the outputs)."""
    import time

    from .. import STARTED_NS

    return "process", f"{(time.time_ns() - STARTED_NS) / 1e9:.3f} s since tamp started (start-up and outputs included)"


def _finite(value):
    """`value` with every infinite or NaN number as null (JSON has none: a dead end's h is null)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def write_execution_run(path: str, trial, scene, inputs: dict, settings: dict) -> None:
    """The run file of one `tamp execute` trial (docs/execute.md): the steps run, in order, as
    its plan; the commanded motion on the robot channels and the simulated one under /sim; every
    plan, step, observation, divergence and replan on /execution; `inputs` (role -> path or
    InputFile: the task's files and its scene) as attachments."""
    from ..geometry.world import World
    from ..plan import Plan
    from ..record import LogLine, read_inputs, write_run
    from ..record.execution import execution_channel
    from ..record.robot import PERIOD, frames_from_segments, robot_channels
    first = trial.plans[0] if trial.plans else None
    plan = Plan(tuple(trial.executed), unit_cost=first.unit_cost if first else True,
                planner=first.planner if first else "")
    events = [(0.0, "plan", 0, 0, "the first plan: " + " ".join(s.label for s in first.steps),
               {"steps": [s.label for s in first.steps]})] if first else []
    for k, replan in enumerate(trial.replans, 1):
        events.append((replan.time, "replan", replan.step, k, f"replan {k} ({replan.status}, {replan.seconds:.2f} s, "
                       f"{len(replan.reused)} certified facts reused): {replan.reason}", replan.to_json()))
    for step in trial.steps:
        events.append((step.start, "step", step.index, step.plan, f"step {step.index} {step.label}", step.to_json()))
    for seen in trial.observations:
        data = {k: v for k, v in seen.items() if k not in ("event", "time")}
        events.append((seen["time"], seen["event"], None, None, seen.get("when", seen["event"]), data))
    for d in trial.divergences:
        events.append((d.time, "divergence", d.step, None, d.reason, d.to_json()))
    end = trial.frames[-1].time if trial.frames else 0.0
    events.append((end, "verdict", len(trial.executed), None, trial.outcome,
                   {"success": trial.success, "replans": len(trial.replans), "seconds": trial.seconds}))
    with World(scene) as world:     # the channels pose a world frame by frame; a fresh one
        commanded = frames_from_segments(world, trial.segments, PERIOD)
        channels = robot_channels(scene, world, commanded, segments=trial.segments)
        channels += robot_channels(scene, world, trial.frames, prefix="/sim")
        joints, ee = list(world.joint_names), world.link_names[world.ee_link]
    channels.append(execution_channel(events))
    log = [LogLine(text, level="error" if event == "divergence" else "info", time=t, name="tamp execute")
           for t, event, _, _, text, _ in sorted(events, key=lambda e: e[0]) if event in ("replan", "divergence", "verdict")]
    metadata = {"execution": {**settings, "seed": trial.seed, "success": trial.success, "outcome": trial.outcome,
                              "replans": len(trial.replans), "plans": len(trial.plans), "seconds": trial.seconds,
                              "steps": len(trial.executed)},
                "robot": {"name": scene.robot.name, "urdf": scene.robot.urdf, "joints": joints, "end_effector": ee,
                          "period": PERIOD, "frames": len(commanded), "duration": end}}
    write_run(path, plan, read_inputs(inputs), metadata, log=log, channels=channels)
