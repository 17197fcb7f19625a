"""The `saycan` planner (Ahn et al. 2022): step by step, the next action is the argmax of the
model's usefulness score times the action's affordance, until the goal holds or a step limit.

    outcome = plan_with_saycan(domain, problem, task, chat, fallback="lama-first")

At each step the candidates are the ground actions that apply in the state reached (the
affordance: 1 for an applicable action; an action the model names that does not apply, or does
not exist, has none and is never executed). More than `candidates` of them: those whose successor
h_FF rates closest to the goal are listed. One request per step asks the model to score each
listed candidate from 0 to 1 (a schema of the candidates' names); tamp multiplies, takes the
argmax (ties: the order listed) and applies it. The plan is validated by tamp before it is
returned; without the goal reached, `fallback` (a planner name) continues by search from where
the steps end, or from the start (tampcli.llm.planner.repair)."""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

from ..plan import grounded_plan
from ..search.result import SearchResult, Statistics, Status
from ..validate import validate_plan
from .chat import ChatModel, Conversation, Exchange
from .prompts import SYSTEM, answer_document, task_text

MAX_STEPS = 100         # steps taken before saycan gives up (or hands over to its fallback)
MAX_CANDIDATES = 20     # candidates listed in one request
SHOWN = 5               # candidates per step that --explain prints


@dataclass(frozen=True)
class Candidate:
    label: str                  # "(pick-up a)"
    usefulness: float           # the model's score, 0..1 (0 when it gave none)
    affordance: float           # 0..1: can it be done now

    @property
    def score(self) -> float:
        return self.usefulness * self.affordance


@dataclass
class StepChoice:
    step: int
    candidates: list[Candidate]              # as listed, with their scores
    chosen: str
    ignored: list[str] = field(default_factory=list)    # what the model named that could not be done, and why
    unread: str | None = None                # why the answer could not be read (all usefulness 0 then)

    def render(self) -> str:
        ranked = sorted(self.candidates, key=lambda c: -c.score)[:SHOWN]
        rows = ", ".join(f"{c.label} {c.usefulness:.2f}x{c.affordance:g}={c.score:.2f}" for c in ranked)
        lines = [f"saycan step {self.step}: {self.chosen}   (of {len(self.candidates)}: {rows})"]
        lines += [f"  ignored: {text}" for text in self.ignored]
        if self.unread:
            lines.append(f"  the answer could not be read: {self.unread}")
        return "\n".join(lines)


@dataclass
class SayCanOutcome:
    result: SearchResult
    choices: list[StepChoice]
    reached: bool                            # the model's steps reached the goal
    finished_by: str                         # "model", "repair" (steps + search) or "fallback" (search alone)
    exchanges: list[Exchange] = field(default_factory=list)


def scores_schema(labels: list[str]) -> dict:
    """At most one score per candidate: a small model repeats a candidate until its token limit,
    and the cap makes the grammar close the list."""
    item = {"type": "object", "properties": {"action": {"type": "string", "enum": labels},
                                             "score": {"type": "number"}},
            "required": ["action", "score"], "additionalProperties": False}
    scores = {"type": "array", "items": item, "maxItems": len(labels)}
    return {"type": "object", "properties": {"scores": scores}, "required": ["scores"], "additionalProperties": False}


def step_request(intro: str, task, state: int, taken: list[str], labels: list[str]) -> str:
    done = "\n".join(f"{i}. {label}" for i, label in enumerate(taken, 1)) or "none yet"
    facts = " ".join(task.state_facts(state))
    listed = "\n".join(f"- {label}" for label in labels)
    return (f"{intro}\nSteps taken so far:\n{done}\nThe state now: {facts}\n"
            f"The actions that can be done now:\n{listed}\n"
            "Score how useful each of them is as the next step toward the goal, from 0 (useless) to 1 "
            '(the right next step), as JSON: {"scores": [{"action": "(name arg ...)", "score": S}, ...]}.')


def read_scores(answer: str) -> dict[str, float]:
    """Label (spaces and case as tamp writes them) -> score clipped to 0..1; ValueError in words."""
    document = answer_document(answer)      # an AnswerError is a ValueError
    items = document.get("scores") if isinstance(document, dict) else None
    if not isinstance(items, list):
        raise ValueError('no list under "scores"')
    out = {}
    for item in items:
        if isinstance(item, dict) and isinstance(item.get("action"), str) and isinstance(item.get("score"), (int, float)):
            label = "(" + " ".join(item["action"].strip().strip("()").lower().split()) + ")"
            out[label] = min(max(float(item["score"]), 0.0), 1.0)
    return out


