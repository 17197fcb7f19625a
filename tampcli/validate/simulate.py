"""Executing plan steps on the lifted model: bind a step to its action, apply its effects.

Effects are PDDL's: every condition (of `when`, of `forall`) is evaluated in the state
before the action, then the deletes are applied and the adds after them, so an action that
deletes and adds the same fact leaves it true. Numeric effects read their values in the
state before the action too. Derived facts are recomputed for every state.
"""
from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass, field

from ..lang.model import (
    Action,
    AndEffect,
    Atom,
    Domain,
    ForallEffect,
    Not,
    NumericEffect,
    Problem,
    WhenEffect,
)
from ..plan import PlanStep
from ..streams.facts import Fact, FactIndex
from .axioms import Axioms
from .formulas import Binding, Evaluator, UndefinedValue, fluent_key, value
from .world import World

TOTAL_COST = ("total-cost",)


@dataclass(frozen=True)
class State:
    facts: frozenset[Fact]                            # the basic facts, what effects change
    fluents: Mapping[tuple, float]                    # never mutated once the state exists
    full: FactIndex = field(compare=False, repr=False)  # basic and derived facts: what formulas read


@dataclass(frozen=True)
class Change:
    """What one step did: facts that became true or false, and numeric fluents that moved."""
    added: tuple[Fact, ...]
    deleted: tuple[Fact, ...]
    fluents: tuple[tuple[tuple, float | None, float], ...]   # (key, before, after)
    cost: float


class StepError(Exception):
    """A step that does not name an action with objects of the right types."""

    def __init__(self, kind: str, message: str, hint: str | None = None):
        super().__init__(message)
        self.kind, self.message, self.hint = kind, message, hint


def _param_text(params) -> str:
    out = []
    for p in params:
        types = p.types[0] if len(p.types) == 1 else f"(either {' '.join(p.types)})"
        out.append(f"{p.name} - {types}")
    return " ".join(out)


