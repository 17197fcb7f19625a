"""Fluent streams: streams whose answer depends on the current state (`:fluents (at-pose)`).

Such a stream is called for one state: with the facts of its fluent predicates that hold
there. Its certified facts hold in the states that have those facts - the run records
them per state (`Evaluations.fluent_certified`) and the evaluator asks there.

While planning, a fluent stream's facts are optimistic everywhere, except where a call has
failed already: for every such failure the domain is rewritten so that the certified
predicate P is read as `P~ok`, with

    (:derived (P~ok ?x..) (and (P ?x..) (not (P~blocked ?x..))))
    (:derived (P~blocked ?x..) (or (and (P ?x..) (= ?x_i input_i).. FACTS-OF-THE-FAILED-STATE..) ...))

so the planner avoids using the fact in a state that has every fluent fact the failed call
saw (a superset: more obstacles do not make a failed motion possible). That is what stops
a planner that ignores the state from proposing the same plan again.
"""
from __future__ import annotations

from dataclasses import replace

from ..lang.model import (
    And, AndEffect, Atom, DerivedPredicate, Domain, Exists, Forall, ForallEffect, Imply, Not, Or, PredicateDef,
    TypedName, WhenEffect,
)
from ..lang.stream_model import StreamDef, StreamFile
from .facts import Fact

OK_SUFFIX = "~ok"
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
    and the predicates it reads under new names (for the goal: `rename_atoms(goal, renamed)`)."""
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
    renamed = {p: p + OK_SUFFIX for p in rules}
    predicates = list(domain.predicates)
    axioms = [DerivedPredicate(a.predicate, a.params, rename_atoms(a.body, renamed), a.loc) for a in domain.axioms]
    for pred, disjuncts in sorted(rules.items()):
        params = tuple(TypedName(f"?a{i}") for i in range(arity[pred]))
        args = tuple(p.name for p in params)
        predicates.append(PredicateDef(pred + OK_SUFFIX, params))
        predicates.append(PredicateDef(pred + BLOCKED_SUFFIX, params))
        axioms.append(DerivedPredicate(pred + BLOCKED_SUFFIX, params, Or(tuple(disjuncts))))
        axioms.append(DerivedPredicate(pred + OK_SUFFIX, params, And((
            Atom(pred, args), Not(Atom(pred + BLOCKED_SUFFIX, args))))))
    actions = tuple(replace(a, precondition=rename_atoms(a.precondition, renamed),
                            effect=_rename_effect(a.effect, renamed)) for a in domain.actions)
    return replace(domain, predicates=tuple(predicates), actions=actions, axioms=tuple(axioms)), renamed


def rename_atoms(f, renamed: dict[str, str]):
    """The formula with the atoms of the predicates in `renamed` renamed."""
    if isinstance(f, Atom):
        return Atom(renamed[f.predicate], f.args, f.loc) if f.predicate in renamed else f
    if isinstance(f, Not):
        return Not(rename_atoms(f.formula, renamed), f.loc)
    if isinstance(f, And):
        return And(tuple(rename_atoms(p, renamed) for p in f.parts), f.loc)
    if isinstance(f, Or):
        return Or(tuple(rename_atoms(p, renamed) for p in f.parts), f.loc)
    if isinstance(f, Imply):
        return Imply(rename_atoms(f.condition, renamed), rename_atoms(f.consequence, renamed), f.loc)
    if isinstance(f, Exists):
        return Exists(f.params, rename_atoms(f.body, renamed), f.loc)
    if isinstance(f, Forall):
        return Forall(f.params, rename_atoms(f.body, renamed), f.loc)
    return f


def _rename_effect(e, renamed):
    if isinstance(e, AndEffect):
        return AndEffect(tuple(_rename_effect(p, renamed) for p in e.parts), e.loc)
    if isinstance(e, ForallEffect):
        return ForallEffect(e.params, _rename_effect(e.body, renamed), e.loc)
    if isinstance(e, WhenEffect):
        return WhenEffect(rename_atoms(e.condition, renamed), _rename_effect(e.body, renamed), e.loc)
    return e
