"""Syntax errors and requirement warnings in HDDL files, as a person reads them."""
import pytest
from htn_helpers import COFFEE, DATA, parse

from tampcli.htn.load import check_htn
from tampcli.lang.errors import SourceError

# examples/htn-coffee as a person wrote it (comments, several items on a line), before tamp fmt:
# the positions below are in these files
HANDWRITTEN = DATA / "coffee-handwritten"
DOMAIN = (HANDWRITTEN / "domain.hddl").read_text()
PROBLEM = (HANDWRITTEN / "problem.hddl").read_text()


def syntax_error(text: str):
    with pytest.raises(SourceError) as exc:
        parse(text, "d.hddl")
    return exc.value.first


def broken(old: str, new: str, text: str = DOMAIN) -> str:
    assert text.count(old) == 1, old
    return text.replace(old, new)


@pytest.mark.parametrize("old, new, where, context, words", [
    # a subtask left open inside :ordered-subtasks
    ("(and (go-to ?s) (buy ?s) (go-home ?s))", "(and (go-to ?s (buy ?s) (go-home ?s))", (48, 38),
     ("in method 'buy-beans'", "in :ordered-subtasks"),
     ["a subtask is (task arg ...)", "the '(go-to' at line 48, column 28 is still open"]),
    ("(beans (get-beans))", "(beans (get-beans)", (27, 7), ("in method 'make-coffee'", "in :subtasks"),
     ["the '(beans' at line 26, column 7 is still open"]),
    ("(< beans grind)", "(< beans grind", (31, 35), ("in method 'make-coffee'", "in :ordering"),
     ["an ordering is (< id1 id2)", "the '(<' at line 31, column 20"]),
    # the '(and' of :subtasks never closed: the next section says so
    ("      (serve (serve coffee)))", "      (serve (serve coffee))", (31, 5), ("in method 'make-coffee'",),
     ["unexpected ':ordering'", "the '(and' at line 25, column 15 is still open"]),
    # a task declaration never closed
    ("(:task serve :parameters (?d - drink))", "(:task serve :parameters (?d - drink)", (22, 3),
     ("in task 'serve'",), ["the '(:task serve' at line 20, column 3 is still open"]),
    # a keyword the lexer would split after ':order'
    (":ordered-subtasks (and (pour ?d ?c))", ":ordered-subtask (and (pour ?d ?c))", (54, 5),
     ("in method 'pour-into'",), ["unexpected ':ordered-subtask'", "did you mean ':ordered-subtasks'?"]),
    (":task (prepare-drink tea)", ":tsak (prepare-drink tea)", (35, 5), ("in method 'make-tea'",),
     ["did you mean ':task'?"]),
    ("(:task get-beans :parameters ())", "(:htn :subtasks (and (t1 (prepare-drink coffee))))", (19, 4), (),
     ["(:htn ...) belongs in a problem file"]),
])
def test_domain_syntax_errors(old, new, where, context, words):
    d = syntax_error(broken(old, new))
    assert (d.loc.line, d.loc.col) == where
    for c in context:
        assert c in d.context
    text = d.render()
    for w in words:
        assert w in text
    assert "PDDL reader" not in text and "__ANON" not in text and "RPAR" not in text


def test_expected_sections_are_listed_once_each():
    d = syntax_error(broken(":task (prepare-drink tea)", ":tsak (prepare-drink tea)"))
    for keyword in (":task", ":precondition", ":subtasks", ":ordered-subtasks", ":ordering", ":constraints"):
        assert f"'{keyword}'" in d.expected
    for alias in (":tasks", ":ordered-tasks", ":order'", ":constraint'"):
        assert alias not in d.expected


@pytest.mark.parametrize("old, new, words", [
    (":subtasks (and (t1 (prepare-drink coffee))))", ":subtasks (and (t1 (prepare-drink coffee)))",
     ["in the initial task network (:htn)", "the '(:htn' at line 7, column 3 is still open"]),
    ("(:init", "(:method m :task (serve coffee) :subtasks ())\n  (:init", ["methods belong in a domain file"]),
])
def test_problem_syntax_errors(old, new, words):
    text = syntax_error(broken(old, new, PROBLEM)).render()
    for w in words:
        assert w in text


