"""`tamp policy INSTRUCTION --scene SCENE`: Code as Policies, checked (docs/llm.md).

The scene's folder holds its robot problem (domain.pddl, problem.pddl, stream.pddl, streams.py, as
examples/kitchen does): the model writes a policy against the skill API, tamp refuses anything
outside it and feeds the reasons back, runs an accepted policy with its own evaluator in the
scene, validates the plan it made and prints and records it like any robot plan. `--monologue`
(Inner Monologue) and `--saycan` (SayCan) act one checked step at a time instead (tampcli/llm/policy)."""
from __future__ import annotations

from pathlib import Path

import click

from .output_path import OutputPath, refuse_overwriting

PROBLEM_FILES = ("domain.pddl", "problem.pddl", "stream.pddl", "streams.py")
# what `tamp planners` lists of this command: (how it is chosen, what it does)
MODES = [
    ("tamp policy", "Code as Policies: the model writes policy code against the skill API; tamp refuses "
                    "anything outside it (line and reason fed back), runs the rest with its own evaluator"),
    ("tamp policy --monologue", "Inner Monologue: one checked step at a time, each step's outcome (physics "
                                "re-simulated) the next prompt"),
    ("tamp policy --saycan", "SayCan on a robot problem: the next skill by the model's score x the streams' "
                             "success rate for it"),
]


def model_options(f):
    """tamp plan's model options (commands/llm_options.py) but --goal: a policy's instruction is its argument."""
    from .llm_options import OPTIONS

    def probe():
        pass

    for option in reversed(OPTIONS):     # as a decorator stack applies them
        option(probe)
    f.__click_params__ = [*getattr(f, "__click_params__", ()), *(p for p in probe.__click_params__ if p.name != "goal")]
    return f


@click.command("policy")
@click.argument("instruction")
@click.option("--scene", required=True, type=click.Path(exists=True, dir_okay=False), metavar="SCENE.json",
              help="The scene; its folder holds the robot problem (domain.pddl, problem.pddl, stream.pddl, streams.py).")
@click.option("-o", "--output", "run_file", type=OutputPath(), default=None, metavar="RUN.mcap",
              help="Also write a run file (the plan, the motion, the policy, the model's exchanges) for "
                   "`tamp validate` and `tamp replay`.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the geometric samplers.")
@click.option("--explain", is_flag=True, default=False, help="Print every round's policy and what tamp said about it.")
@click.option("--monologue", is_flag=True, default=False,
              help="Inner Monologue: the model acts one step at a time and hears each step's outcome "
                   "(refused, failed, undone by physics, done) before the next.")
@click.option("--saycan", is_flag=True, default=False,
              help="SayCan: each step, the next skill (grasp an object, place the held one on a surface, done) "
                   "maximising the model's usefulness score x the streams' success rate for it.")
@click.option("--steps", type=click.IntRange(min=1), default=None, metavar="N",
              help="--monologue, --saycan: steps asked for before giving up (default 12).")
@click.option("--physics/--no-physics", default=True, show_default=True,
              help="--monologue: re-simulate every step with physics and undo one that fails.")
@model_options
def command(instruction, scene, run_file, seed, explain, monologue, saycan, steps, physics, **model) -> int:
    """Ask a language model for a policy doing INSTRUCTION in SCENE; run it only if it keeps to the skill API.

    \b
    Examples:
      tamp policy "put the cup on the counter" --scene examples/kitchen/scene.json -o run.mcap
      tamp validate run.mcap
    """
    from .plan_output import PlanOutput

    # before the robot problem is loaded and the model made: a wrong combination costs neither
    if monologue and saycan:
        raise click.UsageError("--monologue and --saycan are two ways of acting step by step: choose one")
    if (steps is not None and not (monologue or saycan)) or (not physics and not monologue):
        raise click.UsageError("--steps is for --monologue and --saycan, --no-physics for --monologue")
    folder = Path(scene).resolve().parent
    files = [folder / name for name in PROBLEM_FILES]
    refuse_overwriting({"-o": run_file}, [scene, *files])
    task = _load(scene, files, seed)
    from .llm_options import LLMSession

    session = LLMSession(**{name.removeprefix("llm_"): value for name, value in model.items()})
    model = session.chat()
    choices = []
    if monologue:
        from ..llm.policy.monologue import MAX_STEPS, act, physics_failures

        outcome = act(model, instruction, task, steps or MAX_STEPS, seed, physics_failures if physics else None)
    elif saycan:
        from ..llm.policy.saycan_scene import MAX_STEPS, saycan_in_scene

        outcome, choices = saycan_in_scene(model, instruction, task, steps or MAX_STEPS, seed)
    else:
        from ..llm.policy.loop import write_policy

        outcome = write_policy(model, instruction, task, session.rounds, seed)
    output = PlanOutput(run_file=run_file)
    output.keep_inputs({"domain": files[0], "stream": files[2], "code": files[3]})
    mode = "monologue" if monologue else "saycan" if saycan else "policy"
    return output.write(policy_result(outcome, task, model, explain, seed, mode, choices, session.rows()))


