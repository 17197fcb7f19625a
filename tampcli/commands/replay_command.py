"""`tamp replay run.mcap`: the plan step by step, with the facts each step adds and deletes;
for a robot plan, its motions re-simulated with physics (tampcli/replay/simulation.py)."""
from __future__ import annotations

from pathlib import Path

import click

from .. import exitcodes
from .limit_options import Seconds, max_run_size_option
from .output_path import OutputPath, refuse_overwriting

HELP = f"""Step through a run file: for each step, the facts it adds and deletes.

The run's own domain and problem (stored in it) are executed, so this shows what the plan
really does. Derived facts that change are listed after the basic ones, marked '*'.
`-o replay.mcap` writes the state after each step as timestamped messages (/state,
one per second of log time) with a log line per step (/log, foxglove.Log), for Foxglove.

A robot plan (one whose steps carry trajectories) is re-simulated instead, in a fresh pybullet
world with gravity: the arm follows each trajectory with its joint motors, the fingers hold a
grasped object by friction (a suction tool by a fixed constraint), released objects are left to
fall and settle. Printed: each step's sim time and events (an object that falls, tips over,
slips in the hand or ends away from its planned place, a grasp that misses, the arm touching a
fixed body), then each object's final pose against the planned one.
The scene is the run's own (its 'scene' attachment), else the scene.json beside its stream code.
`-o replay.mcap` writes the planned motion (/tf, /joint_states, /scene, ... as `tamp plan`
does) and the simulated one beside it (/sim/tf, ...: one 3D view shows both), with the events on
/log; `--render out.gif` (or `--render frames/` for PNGs) draws the simulation.

\b
Exit codes: {exitcodes.SUCCESS} the plan replays to its goal (a robot plan: it does not fail physically);
{exitcodes.PLAN_INVALID} a step cannot be applied or the goal is not reached (the steps before are still
shown and written), or a robot plan fails physically (an object fell, tipped, slipped in the
hand or ended far from its planned place; a grasp missed); {exitcodes.OUT_OF_TIME} --time-limit reached;
{exitcodes.INPUT_ERROR} the run file cannot be read, or its motions last longer than a replay simulates (60 s for each step with motions).
"""


def _table(steps, title=None):
    from rich.table import Table

    from ..validate.report import number_text

    table = Table(title=title, show_lines=True, expand=False)
    table.add_column("#", justify="right")
    table.add_column("action")
    table.add_column("cost", justify="right")
    table.add_column("adds", style="green")
    table.add_column("deletes", style="red")
    for s in steps:
        adds = [*s.added, *(f"{f} *" for f in s.derived_added)]
        dels = [*s.deleted, *(f"{f} *" for f in s.derived_deleted)]
        adds += [f"{name} = {number_text(new)}" for name, _, new in s.fluents]
        table.add_row(str(s.index), s.label, number_text(s.cost), "\n".join(adds) or "-", "\n".join(dels) or "-")
    return table


@click.command("replay", help=HELP)
@click.argument("run_file", type=click.Path(exists=True, dir_okay=False))
@click.option("--step", "pause", is_flag=True, help="Show one step at a time; press Enter for the next (in a terminal).")
@click.option("-o", "--output", type=OutputPath(),
              help="Write a replay log (MCAP) with the state after each step (a robot plan: its simulated motion).")
@click.option("--render", "render_path", type=click.Path(),
              help="Robot plans: draw the replay into PATH.gif, or into a folder of PNG frames (PATH/).")
@click.option("--no-physics", is_flag=True,
              help="Robot plans: play the trajectories back as planned (no gravity, nothing falls); contacts are still found.")
@click.option("--gui", is_flag=True, help="Robot plans: show the simulation in pybullet's window, in real time (needs a display).")
@click.option("--time-limit", type=Seconds(), default=None, metavar="SECONDS",
              help="Wall-clock limit for the whole replay (exit 23 when reached).")
@max_run_size_option
@click.option("--json", "as_json", is_flag=True, default=False,
              help="Print one JSON document instead: each step's facts (a robot plan: its simulation), the verdict "
                   "(docs/cli.md).")
