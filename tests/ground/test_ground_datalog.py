"""The Datalog engine behind relaxed reachability, on programs whose least model is easy to state."""
from __future__ import annotations

from itertools import product

from tampcli.ground.datalog import MAX_BODY, Rule, least_model


def closure(pairs):
    reach = set(pairs)
    while True:
        more = {(a, d) for a, b in reach for c, d in reach if b == c} - reach
        if not more:
            return reach
        reach |= more


def test_transitive_closure_by_recursion():
    edges = [("n1", "n2"), ("n2", "n3"), ("n3", "n1"), ("n4", "n5")]
    rules = [Rule("path", ("?x", "?y"), (("edge", ("?x", "?y")),)),
             Rule("path", ("?x", "?z"), (("path", ("?x", "?y")), ("edge", ("?y", "?z"))))]
    for static in (True, False):   # edges as static facts, then as fluent initial facts
        model = least_model(rules, {"edge": edges} if static else {}, {} if static else {"edge": edges})
        assert set(model["path"]) == closure(edges)


def test_constants_repeated_variables_and_constraints():
    rows = [("a", "a", "k"), ("a", "b", "k"), ("b", "b", "m"), ("c", "c", "k")]
    rules = [Rule("loop", ("?x",), (("r", ("?x", "?x", "k")),)),
             Rule("diff", ("?x", "?y"), (("s", ("?x",)), ("s", ("?y",))), (("?x", "?y", False),)),
             Rule("same", ("?x", "?y"), (("s", ("?x",)), ("s", ("?y",))), (("?x", "?y", True),)),
             Rule("tagged", ("?x", "?t"), (("r", ("?x", "?y", "?t")),), (("?t", "k", True),))]
    model = least_model(rules, {"r": rows}, {"s": [("a",), ("b",)]})
    assert set(model["loop"]) == {("a",), ("c",)}
    assert set(model["diff"]) == {("a", "b"), ("b", "a")}
    assert set(model["same"]) == {("a", "a"), ("b", "b")}
    assert set(model["tagged"]) == {("a", "k"), ("c", "k")}


def test_rules_without_fluent_body_fire_once_and_empty_bodies_are_facts():
    rules = [Rule("pair", ("?x", "?y"), (("t", ("?x",)), ("t", ("?y",)))), Rule("start", (), ()),
             Rule("next", ("?x",), (("start", ()), ("t", ("?x",))))]
    model = least_model(rules, {"t": [("a",), ("b",)]}, {})
    assert set(model["pair"]) == set(product("ab", repeat=2))
    assert set(model["start"]) == {()}
    assert set(model["next"]) == {("a",), ("b",)}


def test_long_bodies_are_split_without_changing_the_model():
    n = MAX_BODY + 5
    variables = [f"?v{i}" for i in range(n)]
    body = tuple(("link", (variables[i], variables[i + 1])) for i in range(n - 1))
    rules = [Rule("chain", (variables[0], variables[-1]), body)]
    links = [(str(i), str(i + 1)) for i in range(n + 2)]
    model = least_model(rules, {}, {"link": links})
    assert set(model["chain"]) == {(str(i), str(i + n - 1)) for i in range(4)}
    assert not any(p.startswith("@join") for p in model)


def test_products_of_unrelated_atoms():
    rules = [Rule("both", ("?x", "?y"), (("p", ("?x",)), ("q", ("?y",))))]
    model = least_model(rules, {}, {"p": [("1",), ("2",)], "q": [("a",)]})
    assert set(model["both"]) == {("1", "a"), ("2", "a")}
