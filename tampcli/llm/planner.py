"""The `llm` planner: a model proposes a whole plan, tamp's validator judges it, and a search
finishes what the model could not (LLM-Modulo, Kambhampati et al. 2024).

    outcome = plan_with_model(domain, problem, task, chat, rounds=3, fallback="lama-first")

Round by round the model gets the task and, after a refused proposal, the validator's verdict in
words (the step, the false precondition and which step made it so, an unknown action or object,
the wrong arity, the goal literals still false). A proposal the validator accepts is the plan.
Otherwise, with a fallback planner, the last proposal is repaired on the grounded task (`repair`):
its steps are taken in order, a wrong one dropped, a missing one found by a short search, and a
search from where they end reaches the goal; if that fails, the fallback plans from the start. The plan returned is validated again
first: a model can make planning faster, never its plan wrong."""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

from ..plan import Plan, PlanStep, grounded_plan
from ..search.limits import OutOfTime
from ..search.result import SearchResult, Statistics, Status
from ..validate import validate_plan
from .chat import ChatModel, Conversation, Exchange
from .prompts import SYSTEM, AnswerError, read_json, task_text
from .schema import plan_schema, written_calls

SUBGOAL_EXPANSIONS = 100      # a search reaching one step's precondition gives up after this many
BRIDGE_STEPS = 3                # ... and a longer way there is not taken: the step is more likely wrong than
                                # missing a few steps before it, and the detour would undo the proposal's work


class Stopped(Exception):
    """A limit or Ctrl-C ended one of the repair's searches: the whole repair ends with it."""

    def __init__(self, status: Status):
        super().__init__(status.value)
        self.status = status


STOPPED = (Status.OUT_OF_TIME, Status.OUT_OF_MEMORY, Status.INTERRUPTED)


@dataclass
class ModelPlanOutcome:
    """The plan (grounded action ids), how it was found, and every exchange with the model."""
    result: SearchResult
    rounds: int                         # proposals asked for
    accepted: bool                      # a proposal was valid as it stood
    finished_by: str                    # "model", "repair" (proposal + search) or "fallback" (search alone)
    exchanges: list[Exchange] = field(default_factory=list)
    feedback: list[str] = field(default_factory=list)   # what tamp told the model after each refused round


def plan_request(domain, problem) -> str:
    return (f"{task_text(domain, problem)}\n"
            'Write a plan that reaches the goal from the initial state, as JSON: {"steps": [{"action": NAME, '
            '"args": {PARAMETER: OBJECT, ...}}, ...]}, the parameters named as in the action without "?". '
            "Each step's precondition must hold in the state the steps before it lead to.")


def read_proposal(answer: str, domain) -> list[PlanStep]:
    """The steps of an answer, as written (unknown actions and objects are the validator's to report)."""
    params = {a.name: a.params for a in domain.actions}
    return [PlanStep(name, args) for _, name, args in written_calls(read_json(answer, "steps"), "action", params)]


def verdict_text(report) -> str:
    """The validator's findings as the next prompt."""
    lines = ["tamp's validator refused the plan:"]
    for failure in report.failures:
        lines.append(failure.render())
    lines.append("Answer with the whole corrected plan, in the same JSON form.")
    return "\n".join(lines)


def plan_with_model(domain, problem, task, chat: ChatModel, *, rounds: int = 3, fallback: str | None = None,
                    search_options: dict | None = None) -> ModelPlanOutcome:
    conversation = Conversation(SYSTEM)
    conversation.user(plan_request(domain, problem))
    schema = plan_schema(domain, problem)
    first = len(chat.exchanges)
    proposal: list[PlanStep] = []
    feedback: list[str] = []
    for round_ in range(1, rounds + 1):
        exchange = chat.ask(conversation.as_sent(), schema, "plan")
        conversation.assistant(exchange.answer)
        try:
            proposal = read_proposal(exchange.answer, domain)
        except AnswerError as exc:
            text = f"tamp could not read your answer: {exc}"
        else:
            report = validate_plan(domain, problem, Plan(tuple(proposal)))
            if report.valid:
                # a step the grounder left out as irrelevant to the goal is left out of the plan too
                ids = [a for a in _grounded(task, proposal) if a is not None]
                if _reaches_goal(task, ids):
                    return _outcome(task, ids, Statistics(), round_, True, "model", chat, first, feedback)
                break           # (cannot happen) valid, yet not on the grounded task: the repair finishes it
            text = verdict_text(report)
        feedback.append(text)
        conversation.user(text)
    if fallback is None:
        return ModelPlanOutcome(SearchResult(Status.INCOMPLETE, message=f"no valid plan from the model in {rounds} "
                                                            f"round{'s' * (rounds != 1)} (-p 'llm(fallback=lama-first)' "
                                                            "finishes its last proposal by search)"),
                                rounds, False, "model", chat.exchanges[first:], feedback)
    stats = Statistics()
    start = time.perf_counter()
    options = dict(search_options or {})
    try:
        ids, how = repair(task, _grounded(task, proposal), fallback, options, stats)
        if ids is not None and not validate_plan(domain, problem, grounded_plan(task, ids)).valid:
            ids, how = _search(task, fallback, options, stats), "fallback"   # the promise: never a wrong plan
    except (Stopped, OutOfTime) as stop:      # OutOfTime: the limit struck between two searches
        status = stop.status if isinstance(stop, Stopped) else Status.OUT_OF_TIME
        return ModelPlanOutcome(SearchResult(status, statistics=stats), rounds, False, "fallback",
                                chat.exchanges[first:], feedback)
    finally:
        stats.search_time = time.perf_counter() - start
    if ids is None:
        result = SearchResult(Status.UNSOLVABLE if how == "unsolvable" else Status.INCOMPLETE, statistics=stats)
        return ModelPlanOutcome(result, rounds, False, "fallback", chat.exchanges[first:], feedback)
    return _outcome(task, ids, stats, rounds, False, how, chat, first, feedback)