def command(run_file, pause, output, render_path, no_physics, gui, time_limit, max_run_size, as_json):
    from ..lang.errors import UsageError
    from ..search.limits import OutOfTime, limits
    from .error_handling import supervise

    refuse_overwriting({"-o": output, "--render": render_path}, [run_file])
    if as_json and pause:
        raise UsageError("--json and --step: a JSON document has no steps to wait between; give one of them")

    supervise(time_limit, None)
    try:
        with limits(time_limit):
            return _replay(run_file, pause, output, render_path, no_physics, gui, max_run_size, as_json)
    except OutOfTime:
        click.echo(f"replay stopped: time limit of {time_limit:g} s reached", err=True)
        return exitcodes.OUT_OF_TIME


def _replay(run_file, pause, output, render_path, no_physics, gui, max_run_size, as_json=False):
    from ..geometry.execution import ExecutionError, is_robot_plan
    from ..lang.errors import UsageError
    from ..record import RunFileError, read_run
    from ..record.schemas import RUN_METADATA

    run = read_run(run_file, max_run_size)
    ended = run.metadata.get(RUN_METADATA, {})
    if "no_plan" in ended:          # a failed run kept for its model's answers (/llm): as validate says
        why = f"the run has no plan: it exited {ended.get('exit_code', '?')}: {ended['no_plan']}"
        if as_json:
            _json_document(run_file, "no-plan", False, exitcodes.PLAN_INVALID, reason=why)
        else:
            click.echo(f"nothing to replay: {why}", err=True)
        return exitcodes.PLAN_INVALID
    try:
        robot = is_robot_plan(run.plan)
    except ExecutionError as exc:       # a motion value that does not read is bad input
        raise RunFileError(run.path, str(exc)) from None
    if robot:
        return _robot_replay(run, run_file, pause, output, render_path, not no_physics, gui, as_json)
    for given, flag in ((render_path, "--render"), (no_physics, "--no-physics"), (gui, "--gui")):
        if given:
            raise UsageError(f"{flag} replays robot plans only, and {run_file} holds a symbolic plan "
                             "(its steps carry no trajectories)")
    return _symbolic_replay(run, run_file, pause, output, as_json)


JSON_SCHEMA = "tamp.replay/1"   # the --json document's `schema`; docs/cli.md describes it


def _json_document(run_file, kind: str, valid: bool, code: int, **fields) -> None:
    import json

    click.echo(json.dumps({"schema": JSON_SCHEMA, "run_file": run_file, "kind": kind, **fields, "valid": valid,
                           "exit_code": code}, indent=2))


def _symbolic_replay(run, run_file, pause, output, as_json=False):
    from rich.console import Console

    from ..replay import replay_run, write_replay

    console = Console(highlight=False)
    replay = replay_run(run)
    report = replay.report
    code = exitcodes.SUCCESS if report.valid else exitcodes.PLAN_INVALID
    if as_json:
        if output:
            write_replay(output, replay)
            click.echo(f"wrote {output}: {len(replay.states)} states", err=True)
        steps = [{"index": s.index, "action": s.label, "cost": s.cost, "added": list(s.added),
                  "deleted": list(s.deleted), "derived_added": list(s.derived_added),
                  "derived_deleted": list(s.derived_deleted),
                  "fluents": [{"name": name, "before": before, "after": after} for name, before, after in s.fluents]}
                 for s in replay.steps]
        _json_document(run_file, "symbolic", report.valid, code, steps=steps, report=report.to_json(),
                       output=output)
        return code
    # plain lines through click (rich would wrap them at its width); only the table through rich
    click.echo(f"{run_file}: {len(replay.run.plan.steps)} steps, "
               + ", ".join(f"{role} {replay.run.inputs[role].name}" for role in ("domain", "problem", "stream")
                           if role in replay.run.inputs))
    if pause:
        for s in replay.steps:
            console.print(_table([s]))
            click.pause("press Enter for the next step (Ctrl-C to stop)")
    else:
        console.print(_table(replay.steps))
    click.echo(report.render())
    if output:
        write_replay(output, replay)
        click.echo(f"wrote {output}: {len(replay.states)} states")
    return code


