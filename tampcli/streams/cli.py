"""What `tamp plan` needs to plan with streams: the run.

`tamp plan` (tampcli/commands/plan.py) adds `stream_options` (tampcli/streams/options.py) to its
options and, when `wants_streams(...)` says so, hands over to `plan_with_streams(...)`, which prints the plan
with its values, the statistics and (without a plan, or with --explain) the explanation,
writes the plan file and the run file, and returns the exit code.
"""
from __future__ import annotations

from pathlib import Path

from ..console import echo


VALUE_WIDTH = 70


def plan_with_streams(domain: str, problem: str | None, *, algorithm: str | None = None, streams: str | None = None,
                      stream_file: str | None = None, planner: str | None = None, heuristics=(),
                      seed: int | None = None, time_limit: float | None = None, max_samples: int | None = None,
                      tau: float = 1.0, explain: bool = False, quiet: bool = False, plan_file: str | None = None,
                      run_file: str | None = None, strict: bool = False, search_options: dict | None = None,
                      memory_limit: int | None = None, geometry: dict | None = None) -> int:
    """Plan with streams and print it all; the exit code. The time and memory limits hold for the
    whole run (call this outside `tampcli.search.limits`: it sets them itself). `geometry`: the
    robot options (`motion_planner`, `motion_time`, `gui`), for a stream module with GEOMETRY."""
    from . import DEFAULT_ALGORITHM, DEFAULT_PLANNER, load_task, solve_task

    task = load_task(domain, problem, stream_file, streams, strict)
    inputs = None
    if run_file is not None:
        from ..record import read_inputs

        inputs = read_inputs(_input_files(task))
    configure_geometry(task, geometry or {}, seed or 0)
    if not quiet:
        for w in task.warnings:
            echo(w.render(), err=True)
    solution = solve_task(task, algorithm=algorithm or DEFAULT_ALGORITHM, planner=planner or DEFAULT_PLANNER,
                          heuristics=tuple(heuristics) if heuristics else None, seed=seed or 0,
                          time_limit=time_limit, max_samples=max_samples, tau=tau, search_options=search_options,
                          memory_limit=memory_limit)
    geometry_statistics = getattr(getattr(task.code.module, "GEOMETRY", None), "statistics", None)
    if callable(geometry_statistics):
        solution.statistics.update(geometry_statistics())
    if solution.plan is not None:
        print_plan(solution.plan, quiet)
        if plan_file is not None:
            from ..atomic import write_text_atomically

            write_text_atomically(plan_file, solution.plan.to_ipc())
        if run_file is not None:
            write_stream_run(run_file, solution, task, inputs)
    if not quiet:
        print_statistics(solution)
    text = solution.report(explain)
    if text:
        echo(text, err=solution.plan is None)
    return solution.exit_code


def configure_geometry(task, options: dict, seed: int) -> None:
    """Hand the robot options to the stream module's geometric streams (tampcli.geometry.streams)."""
    asked = {k: v for k, v in options.items() if v not in (None, False)}
    geometry = getattr(task.code.module, "GEOMETRY", None)
    if geometry is None or not hasattr(geometry, "configure"):
        if asked:
            from ..lang.errors import UsageError

            flags = ", ".join("--" + k.replace("_", "-") for k in asked)
            raise UsageError(f"{flags}: only for robot problems, whose stream module has GEOMETRY "
                             "(tampcli.geometry.streams.GeometricStreams); this one has none")
        return
    changes = {"seed": seed}
    if "motion_planner" in asked:
        changes["planner"] = asked["motion_planner"]
    if "motion_time" in asked:
        changes["time_limit"] = asked["motion_time"]
    if "gui" in asked:
        changes["gui"] = True
    geometry.configure(**changes)


def print_plan(plan, quiet: bool = False) -> None:
    width = len(str(len(plan)))
    label_width = max((len(s.label) for s in plan.steps), default=0)
    shown: set[str] = set()
    for i, step in enumerate(plan.steps, 1):
        echo(f"{i:>{width}}  {step.label:<{label_width}}  {step.cost:g}")
        if quiet:
            continue
        for name, entry in (step.values or {}).items():
            if name in shown or "stream" not in entry:
                continue
            shown.add(name)
            text = str(entry["value"])
            if len(text) > VALUE_WIDTH:
                text = text[:VALUE_WIDTH - 3] + "..."
            echo(f"{'':>{width}}      {name} = {text}  ({entry['stream']} {' '.join(entry['inputs'])})")


