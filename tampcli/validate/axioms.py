"""Derived predicates: the facts a state implies, as a stratified least fixpoint.

Axioms whose bodies use a derived predicate only positively sit in its stratum or a later
one; an axiom that negates a derived predicate sits in a strictly later stratum. Each
stratum is run to its fixpoint before the next starts, so a negation only ever reads a
predicate that is complete (PDDL 2.2's semantics for :derived-predicates).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..lang.errors import UnsupportedError
from ..lang.model import (
    And,
    Atom,
    DerivedPredicate,
    Domain,
    Exists,
    Forall,
    Imply,
    Not,
    Or,
)
from ..streams.facts import FactIndex
from .formulas import Evaluator, Fluents, substitute


def _uses(f, negated: bool, out: list[tuple[str, bool]]):
    """(predicate, occurs negatively) for every atom of `f`."""
    if isinstance(f, Atom):
        out.append((f.predicate, negated))
    elif isinstance(f, Not):
        _uses(f.formula, not negated, out)
    elif isinstance(f, (And, Or)):
        for p in f.parts:
            _uses(p, negated, out)
    elif isinstance(f, Imply):
        _uses(f.condition, not negated, out)
        _uses(f.consequence, negated, out)
    elif isinstance(f, (Exists, Forall)):
        _uses(f.body, negated, out)


def stratify(axioms: tuple[DerivedPredicate, ...]) -> list[list[DerivedPredicate]]:
    derived = {a.predicate for a in axioms}
    level = dict.fromkeys(derived, 0)
    edges = []
    for a in axioms:
        uses: list[tuple[str, bool]] = []
        _uses(a.body, False, uses)
        edges += [(a.predicate, p, neg) for p, neg in uses if p in derived]
    changed = True
    while changed:
        changed = False
        for head, used, negated in edges:
            need = level[used] + 1 if negated else level[used]
            if level[head] < need:
                if need > len(derived):
                    raise UnsupportedError(
                        f"the derived predicate '{head}' depends on its own negation (through '{used}'), "
                        "so its axioms have no stratified meaning")
                level[head] = need
                changed = True
    strata: dict[int, list[DerivedPredicate]] = {}
    for a in axioms:
        strata.setdefault(level[a.predicate], []).append(a)
    return [strata[k] for k in sorted(strata)]


def _occurrences(f, preds: frozenset[str], existential: bool, out: list[tuple[Atom, bool]]):
    """(atom, in an and/or/exists-only context) for each atom of `f` over `preds`."""
    if isinstance(f, Atom):
        if f.predicate in preds:
            out.append((f, existential))
    elif isinstance(f, (And, Or)):
        for p in f.parts:
            _occurrences(p, preds, existential, out)
    elif isinstance(f, Exists):
        _occurrences(f.body, preds, existential, out)
    elif isinstance(f, Not):
        _occurrences(f.formula, preds, False, out)
    elif isinstance(f, Imply):
        _occurrences(f.condition, preds, False, out)
        _occurrences(f.consequence, preds, False, out)
    elif isinstance(f, Forall):
        _occurrences(f.body, preds, False, out)


MAX_DISJUNCTS = 64   # past this a body is kept whole rather than multiplied out


def _disjuncts(f, counter: list[int]) -> list[tuple[tuple, dict]]:
    """`f` as a disjunction of conjunctions, [(conjuncts, variables of the exists made free)].

    Only and/or/exists are multiplied out; each exists gets fresh variable names, so two
    quantifiers that happen to use the same name stay apart once flattened.
    """
    if isinstance(f, Or):
        return [d for p in f.parts for d in _disjuncts(p, counter)]
    if isinstance(f, And):
        out = [((), {})]
        for p in f.parts:
            out = [(a + b, {**fa, **fb}) for a, fa in out for b, fb in _disjuncts(p, counter)]
            if len(out) > MAX_DISJUNCTS:
                return [((f,), {})]
        return out
    if isinstance(f, Exists):
        counter[0] += 1
        fresh = {p.name: f"{p.name}~{counter[0]}" for p in f.params}
        types = {fresh[p.name]: p.types for p in f.params}
        return [(parts, {**types, **free}) for parts, free in _disjuncts(substitute(f.body, fresh), counter)]
    return [((f,), {})]


@dataclass(frozen=True)
class _Rule:
    """One disjunct of an axiom's body: head(names) <- and(parts), over the variables `free`."""
    predicate: str
    names: tuple[str, ...]
    body: And
    free: dict
    recursive: tuple[Atom, ...]   # its atoms over predicates of the same stratum
    semi_naive: bool              # every such occurrence is one of those atoms (none hide deeper)


def _rules(stratum: list[DerivedPredicate]) -> list[_Rule]:
    preds = frozenset(a.predicate for a in stratum)
    rules = []
    for a in stratum:
        head = {p.name: p.types for p in a.params}
        for parts, extra in _disjuncts(a.body, [0]):
            direct = tuple(p for p in parts if isinstance(p, Atom) and p.predicate in preds)
            hidden: list = []
            for p in parts:
                if not isinstance(p, Atom):
                    _occurrences(p, preds, True, hidden)
            # a restriction is keyed by the atom object, so two occurrences must not be one object
            semi = not hidden and len({id(o) for o in direct}) == len(direct)
            rules.append(_Rule(a.predicate, tuple(head), And(parts), {**head, **extra}, direct or tuple(
                o for o, _ in hidden), semi))
    return rules


class Axioms:
    def __init__(self, domain: Domain, evaluator: Evaluator):
        self.evaluator = evaluator
        self.strata = [_rules(s) for s in stratify(domain.axioms)]
        self.derived = frozenset(a.predicate for a in domain.axioms)

    def closure(self, basic, fluents: Fluents) -> FactIndex:
        """The basic facts together with every derived fact they imply.

        Semi-naive: after a first full round, a rule is re-run only with one of its recursive
        atoms reading the facts the previous round added, since any new conclusion must use
        one of them. A rule whose recursion passes through forall/not/imply is re-run whole.
        """
        full = FactIndex(basic)
        for rules in self.strata:
            added = self._round(rules, full, fluents, None)
            while added:
                delta = FactIndex(added)
                added = self._round([r for r in rules if r.recursive], full, fluents, delta)
        return full

    def _round(self, rules: list[_Rule], full: FactIndex, fluents: Fluents, delta: FactIndex | None) -> list:
        ev = self.evaluator
        added = []
        for rule in rules:
            if delta is None or not rule.semi_naive:
                restrictions = [{}]
            else:
                restrictions = [{id(o): delta} for o in rule.recursive]
            for restriction in restrictions:
                ev.delta = restriction
                try:
                    # materialised first, so the index is not extended while a join reads it
                    found = [(rule.predicate, *(s[n] for n in rule.names))
                             for s in ev.satisfying(rule.body, full, fluents, {}, rule.free)]
                finally:
                    ev.delta = {}
                added += [f for f in found if full.add(f)]
        return added
