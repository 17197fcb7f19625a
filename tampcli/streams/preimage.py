"""Replaying a plan on the lifted domain: its states, and the stream facts each step relies on.

The stream facts a plan needs (its *preimage*, restricted to stream predicates) are what the
focused algorithms sample for: a fact the optimistic plan needs that only a placeholder
supports becomes a stream instance to call. The validator uses the same replay to know
which certified facts to check again.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..lang.model import Domain
from .evaluate import Evaluator, State
from .facts import Fact, fact_text


@dataclass(frozen=True)
class StepTrace:
    index: int                      # 0-based position in the plan
    action: str
    args: tuple[str, ...]
    support: frozenset[Fact]        # stream facts its precondition and effect conditions need


@dataclass
class Trace:
    states: list[State]             # the initial state, then the state after each applied step
    steps: list[StepTrace] = field(default_factory=list)
    goal_support: frozenset[Fact] | None = None
    failure: str | None = None      # why the plan does not work, in words
    failed_step: int | None = None

    @property
    def valid(self) -> bool:
        return self.failure is None

    def needed(self) -> list[tuple[Fact, int]]:
        """(fact, index of the state it is needed in) for every stream fact the plan relies on."""
        out = [(f, s.index) for s in self.steps for f in sorted(s.support)]
        if self.goal_support:
            out.extend((f, len(self.steps)) for f in sorted(self.goal_support))
        return out


def trace_plan(evaluator: Evaluator, domain: Domain, plan, initial_basic, goal) -> Trace:
    """Apply `plan` ([(action, args)]) from `initial_basic`; stop at the first step that does not apply."""
    actions = {a.name: a for a in domain.actions}
    state = evaluator.state(initial_basic)
    trace = Trace([state])
    for i, (name, args) in enumerate(plan):
        action = actions.get(name)
        if action is None or len(action.params) != len(args):
            trace.failure, trace.failed_step = f"step {i + 1} ({name} {' '.join(args)}) names no action", i
            return trace
        b = dict(zip((p.name for p in action.params), args))
        pre = evaluator.nnf_of(action.precondition)
        support = evaluator.support(pre, b, state, True)
        if support is None:
            trace.failure = f"step {i + 1} ({name} {' '.join(args)}): its precondition is false"
            trace.failed_step = i
            return trace
        conditions: set = set()
        adds, deletes = evaluator.apply(action.effect, b, state, conditions)
        trace.steps.append(StepTrace(i, name, tuple(args), frozenset(support | conditions)))
        state = evaluator.state((state.basic - deletes) | adds)
        trace.states.append(state)
    goal_node = evaluator.nnf_of(goal)
    trace.goal_support = evaluator.support(goal_node, {}, state, True)
    if trace.goal_support is None:
        trace.failure = "the goal does not hold at the end of the plan"
    return trace


def describe_needed(trace: Trace) -> list[str]:
    return [f"{fact_text(f)} (state {k})" for f, k in trace.needed()]