def plan_with_saycan(domain, problem, task, chat: ChatModel, *, steps: int = MAX_STEPS,
                     candidates: int = MAX_CANDIDATES, fallback: str | None = None, search_options: dict | None = None,
                     affordance: Callable[[int, int], float] | None = None) -> SayCanOutcome:
    """`affordance(state, action id)`: how likely the action succeeds there, 0..1 (default 1:
    applicable is feasible; a robot problem's would be its streams' success rate)."""
    from ..search.successors import SuccessorGenerator

    first = len(chat.exchanges)
    applicable = SuccessorGenerator(task).applicable
    by_label = {f"({' '.join((a.name, *a.args))})": i for i, a in enumerate(task.actions)}
    ranking = _Ranking(task)
    intro = task_text(domain, problem)
    state, plan, taken, choices = task.init, [], [], []
    while not task.is_goal(state) and len(plan) < steps:
        ids = ranking.best(state, applicable(state), candidates)
        if not ids:
            break
        labels = [_label(task, a) for a in ids]
        chat_text = Conversation(SYSTEM)
        chat_text.user(step_request(intro, task, state, taken, labels))
        exchange = chat.ask(chat_text.as_sent(), scores_schema(labels), "choice")
        choice = choose(exchange.answer, ids, labels, state, by_label, affordance, len(plan) + 1)
        choices.append(choice)
        a = ids[labels.index(choice.chosen)]
        state = task.successor(state, task.actions[a])
        plan.append(a)
        taken.append(choice.chosen)
    reached = task.is_goal(state)
    exchanges = chat.exchanges[first:]
    stats = Statistics()
    stats.expanded = len(choices)                                       # states a step was chosen in
    stats.generated = sum(len(choice.candidates) for choice in choices)   # candidates scored
    how = "model"
    if not reached:
        if fallback is None:
            message = f"saycan did not reach the goal in {len(plan)} steps"
            return SayCanOutcome(SearchResult(Status.INCOMPLETE, statistics=stats, message=message), choices,
                                 False, how, exchanges)
        from .planner import repair

        start = time.perf_counter()
        plan, how = repair(task, plan, fallback, dict(search_options or {}), stats)
        stats.search_time = time.perf_counter() - start
        if plan is None:
            return SayCanOutcome(SearchResult(Status.UNSOLVABLE, statistics=stats), choices, False, "fallback",
                                 exchanges)

    report = validate_plan(domain, problem, grounded_plan(task, plan))
    if not report.valid:            # tamp's own grounding and validator disagree: never return such a plan
        message = "saycan's plan failed tamp's validator: " + "; ".join(f.render() for f in report.failures)
        return SayCanOutcome(SearchResult(Status.INCOMPLETE, statistics=stats, message=message), choices,
                             reached, how, exchanges)
    result = SearchResult(Status.SOLVED, plan, sum(task.actions[a].cost for a in plan), statistics=stats)
    return SayCanOutcome(result, choices, reached, how, exchanges)


def _label(task, a: int) -> str:
    action = task.actions[a]
    return f"({' '.join((action.name, *action.args))})"


def choose(answer: str, ids, labels, state, by_label, affordance, step: int) -> StepChoice:
    """The argmax of usefulness x affordance over the listed candidates (ties: the first listed)."""
    unread = None
    try:
        scores = read_scores(answer)
    except ValueError as exc:
        scores, unread = {}, str(exc)
    listed = set(labels)
    ignored = [f"{label} ({score:.2f}): " + ("it does not apply in this state" if label in by_label
                                             else "the task has no such action")
               for label, score in scores.items() if label not in listed]
    candidates = [Candidate(label, scores.get(label, 0.0), 1.0 if affordance is None else affordance(state, a))
                  for a, label in zip(ids, labels)]
    best = max(range(len(candidates)), key=lambda i: (candidates[i].score, -i))
    return StepChoice(step, candidates, labels[best], ignored, unread)


class _Ranking:
    """Which applicable actions are listed when there are more than fit: those whose successor
    h_FF rates nearest the goal (the grounder's order among equals)."""

    def __init__(self, task):
        self.task = task
        self._h = None

    def best(self, state: int, ids: list[int], limit: int) -> list[int]:
        ids = sorted(ids)
        if len(ids) <= limit:
            return ids
        if self._h is None:
            from ..search.heuristics.hff import HFF

            self._h = HFF(self.task)
        task, h = self.task, self._h
        return sorted(ids, key=lambda a: (h.evaluate(task.successor(state, task.actions[a])), a))[:limit]