# --------------------------------------------------------------------------- robot plans

def _check_render_path(path: str):
    from ..lang.errors import UsageError
    from ..replay.rendering import is_folder_target

    if not is_folder_target(path) and Path(path).suffix.lower() != ".gif":
        raise UsageError(f"--render {path}: give a .gif file, or a folder (a path ending in '/') for PNG frames")
    parent = Path(path.rstrip("/\\") or ".").resolve().parent
    if not parent.is_dir():
        raise UsageError(f"--render {path}: the folder {parent} does not exist")


def _check_gui():
    from ..console import display_missing
    from ..lang.errors import UsageError

    missing = display_missing()
    if missing:
        raise UsageError(f"--gui: {missing}; run without --gui, and draw the replay with --render out.gif")


def _xyz(pose) -> str:
    return " ".join(f"{c:.3f}" for c in pose.position)


def _step_table(run, sim, steps):
    from rich.table import Table

    table = Table(show_lines=True, expand=False)
    table.add_column("#", justify="right")
    table.add_column("action")
    table.add_column("sim time (s)", justify="right")
    table.add_column("events")
    for index in steps:
        label = run.plan.steps[index - 1].label if index else "(after the plan)"
        events = [e for e in sim.events if e.step == (index or None)]
        if index:
            start, end = sim.step_span(index)
            span = f"{start:.2f}-{end:.2f}" if index in sim.steps else "-"
        else:           # settling
            span = f"{sim.segments[-1].end_time if sim.segments else 0.0:.2f}-{sim.duration:.2f}"
        text = "\n".join(f"[{'red' if e.failure else 'yellow'}]{e.detail}[/]" for e in events) or "-"
        table.add_row(str(index) if index else "", label, span, text)
    return table


def _object_table(sim):
    import math

    from rich.table import Table

    table = Table(show_lines=False, expand=False)
    table.add_column("object")
    table.add_column("planned x y z", no_wrap=True)
    table.add_column("simulated x y z", no_wrap=True)
    table.add_column("off (cm)", justify="right")
    table.add_column("tilt (deg)", justify="right")
    for o in sim.objects:
        planned = _xyz(o.planned) if o.planned else "(in the hand)"
        table.add_row(o.name, planned, _xyz(o.final), f"{o.offset * 100:.1f}" if o.planned else "-",
                      f"{math.degrees(o.tilt):.1f}" if o.planned else "-")
    return table


def _robot_replay(run, run_file, pause, output, render_path, physics, gui, as_json=False):
    from rich.console import Console

    from ..geometry.execution import ExecutionError, execution
    from ..record import RunFileError

    if render_path:
        _check_render_path(render_path)
    if gui:
        _check_gui()
    try:
        segments = execution(run.plan)
    except ExecutionError as exc:
        raise RunFileError(run.path, f"its motions do not make one timeline: {exc}") from None
    from ..record.robot import scene_of_run

    found = scene_of_run(run)
    if found is None:
        raise RunFileError(run.path, "a robot plan, but the run attaches no scene")
    scene = found[0]
    from ..replay.simulation import MAX_STEP_SECONDS, duration_limit, simulate

    span = segments[-1].end_time if segments else 0.0
    if span > duration_limit(segments):
        raise RunFileError(run.path, f"its motions last {span:,.1f} s, longer than a replay simulates "
                                     f"({MAX_STEP_SECONDS:g} s for each of its {len({s.step for s in segments})} "
                                     "steps with motions)")
    sim = simulate(scene, segments, physics=physics, gui=gui)
    code = exitcodes.PLAN_INVALID if sim.failed else exitcodes.SUCCESS
    if as_json:
        written = _robot_outputs(run, scene, sim, output, render_path, err=True)
        steps = [{"index": index, "action": step.label,
                  **dict(zip(("start", "end"), sim.step_span(index) if index in sim.steps else (None, None)))}
                 for index, step in enumerate(run.plan.steps, 1)]
        _json_document(run_file, "robot", not sim.failed, code, scene=scene.name, steps=steps,
                       simulation=sim.to_json(), summary=sim.summary(), output=output, render=render_path,
                       written=written)
        return code
    console = Console(highlight=False)
    click.echo(f"{run_file}: robot plan, {len(run.plan.steps)} steps, scene {scene.name}, "
               f"{'physics' if physics else 'kinematic playback'}")
    rows = list(range(1, len(run.plan.steps) + 1))
    if any(e.step is None for e in sim.events):
        rows.append(0)
    if pause:
        for index in rows:
            console.print(_step_table(run, sim, [index]))
            click.pause("press Enter for the next step (Ctrl-C to stop)")
    else:
        console.print(_step_table(run, sim, rows))
    console.print(_object_table(sim))
    click.echo(sim.summary())
    if not physics:
        click.echo("note: without physics nothing falls or slides; drop --no-physics to check the placements")
    _robot_outputs(run, scene, sim, output, render_path)
    return code


