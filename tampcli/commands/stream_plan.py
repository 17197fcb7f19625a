"""Planning with streams (PDDLStream, tampcli.streams) for `tamp plan`: the result for the
writer (plan_output.py), with the bound values on every step, and for a robot plan its motion in
the run file (robot_run.py).
"""
from __future__ import annotations

from pathlib import Path

from ..streams import task_geometry
from .plan_output import PlanOutput, PlanResult, RunContents


def plan_with_streams(domain: str, problem: str | None, output: PlanOutput, *, algorithm: str | None = None,
                      streams: str | None = None, stream_file: str | None = None, planner: str | None = None,
                      heuristics=(), seed: int | None = None, time_limit: float | None = None,
                      max_samples: int | None = None, tau: float = 1.0, explain: bool = False, strict: bool = False,
                      search_options: dict | None = None, memory_limit: int | None = None,
                      geometry: dict | None = None, sampler_model: str | None = None,
                      anytime: bool = False) -> PlanResult:
    """The time and memory limits hold for the whole run (call this outside
    `tampcli.search.limits`: it sets them itself). `geometry`: the robot options (`motion_planner`,
    `smooth`, `motion_time`, `gui`), for a stream module with GEOMETRY; `sampler_model`: a learned
    sampler model file (tampcli.learn), drawn from first; `anytime`: search on for cheaper plans
    (tampcli/streams/anytime.py), each reported as found (`PlanOutput.improved`)."""
    import time

    from .. import exitcodes
    from ..search.limits import OutOfTime, limits
    from ..streams import DEFAULT_ALGORITHM, load_task, solve_task

    started = time.monotonic()
    try:
        # loading runs the stream module, which may build a pybullet world and load meshes: under
        # the time limit, and not under the memory limit here, which pybullet's C++ would meet with
        # an abort; from the command line both hold inside pybullet too (error_handling.supervise)
        with limits(time_limit):
            task = load_task(domain, problem, stream_file, streams, strict)
            output.keep_inputs(input_files(task))
            configure_geometry(task, geometry or {}, seed or 0)
            robot = task_geometry(task)
            if robot is not None and hasattr(robot, "world"):
                robot.world         # built now: the memory check below sees it, the time limit covers it
    except OutOfTime:
        return PlanResult(None, exitcodes.OUT_OF_TIME, notes=[("no plan: time limit reached while loading", True)])
    short = _memory_short(task, memory_limit)
    if short:
        return PlanResult(None, exitcodes.OUT_OF_MEMORY, notes=[(short, True)])
    output.warnings(task.warnings)
    sampler_source = _sampler_source(task, sampler_model, output.run_file is not None)
    left = None if time_limit is None else max(time_limit - (time.monotonic() - started), 0.001)
    solution = solve_task(task, algorithm=algorithm or DEFAULT_ALGORITHM, planner=planner,
                          heuristics=tuple(heuristics) if heuristics else None, seed=seed or 0,
                          time_limit=left, max_samples=max_samples, tau=tau, search_options=search_options,
                          memory_limit=memory_limit, sampler_source=sampler_source, anytime=anytime,
                          on_plan=lambda plan, better: output.improved(plan, improvement_text(better)))
    geometry_statistics = getattr(task_geometry(task), "statistics", None)
    if callable(geometry_statistics):
        solution.statistics.update(geometry_statistics(solution.plan))
    text = solution.report(explain)
    notes = [(text, solution.plan is None)] if text else []
    s = solution.statistics
    timings = {"total": s["time"], "search": s["search_time"], "streams": s["sample_time"],
               **{k.removesuffix("_time"): v for k, v in s.items() if k.endswith("_time")
                  and k not in ("search_time", "sample_time")}}
    return PlanResult(solution.plan, solution.exit_code, _statistics(solution), notes,
                      lambda: run_contents(solution, task, sampler_source), status=solution.status, planner=s["planner"],
                      counters={k: v for k, v in s.items() if k != "time" and not k.endswith("_time")},
                      timings=timings)


PYBULLET_ROOM = 64 * 2**20     # address space a loaded robot world may still take while planning


def _memory_short(task, memory_limit: int | None) -> str | None:
    """Why the memory limit cannot hold for planning `task`, if it cannot: the loaded task takes
    it already, or (a robot problem) leaves pybullet less than PYBULLET_ROOM, whose C++ would end
    the process on an allocation that fails instead of raising MemoryError."""
    import re

    if memory_limit is None:
        return None
    try:
        with open("/proc/self/status") as f:
            used = int(re.search(r"VmSize:\s*(\d+)", f.read())[1]) * 1024
    except (OSError, TypeError):    # no /proc: nothing to check against
        return None
    robot = task_geometry(task) is not None
    needed = used + (PYBULLET_ROOM if robot else 0)
    if needed <= memory_limit:
        return None
    what = "the loaded task and its robot world take" if robot else "the loaded task takes"
    return (f"no plan: memory limit reached: {what} {used / 2**20:.0f} MiB of address space, and the limit "
            f"is {memory_limit / 2**20:.0f} MiB (give at least {-(-needed // 2**20)}M)")