def _load(scene: str, files: list[Path], seed: int):
    from ..lang.errors import UsageError
    from ..streams import load_task, task_geometry
    from .stream_plan import configure_geometry

    missing = [f.name for f in files if not f.is_file()]
    if missing:
        raise UsageError(f"{scene}: a policy runs in the scene's robot problem, and {files[0].parent} has no "
                         f"{', '.join(missing)} (examples/kitchen has them all)")
    task = load_task(files[0], files[1], files[2], str(files[3]))
    geometry = task_geometry(task)
    if geometry is None or Path(geometry.scene.path or "").resolve() != Path(scene).resolve():
        raise UsageError(f"{files[3]}: its GEOMETRY is not the streams of {scene} "
                         "(GeometricStreams.next_to(__file__), as in examples/kitchen/streams.py)")
    configure_geometry(task, {}, seed)
    return task


def policy_result(outcome, task, model, explain: bool, seed: int = 0, mode: str = "policy", choices=(),
                  model_rows=(), no_plan: tuple[str, int] | None = None):
    """The writer's PlanResult: the plan and what the rounds came to; the run file's contents.
    `no_plan`: why there is none and the exit code, where the caller knows better than the mode."""
    from .. import exitcodes
    from .plan_output import PlanResult, RunContents
    from .robot_run import robot_record

    what = "round" if mode == "policy" else "step"
    notes = [(choice.render(), True) for choice in choices] if explain else []
    for number, round_ in enumerate(outcome.rounds, 1):
        if explain and mode != "saycan":
            notes.append((f"{what} {number}: the model's {'policy' if mode == 'policy' else 'step'}:\n"
                          f"{_numbered(round_.code)}", True))
        if round_.refusals:
            reasons = "\n".join("  " + r.render() for r in round_.refusals)
            notes.append((f"{what} {number}: refused:\n{reasons}", True))
        elif round_.failure:
            notes.append((f"{what} {number}: ran, and stopped at {round_.failure}", True))
        elif round_.code is None:
            notes.append((f"{what} {number}: the answer held nothing to run", True))
    if outcome.plan is None and no_plan is None:
        why = {"policy": f"none of the model's {len(outcome.rounds)} policies kept to the skill API and ran to the "
                         "end (--llm-rounds; --explain shows them)",
               "monologue": f"the model did not carry the instruction out (say done) in {len(outcome.rounds)} "
                            "steps (--steps)",
               "saycan": "the steps chosen did not end with (done) within --steps, or the best one could not be "
                         "done (--explain shows the scores)"}[mode]
        no_plan = why, exitcodes.MODEL_REJECTED
    if outcome.plan is None:
        why, code = no_plan
        notes.append((f"no plan: {why}", True))
        return PlanResult(None, code, notes=notes, exchanges=tuple(model.exchanges))
    done = f"policy accepted in round {len(outcome.rounds)}" if mode == "policy" else f"done after {len(outcome.rounds)} steps"
    notes.append((f"{done}; tamp's validator: {outcome.validation.render().splitlines()[0]}", True))
    notes.extend((f"the policy said: {m}", True) for m in outcome.messages)
    statistics = [("instruction", outcome.instruction), ("rounds", str(len(outcome.rounds))),
                  ("plan length", str(len(outcome.plan))), ("plan cost", f"{outcome.plan.cost:g}"), *model_rows]

    def contents() -> RunContents:
        from ..record import InputFile

        run = RunContents({"algorithm": mode, "seed": seed, "instruction": outcome.instruction,
                           "llm": {"model": ", ".join(sorted({e.model for e in model.exchanges})),
                                   "requests": len(model.exchanges), "rounds": len(outcome.rounds)}})
        run.inputs["problem"] = InputFile("problem", "problem.pddl", outcome.problem_text)
        run.inputs["policy"] = InputFile("policy", "policy.py", outcome.code)
        robot_record(outcome.plan, task.code.module.GEOMETRY, run)
        return run

    return PlanResult(outcome.plan, exitcodes.SUCCESS, statistics, notes, contents, exchanges=tuple(model.exchanges))


def _numbered(code: str | None) -> str:
    if code is None:
        return "  (none)"
    return "\n".join(f"  {n:>3}  {line}" for n, line in enumerate(code.splitlines(), 1))
