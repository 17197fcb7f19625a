"""Fluent streams: streams whose answer depends on the current state (`:fluents (at-pose)`).

Such a stream is called for one state: with the facts of its fluent predicates that hold
there. Its certified facts hold in the states that have those facts - the run records
them per state (`Evaluations.fluent_certified`) and the evaluator asks there.

While planning, a fluent stream's facts are optimistic everywhere, except where a call has
failed already: for every such failure the domain is rewritten so that every atom (P ?x..)
of the certified predicate P is read as (and (P ?x..) (not (P~blocked ?x..))), with

    (:derived (P~blocked ?x..) (or (and (P ?x..) (= ?x_i input_i).. FACTS-OF-THE-FAILED-STATE..) ...))

so the planner avoids using the fact in a state that has every fluent fact the failed call
saw (a superset: more obstacles do not make a failed motion possible). That is what stops
a planner that ignores the state from proposing the same plan again. The guard is written
into the conditions rather than as a derived `P~ok`: a derived predicate would be one more
ground axiom and atom per fact of P (every configuration pair of a motion stream), where
`P~blocked` is grounded only for the facts of the failed calls' inputs.
"""
from __future__ import annotations

from dataclasses import replace

from ..lang.model import (
    And, AndEffect, Atom, DerivedPredicate, Domain, Exists, Forall, ForallEffect, Imply, Not, Or, PredicateDef,
    TypedName, WhenEffect,
)
from ..lang.stream_model import StreamDef, StreamFile
from .facts import Fact

BLOCKED_SUFFIX = "~blocked"


def projection(stream: StreamDef, basic) -> frozenset[Fact]:
    """The facts of a state that a fluent stream sees."""
    wanted = set(stream.fluents)
    return frozenset(f for f in basic if f[0] in wanted)


def fluent_arguments(facts: frozenset[Fact], values) -> list[tuple]:
    """What the stream code receives: (predicate, value, ...) per fact, in a stable order."""
    return [(f[0], *(values[a].value for a in f[1:])) for f in sorted(facts)]


def blocked_domain(domain: Domain, streams: StreamFile, failures) -> tuple[Domain, dict[str, str]]:
    """The domain in which facts of fluent streams are unusable in the states where they failed,
    and the predicates it guards, each with its `~blocked` predicate (for the goal:
    `guard_atoms(goal, guarded)`)."""
    by_stream = {s.name: s for s in streams.streams}
    rules: dict[str, list] = {}          # certified predicate -> disjuncts of P~blocked
    arity: dict[str, int] = {}
    for stream_name, inputs, facts in failures:
        stream = by_stream[stream_name]
        binding = dict(zip(stream.input_names, inputs))
        for atom in stream.certified:
            variables = tuple(f"?a{i}" for i in range(len(atom.args)))
            arity[atom.predicate] = len(atom.args)
            # the fact itself first: it binds the outputs (a motion's trajectory), which would
            # otherwise range over every object of the problem, one ground axiom each
            conditions = [Atom(atom.predicate, variables)]
            conditions.extend(Atom("=", (v, binding[a])) for v, a in zip(variables, atom.args) if a in binding)
            conditions.extend(Atom(f[0], f[1:]) for f in sorted(facts))
            rules.setdefault(atom.predicate, []).append(And(tuple(conditions)))
    if not rules:
        return domain, {}
    guarded = {p: p + BLOCKED_SUFFIX for p in rules}
    predicates = list(domain.predicates)
    axioms = [DerivedPredicate(a.predicate, a.params, guard_atoms(a.body, guarded), a.loc) for a in domain.axioms]
    for pred, disjuncts in sorted(rules.items()):
        params = tuple(TypedName(f"?a{i}") for i in range(arity[pred]))
        predicates.append(PredicateDef(guarded[pred], params))
        axioms.append(DerivedPredicate(guarded[pred], params, Or(tuple(disjuncts))))
    actions = tuple(replace(a, precondition=guard_atoms(a.precondition, guarded),
                            effect=_guard_effect(a.effect, guarded)) for a in domain.actions)
    return replace(domain, predicates=tuple(predicates), actions=actions, axioms=tuple(axioms)), guarded


def guard_atoms(f, guarded: dict[str, str]):
    """The formula with each atom (P ..) of a predicate in `guarded` read as
    (and (P ..) (not (P~blocked ..)))."""
    if isinstance(f, Atom):
        if f.predicate not in guarded:
            return f
        return And((f, Not(Atom(guarded[f.predicate], f.args, f.loc), f.loc)), f.loc)
    if isinstance(f, Not):
        return Not(guard_atoms(f.formula, guarded), f.loc)
    if isinstance(f, And):
        return And(tuple(guard_atoms(p, guarded) for p in f.parts), f.loc)
    if isinstance(f, Or):
        return Or(tuple(guard_atoms(p, guarded) for p in f.parts), f.loc)
    if isinstance(f, Imply):
        return Imply(guard_atoms(f.condition, guarded), guard_atoms(f.consequence, guarded), f.loc)
    if isinstance(f, Exists):
        return Exists(f.params, guard_atoms(f.body, guarded), f.loc)
    if isinstance(f, Forall):
        return Forall(f.params, guard_atoms(f.body, guarded), f.loc)
    return f


def _guard_effect(e, guarded):
    if isinstance(e, AndEffect):
        return AndEffect(tuple(_guard_effect(p, guarded) for p in e.parts), e.loc)
    if isinstance(e, ForallEffect):
        return ForallEffect(e.params, _guard_effect(e.body, guarded), e.loc)
    if isinstance(e, WhenEffect):
        return WhenEffect(guard_atoms(e.condition, guarded), _guard_effect(e.body, guarded), e.loc)
    return e
