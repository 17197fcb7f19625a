"""`--planner 'astar(lmcut())'`: Fast Downward-style expressions for a search, its heuristics and
options (tampcli/search/spec.py)."""
import re

import pytest

from tampcli import exitcodes
from tampcli.lang.errors import UsageError
from tampcli.search.registry import registry
from tampcli.search.spec import format_planner, parse_call, parse_planner

from cli_support import tamp
from test_search_cli import GRIPPER


@pytest.mark.parametrize("text, planner, heuristics, options", [
    ("astar(lmcut())", "astar", ("lmcut",), {}),
    ("astar(lmcut)", "astar", ("lmcut",), {}),
    ("wastar(hff, w=3)", "wastar", ("hff",), {"weight": 3.0}),
    ("gbfs(hff, hadd, lazy=true, preferred=false)", "gbfs", ("hff", "hadd"), {"lazy": True, "preferred": False}),
    ("lazy_greedy([ff(), lmcount()], preferred=[ff()], cost_type=one, reopen_closed=false)", "lazy-gbfs",
     ("hff", "lmcount"), {"preferred": True, "cost_type": "one", "reopen_closed": False}),
    ("eager_greedy([add()], boost=0, bound=40)", "gbfs", ("hadd",), {"boost": 0, "bound": 40}),
    ("lazy-gbfs(hff, lmcount(factory=rhw), preferred=true)", "lazy-gbfs", ("hff", "lmcount(factory=rhw)"),
     {"preferred": True}),
    ("let(h, lmcount(factory=rhw), lazy_greedy([ff(), h], preferred=[h]))", "lazy-gbfs", ("hff", "lmcount(factory=rhw)"),
     {"preferred": True}),
    (" bfs ( ) ", "bfs", (), {}),
])
def test_expressions_parse(text, planner, heuristics, options):
    spec = parse_planner(text)
    assert (spec.planner, spec.heuristics, spec.options) == (planner, heuristics, options)


@pytest.mark.parametrize("text, words, column", [
    ("astar(lmcut", "expected ')' before the end", 11),
    ("astar(lmcut(", "expected ')' before the end", 12),
    ("astar(lmcut hmax)", "expected ','", 12),
    ("astar(w=2, lmcut)", "heuristics come before the options", 11),
    ("gbfs(hff, lazy=yes)", "'lazy' takes true or false", 15),
    ("gbfs(hff, cost_type=two)", "'cost_type' takes one of normal, one, plusone", 20),
    ("gbfs(hff, bound=1.5)", "'bound' takes an integer", 16),
    ("gbfs(hff, speed=1)", "unknown option 'speed'", 10),
    ("gbfs(hff, w=2, weight=3)", "given twice", 15),
    ("lmcount(lm_factory=lm_rhw())", "unknown option 'lm_factory'", 8),
    ("gbfs(lmcount(lm_factory=lm_rhw()))", "lmcount(factory=rhw) for lm_rhw()", 13),
    ("gbfs(lmcount(factory=rhw()))", "each value one name or number", 13),
    ("gbfs(lmcount(factory=", "each value one name or number", 13),
    ("astar(lmcut()) astar", "unexpected 'astar'", 15),
    ("astar(lm%cut)", "unexpected character '%'", 8),
])
def test_malformed_expressions_point_at_the_column(text, words, column):
    with pytest.raises(UsageError) as info:
        parse_planner(text)
    message = str(info.value)
    assert words in message
    caret = message.splitlines()[-1]
    assert caret.index("^") - 2 == column, message


@pytest.mark.parametrize("text, expected", [
    ("learned", ("learned", None)),
    ("learned()", ("learned", {})),
    (" learned( model = /tmp/a b/h.json ) ", None),                # no ')' at the very end
    ("learned( model = /tmp/a b/h.json )", ("learned", {"model": "/tmp/a b/h.json"})),
])
def test_a_heuristic_call_keeps_its_values_as_written(text, expected):
    if expected is None:
        with pytest.raises(UsageError, match="expected '\\)' at the end"):
            parse_call(text, "heuristic")
    else:
        assert parse_call(text, "heuristic") == expected


@pytest.mark.parametrize("text, words", [("learned(model)", "arguments are key=value, not 'model'"),
                                         ("learned(model=a, model=b)", "'model' given twice")])
def test_malformed_heuristic_calls_are_usage_errors(text, words):
    with pytest.raises(UsageError, match=re.escape(words)):
        registry().heuristic(text)


