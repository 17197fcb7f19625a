"""Why a condition is false, in words: which literals fail, and which earlier step made them fail.

A false precondition or goal is taken apart as far as it can be into literals that must
hold: the false conjuncts of an `and`, the counterexample of a `forall`, the consequence of
an `imply` whose condition holds, negations pushed inwards. What cannot be split (an `or`,
an `exists`) is reported whole. For each, the history of states tells which step last turned
it false, or that it was never true, and the domain tells which actions could repair it
(in the spirit of VAL's plan-repair advice).
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from ..lang.model import (
    And,
    AndEffect,
    Atom,
    Comparison,
    Domain,
    Exists,
    Forall,
    ForallEffect,
    Imply,
    Not,
    Or,
    WhenEffect,
    function_terms,
)
from ..lang.writer import write_expression, write_formula, write_number
from ..plan import PlanStep
from .formulas import (
    Binding,
    UndefinedValue,
    fluent_key,
    substitute,
    substitute_expression,
)
from .simulate import Simulator, State


@dataclass(frozen=True)
class Condition:
    """One false literal (or formula that cannot be split) of a precondition or goal."""
    text: str                    # the ground literal, e.g. "(at truck0 depot0)"
    must_hold: bool              # False: the literal must be false but is true
    cause: str                   # which step made it so, in words
    cause_step: int | None       # that step (1-based), or None: so since the initial state
    note: str | None = None      # e.g. "for ?b = cb1" (the counterexample of a forall)
    hint: str | None = None      # how to repair it

    def render(self) -> str:
        wanted = "must hold" if self.must_hold else "must not hold"
        note = f" ({self.note})" if self.note else ""
        return f"{self.text} {wanted}{note}, but {self.cause}"

    def to_json(self) -> dict:
        d = {"literal": self.text, "must_hold": self.must_hold, "cause": self.cause, "cause_step": self.cause_step}
        if self.note:
            d["note"] = self.note
        if self.hint:
            d["hint"] = self.hint
        return d


def _text(f, b: Binding) -> str:
    return write_formula(substitute(f, b), width=None)


# --------------------------------------------------------------------------- taking a false formula apart


def _false_parts(sim: Simulator, f, state: State, b: Binding, note: str | None) -> Iterator[tuple]:
    """(formula that must hold, binding, note) for each false piece of the false formula `f`."""
    holds = sim.holds
    if isinstance(f, And):
        for part in f.parts:
            if not holds(part, state, b):
                yield from _false_parts(sim, part, state, b, note)
    elif isinstance(f, Forall):
        witness = sim.evaluator.counterexample(f, state.full, state.fluents, b)
        if witness is None:  # only when the formula holds after all: nothing to split
            yield f, b, note
            return
        where = ", ".join(f"{p.name} = {witness[p.name]}" for p in f.params)
        yield from _false_parts(sim, f.body, state, witness, _join(note, f"for {where}"))
    elif isinstance(f, Imply):
        yield from _false_parts(sim, f.consequence, state, b,
                                _join(note, f"because {_text(f.condition, b)} holds"))
    elif isinstance(f, Not) and isinstance(f.formula, Not):
        yield from _false_parts(sim, f.formula.formula, state, b, note)
    elif isinstance(f, Not) and isinstance(f.formula, Or):  # not (a or b) = not a and not b
        yield from _false_parts(sim, And(tuple(Not(p) for p in f.formula.parts)), state, b, note)
    elif isinstance(f, Not) and isinstance(f.formula, Imply):  # not (a -> b) = a and not b
        inner = f.formula
        yield from _false_parts(sim, And((inner.condition, Not(inner.consequence))), state, b, note)
    elif isinstance(f, Not) and isinstance(f.formula, Exists):  # not exists = forall not
        inner = f.formula
        yield from _false_parts(sim, Forall(inner.params, Not(inner.body)), state, b, note)
    else:
        yield f, b, note


def _join(a: str | None, b: str) -> str:
    return b if not a else f"{a}, {b}"


# --------------------------------------------------------------------------- blame and repair


def _step_text(n: int, step: PlanStep) -> str:
    return f"step {n} {step.label.lower()}"


def _blame(sim: Simulator, f, b: Binding, states: list[State], steps) -> tuple[str, int | None]:
    """Which step last turned `f` false before the state `states[-1]`, in words."""
    # a negative literal is shown as its atom, which must not hold: say what happened to the atom
    negative = isinstance(f, Not) and isinstance(f.formula, Atom)
    for j in range(len(states) - 1, 0, -1):
        if sim.holds(f, states[j - 1], b) and not sim.holds(f, states[j], b):
            return f"{_step_text(j, steps[j - 1])} made it {'true' if negative else 'false'}", j
    initially, needed = ("true", "false") if negative else ("false", "true")
    if len(states) == 1:
        return f"it is {initially} in the initial state", None
    return f"it is {initially} in the initial state and no earlier step makes it {needed}", None


def _equality_cause(f, b: Binding) -> tuple[str, None] | None:
    """Equality does not change from step to step: say what the step's objects are instead."""
    atom = f.formula if isinstance(f, Not) else f
    if not isinstance(atom, Atom) or atom.predicate != "=":
        return None
    left, right = (b.get(a, a) for a in atom.args)
    if left == right:
        return f"both are the object '{left}'", None
    return f"'{left}' and '{right}' are different objects", None


