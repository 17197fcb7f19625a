"""Code as Policies, checked: the model writes a policy for an English instruction, tamp refuses
anything outside the skill API (checker.py), runs what it accepts in the scene without Python's
exec (interpreter.py, scene_skills.py), validates the plan that came out, and feeds every refusal
or failure back in words for up to `rounds` rounds."""
from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

from ..chat import ChatModel, Conversation
from ..prompts import AnswerError, answer_document
from .checker import Refusal, SceneNames, check_policy
from .interpreter import Interpreter, PolicyFailure
from .scene_skills import SceneSkills
from .skills import RULES, api_text

SCHEMA = {"type": "object", "properties": {"code": {"type": "string"}}, "required": ["code"],
          "additionalProperties": False}
FENCE = re.compile(r"```(?:python|py)?\s*\n(.*?)```", re.DOTALL)


@dataclass
class Round:
    code: str | None                                    # the proposal (None: the answer held no code)
    refusals: list[Refusal] = field(default_factory=list)
    failure: str | None = None                          # where running it stopped, and why

    @property
    def accepted(self) -> bool:
        return self.code is not None and not self.refusals and self.failure is None


@dataclass
class PolicyOutcome:
    """What the loop found: the last round's plan when it ran to the end and validated."""
    instruction: str
    rounds: list[Round]
    plan: object = None                 # tampcli.plan.Plan
    task: object = None                 # the task the plan was validated on: its goal is what the policy did
    problem_text: str | None = None     # that task's problem, as the run file stores it
    validation: object = None           # tampcli.streams.validation.StreamValidation
    messages: list[str] = field(default_factory=list)     # what the policy said (say())
    transcript: str | None = None       # Inner Monologue: the steps that were done, one after the other

    @property
    def code(self) -> str | None:
        """The policy the plan came from (the run file records it)."""
        if self.transcript is not None:
            return self.transcript
        return self.rounds[-1].code if self.rounds else None


def system_prompt() -> str:
    return ("You write Python policies for a robot arm in a simulated scene. A policy calls only these "
            f"functions:\n{api_text()}\n\n{RULES}\n\nAnswer with JSON {{\"code\": \"...\"}}: the whole policy.")


def scene_text(skills: SceneSkills) -> str:
    where = ", ".join(f"{obj} ({skills.where(obj)})" for obj in skills.skill_objects())
    return f"Objects: {where}. Surfaces: {', '.join(skills.skill_surfaces())}."


def answer_code(text: str) -> str | None:
    """The policy in an answer: the schema's "code", else a fenced block, else the text itself."""
    try:
        document = answer_document(text)
    except AnswerError:
        fenced = FENCE.search(text)
        return fenced.group(1) if fenced else (text if text.strip() else None)
    code = document.get("code") if isinstance(document, dict) else None
    return code if isinstance(code, str) and code.strip() else None


def feedback(round_: Round) -> str:
    if round_.code is None:
        return 'The answer held no policy: answer with JSON {"code": "..."}, the whole policy.'
    if round_.refusals:
        lines = "\n".join(r.render() for r in round_.refusals)
        return f"tamp refused the policy:\n{lines}\nWrite the whole policy again, calling only the skills."
    return (f"tamp ran the policy in the simulator and it stopped at {round_.failure}\nNothing was executed "
            "on the robot. Write the whole policy again.")


def write_policy(model: ChatModel, instruction: str, task, rounds: int = 3, seed: int = 0) -> PolicyOutcome:
    """Ask `model` for a policy doing `instruction` in `task`'s scene (a loaded robot stream task)
    until one runs and validates, at most `rounds` times."""
    outcome = PolicyOutcome(instruction, [])
    first = SceneSkills(task, seed)
    names = SceneNames(tuple(first.skill_objects()), tuple(first.skill_surfaces()))
    chat = Conversation(system_prompt())
    chat.user(f"{scene_text(first)}\nInstruction: {instruction}")
    for number in range(rounds):
        answer = model.ask(chat.as_sent(), SCHEMA, "policy").answer
        chat.assistant(answer)
        round_ = Round(answer_code(answer))
        outcome.rounds.append(round_)
        if round_.code is not None:
            tree, round_.refusals = check_policy(round_.code, names)
            if tree is not None:
                _run(tree, task, seed + number, round_, outcome)
        if round_.accepted:
            return outcome
        chat.user(feedback(round_))
    return outcome


def _run(tree, task, seed: int, round_: Round, outcome: PolicyOutcome) -> None:
    """Run an accepted policy in a fresh copy of the scene's state; validate the plan it made."""
    skills = SceneSkills(task, seed)
    try:
        Interpreter(skills).run(tree)
    except PolicyFailure as exc:
        round_.failure = str(exc)
        return
    plan = skills.plan()
    checked, text, validation, failure = validated(task, plan, skills.placed)
    if failure:
        round_.failure = f"the end: {failure}"
        return
    outcome.plan, outcome.task, outcome.problem_text = plan, checked, text
    outcome.validation, outcome.messages = validation, skills.messages


def validated(task, plan, placed: dict[str, str] | None = None):
    """(the task checked against, its problem text, the stream validation, why the plan fails or
    None): tamp validate's two checks, the plan's steps and certified facts against `task` with the
    goal the policy reached (`placed`; None: the task's own goal), then its motions walked again in
    a fresh world of the scene."""
    from ...streams.validation import validate_plan
    from ...validate.geometry import validate_geometry

    if placed is None:
        checked, text = task, task.sources[str(task.files.problem)]
    else:
        checked, text = goal_task(task, placed)
    validation = validate_plan(checked, plan)
    if not validation.valid:
        return checked, text, validation, f"tamp's validator rejects the plan: {validation.failure}"
    geometry = validate_geometry(task.code.module.GEOMETRY.scene, plan)
    if not geometry.valid:
        return checked, text, validation, f"tamp validate's geometry check fails: {geometry.failures[0].message}"
    return checked, text, validation, None


def goal_task(task, placed: dict[str, str]):
    """`task` with the goal the policy reached: each object it set down on the surface it chose.
    The validator then checks that every step was possible and that those objects are there."""
    from ...lang.canonical import write
    from ...lang.model import And, Atom
    from ...streams.loading import load_texts

    goal = And(tuple(Atom("on", (obj, surface)) for obj, surface in sorted(placed.items())))
    text = write(replace(task.problem, goal=goal))
    texts = {role: (str(path), task.sources[str(path)]) for role, path in (("domain", task.files.domain),
                                                                          ("stream", task.files.stream))}
    texts["problem"] = ("problem.pddl", text)
    return load_texts(texts, task.code.module, task.files), text