def _outcome(task, ids, stats, rounds, accepted, how, chat, first, feedback) -> ModelPlanOutcome:
    result = SearchResult(Status.SOLVED, list(ids), sum(task.actions[a].cost for a in ids), statistics=stats)
    return ModelPlanOutcome(result, rounds, accepted, how, chat.exchanges[first:], feedback)


def _grounded(task, steps: list[PlanStep]) -> list[int | None]:
    """Each step's grounded action id; None for a step that names no action of the task."""
    index = {(a.name, a.args): i for i, a in enumerate(task.actions)}
    return [index.get((s.action, tuple(s.args))) for s in steps]


def _reaches_goal(task, ids) -> bool:
    state = task.init
    for a in ids:
        action = task.actions[a]
        if not action.applicable(state):
            return False
        state = task.successor(state, action)
    return task.is_goal(state)


def _search(task, planner: str, options: dict, stats: Statistics, max_expansions: int | None = None):
    """The plan (action ids) `planner` finds for `task`, or None; its counters added to `stats`."""
    from ..search import solve

    own = Statistics()          # a search's max_expansions reads its own counters, not the total
    result = solve(task, planner, statistics=own, **options,
                   **({"max_expansions": max_expansions} if max_expansions is not None else {}))
    for counter in ("expanded", "generated", "evaluated", "reopened", "dead_ends"):
        setattr(stats, counter, getattr(stats, counter) + getattr(own, counter))
    if result.status in STOPPED and result.plan is None:
        raise Stopped(result.status)
    return result.plan if result.status is Status.SOLVED or result.plan is not None else None


def repair(task, proposal: list[int | None], planner: str, options: dict, stats: Statistics):
    """(plan, how) from a proposal's grounded steps, taken in order (one naming no action of the
    task is dropped). A step that applies is taken, unless the next step applies before it but not
    after it (in a right plan the next step applies after it). Before one that does not apply, a short
    search (SUBGOAL_EXPANSIONS, BRIDGE_STEPS) looks for a way to its precondition (a missing step),
    taken if the next step applies after both, or if the next step cannot be reached the same way
    without it (then it is the wrong one). No step is taken into a dead end (the delete relaxation
    cannot reach the goal from it). Then a search for the goal from where they end; from the start
    if that fails. (None, why) without a plan."""
    from ..search.heuristics import DEAD_END
    from ..search.heuristics.hmax import HMax

    dead_end = HMax(task).evaluate
    steps = [a for a in proposal if a is not None]
    state, plan = task.init, []

    def bridge_to(action, start):
        subgoal = replace(task, init=start, goal=action.pre, goal_neg=action.pre_neg)
        bridge = _search(subgoal, planner, options, stats, SUBGOAL_EXPANSIONS)
        return bridge if bridge is not None and len(bridge) <= BRIDGE_STEPS else None

    for i, a in enumerate(steps):
        if task.is_goal(state):
            break
        action = task.actions[a]
        following = task.actions[steps[i + 1]] if i + 1 < len(steps) else None
        if action.applicable(state):
            taken = [a]
        else:
            taken = bridge_to(action, state)
            if taken is None:
                continue
            taken.append(a)
        after = state
        for b in taken:
            after = task.successor(after, task.actions[b])
        if dead_end(after) == DEAD_END:
            continue
        if following is not None and not following.applicable(after):
            if following.applicable(state) if len(taken) == 1 else bridge_to(following, state) is not None:
                continue
        state = after
        plan += taken
    if task.is_goal(state):
        return plan, "repair"
    rest = _search(replace(task, init=state), planner, options, stats)
    if rest is not None:
        return plan + rest, "repair"
    again = _search(task, planner, options, stats)
    return (again, "fallback") if again is not None else (None, "unsolvable")
