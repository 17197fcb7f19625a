"""What tamp tells a model: the task as PDDL text, what to answer, and why an answer was refused.

Every prompt shows the domain and problem as tamp writes them (tampcli/lang/writer.py), so what
the model reads is what tamp checks against. Feedback is in words, one finding a line, as
`tamp validate` and `tamp check` print them."""
from __future__ import annotations

import json

from ..lang.writer import write_domain, write_problem

SYSTEM = ("You are the planning assistant of tamp, a task planner. You read PDDL and answer with JSON "
          "only, exactly in the form asked for. tamp checks every answer and tells you what is wrong.")


def task_text(domain, problem, with_goal: bool = True) -> str:
    problem_text = write_problem(problem)
    if not with_goal:
        problem_text = problem_text[:problem_text.rfind("(:goal")].rstrip() + "\n)"
    return f"Domain:\n{write_domain(domain)}\nProblem:\n{problem_text}"


class AnswerError(ValueError):
    """An answer that is not the JSON asked for; the message says where, for the next prompt."""


def answer_document(answer: str):
    """The JSON document of an answer (code fences around it are tolerated): the one reader of
    the model's answers; AnswerError `not valid JSON (where)` when it is none."""
    text = answer.strip()
    if text.startswith("```"):
        text = text.strip("`").split("\n", 1)[-1] if "\n" in text else text.strip("`")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise AnswerError(f"not valid JSON ({exc.msg} at line {exc.lineno} column {exc.colno})") from None


def read_json(answer: str, key: str) -> list:
    """The list under `key` of a JSON answer; AnswerError in words for the next prompt."""
    try:
        document = answer_document(answer)
    except AnswerError as exc:
        raise AnswerError(f"your answer is {exc}; answer with one JSON object of the form asked for, "
                          "nothing else") from None
    if not isinstance(document, dict) or not isinstance(document.get(key), list):
        raise AnswerError(f'your answer must be a JSON object with a list under "{key}"')
    return document[key]