class Simulator:
    def __init__(self, domain: Domain, problem: Problem):
        self.domain, self.problem = domain, problem
        self.world = World.build(domain, problem)
        self.evaluator = Evaluator(self.world)
        self.axioms = Axioms(domain, self.evaluator)
        self.actions = {a.name: a for a in domain.actions}
        self._unit_cost: bool | None = None

    # ------------------------------------------------------------------ states

    def initial(self) -> State:
        fluents = {fluent_key(n.fluent, {}): n.value for n in self.problem.numeric_init}
        if self.domain.uses_action_costs:
            fluents.setdefault(TOTAL_COST, 0)   # as every planner assumes when :init omits it
        facts = frozenset((a.predicate, *a.args) for a in self.problem.init)
        return self.make_state(facts, fluents)

    def make_state(self, facts: frozenset[Fact], fluents: Mapping[tuple, float]) -> State:
        full = self.axioms.closure(facts, fluents) if self.axioms.strata else FactIndex(facts)
        return State(facts, fluents, full)

    def holds(self, formula, state: State, b: Binding) -> bool:
        return self.evaluator.holds(formula, state.full, state.fluents, b)

    def derived(self, state: State) -> frozenset[Fact]:
        return frozenset(state.full.facts - state.facts)

    # ------------------------------------------------------------------ cost

    @property
    def unit_cost(self) -> bool:
        """Every step costs 1: the problem has no metric, or one that the initial state cannot
        evaluate (e.g. `total-time`, which a sequential plan does not define), as planners treat it."""
        if self._unit_cost is None:
            metric = self.problem.metric
            try:
                self._unit_cost = metric is None or value(metric.expression, self.initial().fluents, {}) is None
            except UndefinedValue:
                self._unit_cost = True
        return self._unit_cost

    def metric_value(self, state: State) -> float | None:
        """The value of the problem's metric, or None for a unit-cost task."""
        if self.unit_cost:
            return None
        return value(self.problem.metric.expression, state.fluents, {})

    # ------------------------------------------------------------------ steps

    def bind(self, step: PlanStep) -> tuple[Action, Binding]:
        """The action a step names and its parameters bound to the step's objects."""
        name = step.action.lower()
        action = self.actions.get(name)
        if action is None:
            close = difflib.get_close_matches(name, list(self.actions), n=1)
            hint = f"did you mean '{close[0]}'?" if close else (
                "the domain's actions are " + ", ".join(sorted(self.actions)) if self.actions else None)
            raise StepError("unknown-action", f"the domain has no action '{name}'", hint)
        args = tuple(a.lower() for a in step.args)
        if len(args) != len(action.params):
            raise StepError(
                "arity", f"{name} takes {len(action.params)} argument{'s' * (len(action.params) != 1)}"
                f" ({_param_text(action.params)}), but the step gives {len(args)}")
        for param, obj in zip(action.params, args):
            if not self.world.is_object(obj):
                close = difflib.get_close_matches(obj, list(self.world.types_of), n=1)
                raise StepError("unknown-object", f"'{obj}' is not an object of the problem or a constant of the domain",
                                f"did you mean '{close[0]}'?" if close else None)
            if not self.world.has_type(obj, param.types):
                declared = " and ".join(self.world.declared[obj])
                wanted = " or ".join(param.types)
                raise StepError("type", f"'{obj}' is a {declared}, but {param.name} of {name} must be a {wanted}")
        return action, dict(zip((p.name for p in action.params), args))

    def apply(self, action: Action, b: Binding, state: State) -> tuple[State, Change]:
        """The state after the action; raises UndefinedValue if an effect reads an undefined fluent."""
        adds: list[Fact] = []
        deletes: list[Fact] = []
        numeric: list[tuple[str, tuple, float]] = []
        self._collect(action.effect, b, state, adds, deletes, numeric)
        facts = (state.facts - set(deletes)) | set(adds)
        fluents = dict(state.fluents)
        for op, key, amount in numeric:
            if op == "assign":
                fluents[key] = amount
                continue
            if key not in fluents:
                raise UndefinedValue(key)
            old = fluents[key]
            fluents[key] = {"increase": old + amount, "decrease": old - amount,
                            "scale-up": old * amount, "scale-down": old / amount if amount else float("nan")}[op]
        after = self.make_state(frozenset(facts), fluents)
        before_cost, after_cost = self.metric_value(state), self.metric_value(after)
        cost = 1 if before_cost is None else after_cost - before_cost
        moved = tuple(sorted(((k, state.fluents.get(k), v) for k, v in fluents.items() if state.fluents.get(k) != v),
                             key=lambda m: m[0]))
        change = Change(tuple(sorted(facts - state.facts)), tuple(sorted(state.facts - facts)), moved, cost)
        return after, change

    def _collect(self, effect, b: Binding, state: State, adds, deletes, numeric):
        if isinstance(effect, Atom):
            adds.append((effect.predicate, *(b.get(a, a) for a in effect.args)))
        elif isinstance(effect, Not):
            atom = effect.formula
            deletes.append((atom.predicate, *(b.get(a, a) for a in atom.args)))
        elif isinstance(effect, AndEffect):
            for part in effect.parts:
                self._collect(part, b, state, adds, deletes, numeric)
        elif isinstance(effect, WhenEffect):
            if self.holds(effect.condition, state, b):
                self._collect(effect.body, b, state, adds, deletes, numeric)
        elif isinstance(effect, ForallEffect):
            inner = {k: v for k, v in b.items() if k not in {p.name for p in effect.params}}
            if isinstance(effect.body, WhenEffect):
                # only the bindings whose condition holds: found by joining, not by trying every object
                free = {p.name: p.types for p in effect.params}
                bindings = self.evaluator.satisfying(effect.body.condition, state.full, state.fluents, inner, free)
                body = effect.body.body
            else:
                bindings, body = self.evaluator.every_binding(effect.params, inner), effect.body
            for bb in list(bindings):
                self._collect(body, bb, state, adds, deletes, numeric)
        elif isinstance(effect, NumericEffect):
            numeric.append((effect.op, fluent_key(effect.fluent, b), value(effect.value, state.fluents, b)))
        else:
            raise TypeError(f"not an effect: {effect!r}")