def test_preferred_may_name_only_the_searchs_heuristics():
    with pytest.raises(UsageError, match=r"preferred=\[lmcount\] names heuristics the search does not use"):
        parse_planner("lazy_greedy([ff()], preferred=[lmcount()])")


def test_every_configuration_reads_back_from_what_tamp_planners_shows():
    configurations = list(registry().of_kind("configuration"))
    assert {"lama", "lama-first", "ff"} <= {e.name for e in configurations}
    for entry in configurations:
        spec = parse_planner(format_planner(entry.search, entry.heuristic_names, entry.options))
        assert (spec.planner, spec.heuristics, spec.options) == (entry.search, tuple(entry.heuristic_names),
                                                                  dict(entry.options))


def _search_figures(out):
    return {row: re.search(rf"{row}\s+([\d,]+)", out).group(1) for row in ("expanded", "evaluated", "plan cost")}


@pytest.mark.parametrize("expression, flags", [
    ("astar(lmcut())", ("-p", "astar", "-H", "lmcut")),
    ("wastar(hff(), w=3)", ("-p", "wastar", "-H", "hff", "-w", "3")),
    ("lazy_greedy([ff(), lmcount()], preferred=[ff()], cost_type=one, reopen_closed=false)", ("-p", "lama-first")),
])
def test_an_expression_plans_as_its_flags_do(capsys, expression, flags):
    code, plan_by_expression, by_expression = tamp(capsys, "plan", *GRIPPER, "-p", expression)
    assert code == exitcodes.SUCCESS
    code, plan_by_flags, by_flags = tamp(capsys, "plan", *GRIPPER, *flags)
    assert code == exitcodes.SUCCESS
    assert _search_figures(by_expression) == _search_figures(by_flags)      # statistics: on stderr
    assert plan_by_expression == plan_by_flags and plan_by_flags.startswith("(")    # the same plan
    ran = re.search(r"planner\s+(.*)", by_flags).group(1).split(" = ")[-1]
    assert re.search(r"planner\s+(.*)", by_expression).group(1) == ran      # and it says what ran


def test_the_statistics_name_what_ran_as_an_expression_that_runs_it_again(capsys):
    code, _, err = tamp(capsys, "plan", *GRIPPER, "-p", "lama-first")
    assert code == exitcodes.SUCCESS
    line = re.search(r"planner\s+(.*)", err).group(1)
    assert line == "lama-first = lazy-gbfs(hff, lmcount, preferred=true, cost_type=one, reopen_closed=false)"
    code, _, again = tamp(capsys, "plan", *GRIPPER, "-p", line.split(" = ")[1])
    assert code == exitcodes.SUCCESS and _search_figures(again) == _search_figures(err)


@pytest.mark.parametrize("args, words", [
    (("-p", "astar(lmcut())", "-H", "hff"), "names its heuristics already"),
    (("-p", "wastar(hff, w=3)", "-w", "2"), "--weight contradicts weight="),
    (("-p", "lama-first(cost_type=normal)"), "configuration 'lama-first' fixes cost_type=one"),
    (("-p", "lama-first", "--no-preferred"), "fixes preferred=true"),
    (("-p", "astar(lmcut"), "expected ')' before the end"),
])
def test_contradictions_are_usage_errors(capsys, args, words):
    code, out, err = tamp(capsys, "plan", *GRIPPER, *args)
    assert code == exitcodes.USAGE_ERROR
    assert words in err and "Traceback" not in err
    assert out == ""


def test_tamp_planners_json_gives_each_configuration_as_an_expression(capsys):
    import json

    code, out, _ = tamp(capsys, "planners", "--json")
    assert code == exitcodes.SUCCESS
    entries = {e["name"]: e for e in json.loads(out)}
    assert entries["lama-first"]["expression"] == \
        "lazy-gbfs(hff, lmcount, preferred=true, cost_type=one, reopen_closed=false)"
    spec = parse_planner(entries["ff"]["expression"])
    assert spec.planner == "ehc" and spec.options["fallback"] is True


def test_solve_refuses_what_contradicts_a_configuration_for_every_caller():
    """The stream algorithms and library callers reach the searches through solve, not the CLI."""
    from tampcli.ground import ground
    from tampcli.lang import load_task
    from tampcli.search import solve

    task = ground(*load_task(*GRIPPER)[:2])
    with pytest.raises(UsageError, match="fixes cost_type=one"):
        solve(task, "lama-first", cost_type="normal")
    assert solve(task, "lama-first", cost_type="one", preferred=None).plan is not None
