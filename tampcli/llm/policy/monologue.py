"""Inner Monologue (Huang et al. 2022), checked: the model acts one step at a time in the scene,
and after each step hears what happened, in words, before it proposes the next.

Each answer is a short piece of policy code (usually one skill call) or "done". tamp checks it
like any policy (checker.py), runs it with the same evaluator and skills (the variables and the
scene carry over from step to step), then re-simulates the plan so far with physics (the replay
engine, tampcli.replay.simulation): a step whose motion makes an object fall, tip over or land
away from its place is undone, and the model is told why. The outcome of every step (refused with
the line and the reason, a skill that failed and why, undone by physics, or done and where every
object now is) is the next prompt."""
from __future__ import annotations

from typing import Callable

from ..chat import ChatModel, Conversation
from ..prompts import AnswerError, answer_document
from .checker import SceneNames, check_policy
from .interpreter import Interpreter, PolicyFailure
from .loop import PolicyOutcome, Round, answer_code, scene_text, validated
from .scene_skills import SceneSkills
from .skills import RULES, api_text

MAX_STEPS = 12          # requests before tamp stops asking

SCHEMA = {"type": "object", "properties": {"code": {"type": "string"}, "done": {"type": "boolean"}},
          "required": ["code", "done"], "additionalProperties": False}


def system_prompt() -> str:
    return ("You control a robot arm in a simulated scene, one step at a time. A step calls these "
            f"functions:\n{api_text()}\n\n{RULES}\n\nAnswer with JSON {{\"code\": \"...\", \"done\": false}}: "
            "the next step only (usually one call). After each step you are told what happened. When the "
            'instruction is carried out, answer {"code": "", "done": true}.')


def physics_failures(task, plan, after_step: int) -> list[str]:
    """What went wrong physically in the steps after `after_step`, re-simulating the whole plan."""
    from ...geometry.execution import execution
    from ...replay.simulation import simulate

    simulation = simulate(task.code.module.GEOMETRY.scene, execution(plan))
    return [e.detail for e in simulation.events if e.failure and (e.step is None or e.step > after_step)]


def act(model: ChatModel, instruction: str, task, steps: int = MAX_STEPS, seed: int = 0,
        physics: Callable | None = physics_failures) -> PolicyOutcome:
    """Step by step until the model says done (then the plan is validated) or `steps` requests;
    `physics(task, plan, after_step)`: the failures a re-simulation finds (None: none checked)."""
    skills = SceneSkills(task, seed)
    names = SceneNames(tuple(skills.skill_objects()), tuple(skills.skill_surfaces()))
    interpreter = Interpreter(skills)
    outcome = PolicyOutcome(instruction, [])
    executed: list[str] = []
    chat = Conversation(system_prompt())
    chat.user(f"{scene_text(skills)}\nInstruction: {instruction}")
    for _ in range(steps):
        answer = model.ask(chat.as_sent(), SCHEMA, "step").answer
        chat.assistant(answer)
        code = answer_code(answer)
        if _done(answer):
            return _finish(outcome, task, skills, executed)
        round_ = Round(code)
        outcome.rounds.append(round_)
        if code is None:
            chat.user('The answer held no step: answer with JSON {"code": "...", "done": false}, or done.')
            continue
        tree, round_.refusals = check_policy(code, names)
        if round_.refusals:
            lines = "\n".join(r.render() for r in round_.refusals)
            chat.user(f"tamp refused the step, nothing was done:\n{lines}\n{scene_text(skills)}")
            continue
        before, steps_before = skills.snapshot(), len(skills.steps)
        variables = dict(interpreter.variables)
        try:
            interpreter.run(tree)
        except PolicyFailure as exc:
            round_.failure = str(exc)
            chat.user(f"The step stopped at {exc}\n{scene_text(skills)}")
            continue
        failures = physics(task, skills.plan(), steps_before) if physics and len(skills.steps) > steps_before else []
        if failures:
            skills.restore(before)
            interpreter.variables = variables
            round_.failure = "in the physics simulation: " + "; ".join(failures)
            chat.user(f"The step failed in the physics simulation ({'; '.join(failures)}) and was undone.\n"
                      f"{scene_text(skills)}")
            continue
        executed.append(code.rstrip("\n"))
        said = "".join(f"\nThe step said: {m}" for m in skills.messages[len(outcome.messages):])
        outcome.messages = list(skills.messages)
        chat.user(f"Done: {code.strip()}{said}\n{scene_text(skills)}")
    return outcome


def _done(answer: str) -> bool:
    try:
        document = answer_document(answer)
    except AnswerError:
        return answer.strip().lower().strip(".") == "done"
    return isinstance(document, dict) and document.get("done") is True and not str(document.get("code", "")).strip()


def _finish(outcome: PolicyOutcome, task, skills: SceneSkills, executed: list[str]) -> PolicyOutcome:
    plan = skills.plan()
    checked, text, validation, failure = validated(task, plan, skills.placed)
    transcript = "".join(line + "\n" for line in executed)     # the policy the run records
    if failure:
        outcome.rounds.append(Round(transcript, failure=f"the end: {failure}"))
        return outcome
    outcome.plan, outcome.task, outcome.problem_text, outcome.validation = plan, checked, text, validation
    outcome.transcript = transcript
    return outcome
