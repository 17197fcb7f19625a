"""How grounding makes its output cheaply: shared code for generated functions that read the same
way (codegen.define), static filters folded into the indices of the joins (datalog.py), the task's
actions made once after pruning, by setting their slots (task.made)."""
from __future__ import annotations

from itertools import product
from pathlib import Path

import pytest

from ground_helpers import ground_text
from tampcli.ground import ground
from tampcli.ground.codegen import Function, define
from tampcli.ground.datalog import Rule, least_model
from tampcli.ground.task import ConditionalEffect, GroundAction, _new_action
from tampcli.lang import load_task

DATA = Path(__file__).resolve().parent.parent / "data"


def test_functions_of_one_text_read_their_own_globals():
    functions = []
    for name, table in (("first", "T1"), ("second", "T2"), ("third", "T3")):
        fn = Function(name, "k")
        fn.add(1, f"return {fn.use(table)}[k], [{fn.use(table)}[x] for x in (k,)]")   # nested code too
        functions.append(fn)
    assert len({fn.body() for fn in functions}) == 1
    namespace = {"T1": {0: "a"}, "T2": {0: "b"}, "T3": {0: "c"}}
    define(functions, "<test>", namespace)
    assert [namespace[name](0) for name in ("first", "second", "third")] == [("a", ["a"]), ("b", ["b"]), ("c", ["c"])]
    assert namespace["second"].__name__ == "second"
    namespace["T2"] = {0: "d"}   # globals are looked up when the function runs, as in a def
    assert namespace["second"](0) == ("d", ["d"])


def test_a_shared_text_with_a_constant_of_its_own_is_not_shared():
    functions = []
    for name, constant in (("one", "'x'"), ("other", "'y'")):
        fn = Function(name)
        fn.add(1, f"return {constant}")
        functions.append(fn)
    namespace = {}
    define(functions, "<test>", namespace)
    assert (namespace["one"](), namespace["other"]()) == ("x", "y")


def test_static_filters_folded_into_a_loop_keep_the_model():
    # triggered by (go ?t), the join loops over static rows; the static atoms on the variables a
    # loop binds (one with a constant) are checked on its rows before the join goes on
    places = [("p1",), ("p2",), ("p3",)]
    roads = [("p1", "p2"), ("p2", "p3"), ("p3", "p1"), ("p1", "x"), ("x", "p2")]
    rules = [Rule("move", ("?t", "?a", "?b"),
                  (("go", ("?t",)), ("road", ("?a", "?b")), ("place", ("?a",)), ("place", ("?b",)),
                   ("pair", ("?a", "p2")))),
             Rule("go", ("?b",), (("move", ("?t", "?a", "?b")),))]
    static = {"road": roads, "place": places, "pair": [("p1", "p2"), ("p3", "p2")]}
    model = least_model(rules, static, {"go": [("t",)]})
    expected = {(t, a, b) for t in ("t", "p2", "p3", "p1") for a, b in roads
                if (a,) in places and (b,) in places and (a, "p2") in static["pair"]}
    reachable_go = {("t",)} | {(b,) for _, _, b in expected}
    assert set(model["move"]) == {m for m in expected if (m[0],) in reachable_go}
    assert set(model["go"]) == reachable_go


def test_joins_with_filters_folded_find_what_plain_products_find():
    # every combination of a binary static relation with unary static filters, against brute force
    objects = ["a", "b", "c", "d"]
    rel = [(x, y) for x, y in product(objects, repeat=2) if (ord(x) + 2 * ord(y)) % 3 != 0]
    unary = {"u": [("a",), ("c",), ("d",)], "w": [("b",), ("c",)]}
    for first, second in product(("u", "w", None), repeat=2):
        body = [("start", ()), ("r", ("?x", "?y"))]
        body += [(first, ("?x",))] if first else []
        body += [(second, ("?y",))] if second else []
        model = least_model([Rule("out", ("?x", "?y"), tuple(body))], {"r": rel, **unary}, {"start": [()]})
        expected = {(x, y) for x, y in rel if (not first or (x,) in unary[first])
                    and (not second or (y,) in unary[second])}
        assert set(model["out"]) == expected, (first, second)


@pytest.mark.parametrize("domain", ["satellite", "miconic-fulladl", "psr-middle"])
def test_made_actions_are_what_the_constructor_makes(domain):
    d, p, _ = load_task(DATA / domain / "domain.pddl", DATA / domain / "p01.pddl")
    for keep_irrelevant in (False, True):
        task = ground(d, p, keep_irrelevant=keep_irrelevant)
        assert task.actions
        for a in task.actions:
            assert type(a) is GroundAction and all(type(ce) is ConditionalEffect for ce in a.conditional)
            made_by_constructor = GroundAction(a.name, a.args, a.pre, a.pre_neg, a.add, a.delete, a.conditional, a.cost)
            assert [getattr(a, s) for s in GroundAction.__slots__] == [
                getattr(made_by_constructor, s) for s in GroundAction.__slots__]


def test_the_slot_setting_maker_makes_what_the_constructor_makes():
    effect = ConditionalEffect((1,), (2,), (3,), (4,))
    for fields in [("a", ("x",), (0, 5), (), (7,), (5,), (), 1),
                   ("b", (), (), (1, 2), (3, 4), (4, 6), (effect,), 3),     # add wins over delete
                   ("c", ("x", "y"), (), (), (), (), (), 0)]:
        made, constructed = _new_action(*fields), GroundAction(*fields)
        assert [getattr(made, s) for s in GroundAction.__slots__] == [
            getattr(constructed, s) for s in GroundAction.__slots__]


def test_variants_of_a_disjunction_that_become_one_action_are_kept_once(tmp_path):
    # both disjuncts are static and true for o1: the two variants ground to the same action
    task = ground_text(tmp_path, """(define (domain d) (:requirements :strips :disjunctive-preconditions)
      (:predicates (s ?x) (t ?x) (done ?x))
      (:action a :parameters (?x) :precondition (or (s ?x) (t ?x)) :effect (done ?x)))""",
                       """(define (problem d1) (:domain d) (:objects o1 o2)
      (:init (s o1) (t o1) (t o2)) (:goal (and (done o1) (done o2))))""")
    assert sorted((a.name, a.args) for a in task.actions) == [("a", ("o1",)), ("a", ("o2",))]