def write_stream_run(path: str, solution, task) -> None:
    """The run file of a solved stream task, with its input files as they are now."""
    output = PlanOutput(run_file=path)
    output.keep_inputs(input_files(task))
    output.write_run(solution.plan, run_contents(solution, task))


def configure_geometry(task, options: dict, seed: int) -> None:
    """Hand the robot options to the stream module's geometric streams (tampcli.geometry.streams)."""
    asked = {k: v for k, v in options.items() if v not in (None, False)}
    geometry = task_geometry(task)
    if geometry is None or not hasattr(geometry, "configure"):
        if asked:
            _refuse_without_geometry(", ".join("--" + k.replace("_", "-") for k in asked))
        return
    changes = {"seed": seed}
    if "motion_planner" in asked:
        changes["planner"] = asked["motion_planner"]
    if "smooth" in asked:
        changes["smooth"] = asked["smooth"]
    if "motion_time" in asked:
        changes["time_limit"] = asked["motion_time"]
    if "gui" in asked:
        from ..console import display_missing

        missing = display_missing()
        if missing:
            from ..lang.errors import UsageError

            raise UsageError(f"--gui: {missing}; run without --gui, and watch the plan in its run file "
                             "(-o run.mcap, in Foxglove, or `tamp replay run.mcap --render out.gif`)")
        changes["gui"] = True
    geometry.configure(**changes)


def _refuse_without_geometry(flags: str):
    from ..lang.errors import UsageError

    raise UsageError(f"{flags}: only for robot problems, whose stream module has GEOMETRY "
                     "(tampcli.geometry.streams.GeometricStreams); this one has none")


def _statistics(solution) -> list[tuple[str, str]]:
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
    if "plan_hand_path" in s:
        ratio = f" (ratio {s['plan_hand_path_ratio']:.2f})" if "plan_hand_path_ratio" in s else ""
        tilt = (f", max carried tilt {s['plan_max_carried_tilt_deg']:.1f} deg"
                if "plan_max_carried_tilt_deg" in s else "")
        rows.append(("paths", f"joint {s['plan_joint_path']:.2f} rad, hand {s['plan_hand_path']:.2f} m for "
                              f"{s['plan_hand_straight']:.2f} m straight{ratio}{tilt}"))
    if solution.plan is not None:
        rows.append(("plan length", str(len(solution.plan))))
        rows.append(("plan cost", f"{solution.plan.cost:g}"))
    if "anytime" in s:
        costs = " -> ".join(f"{i['cost']:g}" for i in s["anytime"])
        rows.append(("anytime", f"{len(s['anytime'])} plan{'s' * (len(s['anytime']) != 1)}, cost {costs}; "
                                f"ended: {s['anytime_end']}"))
    return rows


def improvement_text(better) -> str:
    """One line per plan of an anytime run, as it is found (tampcli.streams.anytime.Improvement)."""
    return (f"anytime: plan of cost {better.cost:g} ({better.steps} steps) after {better.seconds:.2f} s, "
            f"{better.samples} stream calls")


def input_files(task) -> dict:
    """The files of a stream task by role, for the run file."""
    files = task.files
    inputs = {"domain": files.domain, "stream": files.stream}
    if files.problem is not None:
        inputs["problem"] = files.problem
    if files.code.endswith(".py"):
        inputs["code"] = Path(files.code)
    return inputs


def _sampler_source(task, sampler_model: str | None, recording: bool):
    """The learned samplers (and the log of learnable samples for the run file), or None: the
    streams' own samplers, unlogged."""
    geometry = task_geometry(task)
    if sampler_model is None and not (recording and geometry is not None):
        return None
    if geometry is None:
        _refuse_without_geometry("--sampler")
    from ..learn.sampler_model import load
    from ..learn.sampling import SamplerSource

    return SamplerSource(geometry, load(sampler_model) if sampler_model else None)


def run_contents(solution, task, sampler_source=None) -> RunContents:
    """The run file: the plan with its values, how it was found; for a robot plan also its motion
    (tampcli/record/robot.py), the scene file and the samples learnable streams made (tampcli/learn)."""
    from .robot_run import robot_record

    files = task.files
    stats = dict(solution.statistics)
    metadata = {"seed": stats.pop("seed"), "algorithm": stats.pop("algorithm"),
                "streams": {name: s["calls"] for name, s in solution.streams.items()},
                "stream_statistics": stats}
    if files.code.endswith(".py"):
        metadata["stream_code"] = str(Path(files.code).resolve())
    else:
        metadata["stream_module"] = files.code
    contents = RunContents(metadata)
    geometry = task_geometry(task)
    if geometry is not None:
        robot_record(solution.plan, geometry, contents)
    if sampler_source is not None:
        from ..learn.samples import samples_channel

        contents.channels = (*contents.channels, samples_channel(sampler_source.log, solution.plan))
    return contents