def test_a_network_section_outside_a_method_is_named():
    text = broken(":effect (hot-water))", ":effect (hot-water) :subtasks (and (grind)))")
    d = syntax_error(text)
    assert d.message.startswith("unexpected ':subtasks': it belongs in a (:method ...)") and "PDDL" not in d.message


def test_htn_requirements_are_known_and_misspellings_suggested():
    assert check_htn(parse(DOMAIN, "d.hddl"), parse(PROBLEM, "p.hddl")) == []
    warnings = check_htn(parse(broken(":hierarchy", ":hierachy"), "d.hddl"))
    (w,) = warnings
    assert "unknown requirement ':hierachy'" in w.render() and "did you mean ':hierarchy'?" in w.render()


def test_htn_requirements_in_a_pddl_file_say_why_they_are_not_used():
    from tampcli.lang import check, parse_text

    domain = parse_text("(define (domain d) (:requirements :strips :hierarchy) (:predicates (p)) "
                        "(:action a :parameters () :precondition (p) :effect (not (p))))", "d.pddl")
    (w,) = check(domain)
    assert "':hierarchy' is HDDL's" in w.render() and "unknown" not in w.render()


def test_plan_prints_the_checker_warnings(tmp_path, capsys):
    from tampcli.cli import main

    domain = tmp_path / "domain.hddl"
    domain.write_text(broken(":hierarchy", ":hierachy"))
    with pytest.raises(SystemExit) as info:
        main(["plan", str(domain), str(COFFEE / "problem.hddl")])
    assert info.value.code == 0 and "did you mean ':hierarchy'?" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["plan", "--strict", str(domain), str(COFFEE / "problem.hddl")])
    assert info.value.code != 0


@pytest.mark.parametrize("flags", [("-H", "hff"), ("-p", "htn-gbfs(hff)"), ("--lazy",), ("-p", "htn-lifted", "--seed", "1"),
                                   ("-p", "htn-gbfs(cost_type=one)")])
def test_search_flags_the_htn_planners_do_not_take_are_usage_errors(capsys, flags):
    from tampcli import exitcodes
    from tampcli.cli import main

    with pytest.raises(SystemExit) as info:
        main(["plan", str(COFFEE / "domain.hddl"), str(COFFEE / "problem.hddl"), *flags])
    out = capsys.readouterr()
    assert info.value.code == exitcodes.USAGE_ERROR
    assert "not for the HTN planner" in out.err and out.out == ""
    assert ("htn-dfs-random takes --seed" in out.err) == ("--seed" in flags)


def test_the_memory_limit_holds_for_htn_planning(capsys, monkeypatch):
    import tampcli.htn.planners
    from tampcli import exitcodes
    from tampcli.cli import main

    def out_of_memory(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(tampcli.htn.planners, "plan_loaded", out_of_memory)
    with pytest.raises(SystemExit) as info:
        main(["plan", str(COFFEE / "domain.hddl"), str(COFFEE / "problem.hddl"), "--memory-limit", "1G"])
    assert info.value.code == exitcodes.OUT_OF_MEMORY
    assert "memory limit" in capsys.readouterr().err


def test_htn_dfs_random_takes_the_seed(capsys):
    # its method order is the seed's: the same seed gives the same search, another seed another
    import json

    from cli_support import tamp
    from htn_helpers import DATA

    files = (DATA / "transport" / "domain.hddl", DATA / "transport" / "p01.hddl")
    runs = []
    for seed in ("1", "2", "1"):
        code, out, _ = tamp(capsys, "plan", *files, "-p", "htn-dfs-random", "--seed", seed, "--json")
        assert code == 0
        run = json.loads(out)
        runs.append((run["statistics"]["seed"], run["statistics"]["expanded"], json.dumps(run["plan"])))
    assert runs[0] == runs[2] and runs[0][1:] != runs[1][1:]
    assert [r[0] for r in runs] == [1, 2, 1]
