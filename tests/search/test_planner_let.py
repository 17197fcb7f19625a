"""Fast Downward's let(...) idiom in planner expressions, and what is refused in it, precisely."""
from __future__ import annotations

import pytest

from tampcli.lang.errors import UsageError
from tampcli.search.spec import parse_planner


def test_let_names_a_heuristic_for_the_search():
    assert parse_planner("let(h, ff(), lazy_greedy([h], preferred=[h]))") == \
        parse_planner("lazy_greedy([ff()], preferred=[ff()])")


def test_nested_lets_as_lama_is_written():
    spec = parse_planner("let(hff, ff(), let(hlm, lmcount(), lazy_greedy([hff, hlm], preferred=[hff], "
                         "cost_type=one)))")
    assert spec.planner == "lazy-gbfs" and spec.heuristics == ("hff", "lmcount")
    assert spec.options == {"preferred": True, "cost_type": "one"}


def test_a_let_name_does_not_leak_into_other_names():
    # 'h' is not a heuristic outside its let: refused where the registry resolves it
    assert parse_planner("lazy_greedy([h])").heuristics == ("h",)


@pytest.mark.parametrize("text, message", [
    ("let(h, ff(transform=adapt_costs(one)), lazy_greedy([h]))", "takes no transform=.*cost_type=one"),
    ("lazy_greedy([lmcount(lm_rhw())])", "'lmcount': a heuristic's arguments are key=value"),
    ("let(h, ff(), lazy_greedy([h])", "expected '\\)' before the end"),
    ("let(5, ff(), lazy_greedy([h]))", "let: expected the name"),
])
def test_what_is_not_supported_is_said_precisely(text, message):
    with pytest.raises(UsageError, match=message):
        parse_planner(text)
