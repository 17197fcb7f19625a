"""The lifted evaluator reads a derived predicate whose body is a disjunction as one rule per
disjunct, so each joins on its own atoms instead of running over every pair of objects."""
from __future__ import annotations

from tampcli.lang.parser import parse_text
from tampcli.streams import evaluate
from tampcli.streams.facts import FactIndex

DOMAIN = """(define (domain blocks) (:requirements :strips :derived-predicates :disjunctive-preconditions)
  (:predicates (on ?x ?y) (held-over ?x ?y) (covered ?y))
  (:derived (covered ?y) (exists (?x) (or (on ?x ?y) (held-over ?x ?y)))))
"""


def _world(n: int):
    names = [f"b{i}" for i in range(n)]
    static = FactIndex()
    return names, evaluate.World(objects={b: ("object",) for b in names}, static=static,
                                 stream_predicates=frozenset(), fluent_predicates=frozenset({"on", "held-over"}))


def test_a_disjunctive_rule_joins_each_disjunct_on_its_own_atoms(monkeypatch):
    names, world = _world(30)
    ev = evaluate.Evaluator(parse_text(DOMAIN), world)
    st = ev.state({("on", "b1", "b2"), ("held-over", "b3", "b4")})
    tried = []
    holds = ev.holds
    monkeypatch.setattr(ev, "holds", lambda node, b, s: tried.append(dict(b)) or holds(node, b, s))
    assert {f for f in ev.all_derived(st) if f[0] == "covered"} == {("covered", "b2"), ("covered", "b4")}
    # two facts to join on, each tried once per pass of the fixpoint; not 30 x 30 bindings
    assert len(tried) <= 8