def _robot_outputs(run, scene, sim, output, render_path, err: bool = False) -> list[str]:
    """Write the drawing (--render) and the replay run file (-o) of a simulation; a line about
    each (on stderr with `err`). Returns those lines."""
    from ..lang.errors import UsageError

    lines = []
    if render_path:
        from ..replay.rendering import FPS, HEIGHT, WIDTH, render

        try:
            written, count = render(scene, sim.frames, render_path)
        except OSError as exc:
            raise UsageError(f"--render {render_path}: cannot write it: {exc.strerror or exc}") from None
        what = "PNG frames" if written.is_dir() else "GIF frames"
        lines.append(f"wrote {render_path}: {count} {what} ({WIDTH}x{HEIGHT}, {FPS} fps)")
        click.echo(lines[-1], err=err)
    if output:
        write_robot_replay(output, run, scene, sim)
        lines.append(f"wrote {output}: {len(sim.frames)} frames, {len(sim.events)} events")
        click.echo(lines[-1], err=err)
    return lines


SIM_PREFIX = "/sim"


def write_robot_replay(path, run, scene, sim):
    """A run file of the simulation: the plan and its inputs (the scene among them), the planned
    motion on the robot channels as `tamp plan` records it, the simulated one beside it under
    /sim (docs/run-format.md: one 3D view shows both, so where they part is seen), and each
    event on /log."""
    from ..geometry.world import World
    from ..record import LogLine, write_run
    from ..record.robot import PERIOD, frames_from_segments, robot_channels
    from .robot_run import scene_input

    with World(scene) as world:     # the channels pose a world frame by frame; a fresh one
        planned = frames_from_segments(world, sim.segments, PERIOD)
        channels = robot_channels(scene, world, planned, segments=sim.segments)
        channels += robot_channels(scene, world, sim.frames, prefix=SIM_PREFIX)
    inputs = dict(run.inputs)
    if "scene" not in inputs and scene.source is not None:
        inputs["scene"] = scene_input(scene)
    log = [LogLine(f"step {index} {label}: {start:.2f}-{end:.2f} s", time=start, name="tamp replay")
           for index, label in sim.steps.items() for start, end in [sim.step_span(index)]]
    log += [LogLine(str(e), level="error" if e.failure else "warning", time=e.time, name="tamp replay")
            for e in sim.events]
    log.append(LogLine(sim.summary().splitlines()[-1], level="error" if sim.failed else "info",
                       time=sim.duration, name="tamp replay"))
    log.sort(key=lambda line: line.time)
    metadata = {name.removeprefix("tamp."): values for name, values in run.metadata.items()
                if name not in ("tamp.run", "tamp.statistics")}
    robot = dict(metadata.get("robot") or {})
    robot.update(frames=len(sim.frames), duration=sim.duration)
    metadata["robot"] = robot
    metadata["replay"] = {"source": run.path, "physics": sim.physics, "valid": not sim.failed,
                          "steps_applied": len(run.plan.steps), "prefix": SIM_PREFIX,
                          "events": len(sim.events), "failures": sum(e.failure for e in sim.events),
                          "duration": sim.duration, "tracking_error": sim.tracking_error}
    return write_run(path, run.plan, inputs, metadata, log=log, claimed_cost=run.claimed_cost, channels=channels)
