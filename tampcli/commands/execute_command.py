"""`tamp execute DOMAIN PROBLEM` (or `tamp execute RUN.mcap --streams FILE.py`): run a robot plan in physics under noise, monitor, replan
(tampcli/execute, docs/execute.md)."""
from __future__ import annotations

import click

from .. import exitcodes
from ..execute.executor import DEFAULT_MAX_REPLANS
from ..execute.strategies import DEFAULT_STRATEGY, STRATEGIES
from ..streams.algorithms import ALGORITHMS
from .limit_options import Seconds
from .output_path import OutputPath, refuse_overwriting

HELP = f"""Execute a robot plan in pybullet with physics, under noise, monitoring every step and
replanning from what the robot sees.

The robot sees object poses through --pose-noise; as the hand closes, the object settles in it
per --grasp-noise; a grasp fails with probability --slip; with --disturb someone moves an object
once, at a random step. After each step the monitor compares what should hold (the step's
effects, the objects where they should be, the grasp holding) with what the simulator shows;
--strategy decides when to replan from the state as seen, with the same planner and options,
up to --max-replans times. A trial succeeds when the goal holds in the simulator at the end and
every object stands upright on a surface.

A run file (`tamp plan -o`) is executed with its own domain, problem and stream file, its plan
first; name the stream code to replan with: --streams FILE.py (a run file never decides what
code runs).

\b
Strategies:
{chr(10).join(f"  {s.name:<21} {s.summary}" for s in STRATEGIES.values())}

\b
Examples:
  tamp execute examples/kitchen/domain.pddl examples/kitchen/problem.pddl --pose-noise 0.01 --slip 0.1
  tamp execute examples/blocked/domain.pddl examples/blocked/problem.pddl --disturb --trials 20 --json
  tamp execute examples/kitchen/domain.pddl examples/kitchen/problem.pddl --strategy open-loop -o run.mcap
  tamp execute plan.mcap --streams examples/kitchen/streams.py --pose-noise 0.005

\b
Exit codes: {exitcodes.SUCCESS} every trial succeeded; {exitcodes.PLAN_INVALID} a trial failed; {exitcodes.USAGE_ERROR} bad command line
(or not a robot problem); {exitcodes.INPUT_ERROR} an input file does not read.
"""


class Sigma(click.ParamType):
    """`M` or `M,RAD`: a standard deviation in metres, and one in radians (default 0)."""
    name = "M[,RAD]"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        parts = str(value).split(",")
        try:
            numbers = tuple(float(p) for p in parts)
        except ValueError:
            self.fail(f"{value!r}: give metres, or metres,radians (e.g. 0.01 or 0.01,0.05)", param, ctx)
        if len(numbers) > 2 or any(not n >= 0 for n in numbers):
            self.fail(f"{value!r}: one or two non-negative numbers: metres[,radians]", param, ctx)
        return (numbers[0], numbers[1] if len(numbers) > 1 else 0.0)


@click.command("execute", help=HELP)
@click.argument("domain", type=click.Path(exists=True, dir_okay=False))
@click.argument("problem", type=click.Path(exists=True, dir_okay=False), required=False)
@click.option("--pose-noise", type=Sigma(), default="0", help="Sigma of the observed poses: metres (x, y)[,radians (yaw)].")
@click.option("--grasp-noise", type=Sigma(), default="0", help="Sigma of where the object sits in the hand: metres[,radians].")
@click.option("--look-noise", type=Sigma(), default=None, help="Sigma of a closer look (resense, or the domain's "
              "look action): metres[,radians] (default a fifth of --pose-noise).")
@click.option("--slip", type=click.FloatRange(0, 1), default=0.0, metavar="P", help="Probability that a grasp fails.")
@click.option("--disturb", is_flag=True, help="Someone moves an object once per trial, at a random step.")
@click.option("--strategy", type=click.Choice(list(STRATEGIES)), default=DEFAULT_STRATEGY, help="When to replan.")
@click.option("--max-replans", type=click.IntRange(min=0), default=DEFAULT_MAX_REPLANS, help="Replans per trial at most.")
@click.option("--seed", type=int, default=0, help="The first trial's seed (trial k: seed + k): noise and planning.")
@click.option("--trials", type=click.IntRange(min=1), default=1, metavar="N", help="Trials to run.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document: trials, successes, replans and seconds per trial.")
@click.option("-o", "--output", "run_file", type=OutputPath(), default=None, metavar="RUN.mcap",
              help="Write the first trial's run file: the executed motion (and under /sim the simulated one), "
                   "every observation, divergence and replan on /execution.")
@click.option("--algorithm", type=click.Choice(sorted(ALGORITHMS)), default=None, help="The stream algorithm (default focused).")
@click.option("-p", "--planner", default=None, metavar="NAME", help="The symbolic planner under the streams (as `tamp plan`).")
@click.option("--time-limit", type=Seconds(), default=60.0, metavar="SECONDS", help="CPU-time limit of each planner call (this process's CPU seconds, so a busy machine plans as far).")
@click.option("--max-samples", type=click.IntRange(min=1), default=None, metavar="N", help="Stream calls per planner call at most.")
@click.option("--streams", default=None, type=click.Path(exists=True, dir_okay=False), metavar="FILE.py",
              help="With a run file: the stream code to replan with (a run file never decides what code runs).")