def _effect_predicates(effect, positive: bool, out: set[str]):
    if isinstance(effect, Atom) and positive:
        out.add(effect.predicate)
    elif isinstance(effect, Not) and not positive:
        out.add(effect.formula.predicate)
    elif isinstance(effect, AndEffect):
        for p in effect.parts:
            _effect_predicates(p, positive, out)
    elif isinstance(effect, (WhenEffect, ForallEffect)):
        _effect_predicates(effect.body, positive, out)


def _actions_changing(domain: Domain, predicate: str, positive: bool) -> list[str]:
    found = []
    for a in domain.actions:
        preds: set[str] = set()
        _effect_predicates(a.effect, positive, preds)
        if predicate in preds:
            found.append(a.name)
    return found


def _hint(sim: Simulator, f, b: Binding, before: str) -> str | None:
    """Repair advice for a literal: what could make it true (or false) in time."""
    positive = not isinstance(f, Not)
    atom = f if positive else f.formula
    if not isinstance(atom, Atom) or atom.predicate == "=":
        return None
    if atom.predicate in sim.axioms.derived:
        return (f"'{atom.predicate}' is a derived predicate: change the facts its :derived rule reads "
                f"so that it {'holds' if positive else 'does not hold'} {before}")
    verb = "add" if positive else "delete"
    actions = _actions_changing(sim.domain, atom.predicate, positive)
    if not actions:
        return f"no action {verb}s '{atom.predicate}' facts, so only the initial state can decide it"
    return (f"insert a step {before} that {verb}s {_text(atom, b)} "
            f"(actions that {verb} '{atom.predicate}': {', '.join(actions)})")


def _values_note(f: Comparison, state: State, b: Binding) -> str | None:
    parts = []
    for t in function_terms(f):
        key = fluent_key(t, b)
        shown = write_expression(substitute_expression(t, b))
        parts.append(f"{shown} = {write_number(state.fluents[key])}" if key in state.fluents
                     else f"{shown} is undefined")
    return ", ".join(parts) or None


def explain(sim: Simulator, f, b: Binding, states: list[State], steps, before: str) -> tuple[Condition, ...]:
    """The false pieces of `f` (false in `states[-1]`), each with its cause and a repair hint.

    `steps` are the plan steps that led from `states[0]` to `states[-1]`; `before` says
    where a repair must go, e.g. "before step 3" or "before the end".
    """
    out = []
    for part, pb, note in _false_parts(sim, f, states[-1], b, None):
        try:
            cause, cause_step = _equality_cause(part, pb) or _blame(sim, part, pb, states, steps)
        except UndefinedValue as exc:
            cause, cause_step = f"{write_formula(Atom(exc.key[0], exc.key[1:]), width=None)} has no value", None
        if isinstance(part, Comparison):
            values = _values_note(part, states[-1], pb)
            note = _join(note, values) if values else note
        negative_literal = isinstance(part, Not) and isinstance(part.formula, Atom)
        literal = part.formula if negative_literal else part
        out.append(Condition(_text(literal, pb), not negative_literal, cause, cause_step, note,
                             _hint(sim, part, pb, before)))
    return tuple(out)


def value_text(key: tuple) -> str:
    """A fluent's key as PDDL: ('travel-slow', 'n0', 'n3') -> (travel-slow n0 n3)."""
    return f"({' '.join(key)})"