def print_statistics(solution) -> None:
    from ..console import print_rows

    s = solution.statistics
    rows = [
        ("status", solution.status),
        ("algorithm", f"{s['algorithm']} (planner {s['planner']}, seed {s['seed']})"),
        ("samples", str(s["samples"])),
        ("skeletons", str(s["skeletons"])),
        ("planner calls", str(s["planner_calls"])),
        ("objects made", str(s["objects"])),
        ("time", f"{s['time']:.3f} s (planning {s['search_time']:.3f} s, "
                 f"stream code {s['sample_time']:.3f} s)"),
    ]
    if "motion_queries" in s:
        rows.append(("motion queries", f"{s['motion_queries']} ({s['motion_queries_direct']} straight, "
                                       f"{s['motion_queries_solved']} solved; median "
                                       f"{1000 * s['motion_query_median_s']:.1f} ms, {s['motion_planner']})"))
        rows.append(("collision checks", str(s["collision_checks"])))
    if solution.plan is not None:
        rows.append(("plan length", str(len(solution.plan))))
        rows.append(("plan cost", f"{solution.plan.cost:g}"))
    print_rows(rows)


def _input_files(task) -> dict:
    files = task.files
    inputs = {"domain": files.domain, "stream": files.stream}
    if files.problem is not None:
        inputs["problem"] = files.problem
    if files.code.endswith(".py"):
        inputs["code"] = Path(files.code)
    return inputs


def write_stream_run(path: str, solution, task, inputs: dict | None = None) -> None:
    """The run file: the plan with its values, the input files (`inputs`: as `read_inputs` read
    them when the task was loaded; read now if None), how it was found; for a robot plan also its
    motion (tampcli/record/robot.py) and the scene file."""
    from ..record import write_run

    files = task.files
    inputs = dict(_input_files(task) if inputs is None else inputs)
    stats = dict(solution.statistics)
    metadata = {"seed": stats.pop("seed"), "algorithm": stats.pop("algorithm"),
                "streams": {name: s["calls"] for name, s in solution.streams.items()},
                "stream_statistics": stats}
    if files.code.endswith(".py"):
        metadata["stream_code"] = str(Path(files.code).resolve())
    else:
        metadata["stream_module"] = files.code
    channels = ()
    robot = _robot_record(solution.plan, task)
    if robot is not None:
        channels, scene_file, metadata["robot"] = robot
        if scene_file is not None:
            inputs["scene"] = scene_file
    write_run(path, solution.plan, inputs, metadata, channels=channels)


def _robot_record(plan, task):
    """(channels, the scene file, tamp.robot metadata) of a robot plan planned with a stream
    module's GEOMETRY (tampcli.geometry.streams.GeometricStreams); None for any other plan."""
    module = getattr(task.code, "module", None)
    geometry = getattr(module, "GEOMETRY", None)
    if geometry is None:
        return None
    from ..geometry.execution import ExecutionError, execution, is_robot_plan
    from ..geometry.streams import GeometricStreams

    if not isinstance(geometry, GeometricStreams) or not is_robot_plan(plan):
        return None
    from ..record import InputFile
    from ..record.robot import PERIOD, frames_from_segments, robot_channels

    try:
        segments = execution(plan)
    except ExecutionError as exc:       # the plan is still worth recording; its motion is not
        echo(f"warning: the run file records no robot motion: {exc}", err=True)
        return None
    scene, world = geometry.scene, geometry.world
    with world.saved():                 # the streams' world: later calls must find it as it was
        frames = frames_from_segments(world, segments, PERIOD)
        channels = robot_channels(scene, world, frames, segments=segments)
    scene_file = None
    if scene.path is not None and scene.source is not None:    # the text the plan was made on
        scene_file = InputFile("scene", Path(scene.path).name, scene.source)
    robot = {"name": scene.robot.name, "urdf": scene.robot.urdf, "joints": list(world.joint_names),
             "end_effector": world.link_names[world.ee_link], "period": PERIOD, "frames": len(frames),
             "duration": segments[-1].end_time if segments else 0.0}
    return channels, scene_file, robot