@click.option("--motion-planner", default=None, metavar="NAME", help="The motion streams' planner (as `tamp plan`).")
def command(domain, problem, pose_noise, grasp_noise, look_noise, slip, disturb, strategy, max_replans, seed, trials, as_json,
            run_file, algorithm, planner, time_limit, max_samples, streams, motion_planner) -> int:
    import json

    from ..console import echo
    from ..execute.executor import ExecuteOptions, Executor
    from ..execute.noise import NoiseModel
    from ..lang.errors import UsageError
    from ..record import read_inputs
    from ..streams import load_task, task_geometry
    from .plan_command import plan_input_files
    from .validate_command import looks_like_run
    from .plan_output import write_execution_run
    from .robot_run import scene_input
    from .stream_plan import configure_geometry, input_files

    refuse_overwriting({"-o": run_file}, [f for f in plan_input_files(domain, problem, streams, None) if f is not None])
    recorded = None
    if looks_like_run(domain):
        if problem is not None:
            raise UsageError(f"{problem}: give a run file alone, or a domain and a problem")
        task, recorded, attached = _task_of_run(domain, streams)
    elif problem is None:
        raise UsageError("give a domain and a problem, or a run file (tamp plan -o)")
    else:
        task = load_task(domain, problem, streams=streams)
    geometry = task_geometry(task)
    if geometry is None or not hasattr(geometry, "scene"):
        raise UsageError(f"{domain}: tamp execute runs robot problems, whose stream module has GEOMETRY "
                         "(tampcli.geometry.streams.GeometricStreams); this one has none")
    if len(geometry.scene.robots) > 1:    # its session, monitor and replanning follow one hand
        raise UsageError(f"{domain}: tamp execute runs plans of one robot; this scene has "
                         f"{len(geometry.scene.robots)} ({', '.join(r.name for r in geometry.scene.robots)}): "
                         "check their plans with tamp validate and tamp replay")
    configure_geometry(task, {"motion_planner": motion_planner}, seed)
    noise = NoiseModel(pose_noise[0], pose_noise[1], grasp_noise[0], grasp_noise[1], slip, disturb,
                       *(look_noise or (None, None)))
    options = {k: v for k, v in dict(algorithm=algorithm, planner=planner, time_limit=time_limit,
                                     max_samples=max_samples).items() if v is not None}
    inputs = {}
    if run_file is not None:    # as planned on, should they change
        inputs = read_inputs(attached if recorded is not None else input_files(task))
    if geometry.scene.source is not None:
        inputs["scene"] = scene_input(geometry.scene)
    executor = Executor(task, ExecuteOptions(strategy, max_replans, noise, options, recorded))
    results = []
    for k in range(trials):
        trial = executor.trial(seed + k)
        results.append(trial)
        if k == 0 and run_file is not None:
            write_execution_run(run_file, trial, geometry.scene, inputs, {
                "strategy": strategy, "noise": noise.to_json(), "max_replans": max_replans, "planner": options})
        if not as_json:
            verdict = "success" if trial.success else "FAILED"
            echo(f"trial {k + 1} (seed {trial.seed}): {verdict}: {trial.outcome}; {len(trial.executed)} steps, "
                 f"{len(trial.replans)} replans, {trial.seconds:.2f} s")
            for d in trial.divergences:
                echo(f"  step {d.step}: {d.kind}: {d.reason}")
    successes = sum(t.success for t in results)
    if as_json:
        echo(json.dumps({"trials": trials, "successes": successes, "strategy": strategy, "noise": noise.to_json(),
                         "replans": [len(t.replans) for t in results], "seconds": [round(t.seconds, 3) for t in results],
                         "results": [t.to_json() for t in results]}, indent=2))
    else:
        echo(f"{successes}/{trials} trials succeeded ({strategy})")
    return exitcodes.SUCCESS if successes == trials else exitcodes.PLAN_INVALID


def _task_of_run(path: str, streams: str | None):
    """The stream task of a run file (its own domain, problem and stream file, bound to the
    stream code the user names) and its plan, to execute first."""
    from ..lang.errors import UsageError
    from ..record import read_run
    from ..streams.loading import load_texts
    from ..streams.stream_code import load_module
    from ..streams.validation import attached_texts

    run = read_run(path)
    missing = [role for role in ("domain", "problem", "stream") if role not in run.inputs]
    if missing:
        raise UsageError(f"{path}: not a stream run (it attaches no {', '.join(missing)} file)")
    if streams is None:
        raise UsageError(f"{path}: name the stream code to replan with (--streams FILE.py): a run file never "
                         "decides what code runs")
    task = load_texts(attached_texts(run), load_module(streams))
    return task, run.plan, {**run.inputs, "code": streams}
