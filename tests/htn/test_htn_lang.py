"""HDDL: the grammar and model (tasks, methods, networks), located syntax errors, HTN checks."""
import pytest
from htn_helpers import DATA, errors_of, feature, parse

from tampcli.htn.load import is_hddl, load_htn, parse_htn_domain
from tampcli.lang.errors import SourceError
from tampcli.lang.hddl_model import HtnDomain, HtnProblem, Subtask, TypeConstraint
from tampcli.lang.model import And, Atom, Domain, Not

DOMAIN = """(define (domain d)
  (:requirements :typing :hierarchy :equality)
  (:types thing)
  (:predicates (p ?x - thing) (q ?x - thing))
  (:task top :parameters (?x - thing))
  (:task sub :parameters (?x - thing))
  (:method m-top
    :parameters (?x ?y - thing)
    :task (top ?x)
    :precondition (p ?x)
    :subtasks (and (a (sub ?x)) (b (act ?y)) (c (act ?x)))
    :ordering (and (< a b) (< a c))
    :constraints (and (not (= ?x ?y))))
  (:method m-sub
    :parameters (?x - thing)
    :task (sub ?x)
    :ordered-subtasks (and (act ?x) (act ?x)))
  (:action act :parameters (?x - thing) :precondition (p ?x) :effect (q ?x)))
"""
PROBLEM = """(define (problem pr) (:domain d)
  (:objects o1 o2 - thing)
  (:htn :parameters (?z - thing) :ordered-tasks (and (top o1) (top ?z)))
  (:init (p o1) (p o2))
  (:goal (q o1)))
"""


def test_domain_model():
    d = parse(DOMAIN)
    assert isinstance(d, HtnDomain) and isinstance(d, Domain)
    assert [t.name for t in d.tasks] == ["top", "sub"] and d.tasks[0].arity == 1
    m = d.methods[0]
    assert (m.name, m.task, m.task_args) == ("m-top", "top", ("?x",))
    assert m.precondition == Atom("p", ("?x",))
    assert m.network.subtasks == (Subtask("a", "sub", ("?x",)), Subtask("b", "act", ("?y",)),
                                  Subtask("c", "act", ("?x",)))
    assert m.network.ordering == (("a", "b"), ("a", "c")) and not m.network.total_order
    assert m.network.constraints == And((Not(Atom("=", ("?x", "?y"))),))
    ordered = d.methods[1].network
    assert ordered.ordered and ordered.total_order
    assert [s.named for s in ordered.subtasks] == [False, False]
    assert ordered.ordering == ((ordered.subtasks[0].id, ordered.subtasks[1].id),)
    assert [a.name for a in d.actions] == ["act"]


def test_problem_model():
    p = parse(PROBLEM)
    assert isinstance(p, HtnProblem) and p.has_goal
    assert [t.name for t in p.htn_params] == ["?z"]
    assert [(s.task, s.args) for s in p.htn.subtasks] == [("top", ("o1",)), ("top", ("?z",))]
    assert p.htn.total_order and p.init[0] == Atom("p", ("o1",))


def test_synonyms_and_sortof_parse_alike():
    d = parse_htn_domain(feature("synonymes")[0])
    nets = {m.name: m.network for m in d.methods}
    assert [s.task for s in nets["sequence1"].subtasks] == [s.task for s in nets["sequence2"].subtasks]
    assert nets["sequence3"].total_order and nets["sequence4"].ordered
    sortof = parse_htn_domain(feature("sortof")[0]).methods[0].network
    assert sortof.type_constraints == (TypeConstraint("?b", "a"),)


def test_reversed_ordering_and_empty_constraints():
    text = DOMAIN.replace("(< a b) (< a c)", "(> b a)").replace(":constraints (and (not (= ?x ?y)))",
                                                               ":constraints ( )")
    m = parse(text).methods[0]
    assert m.network.ordering == (("a", "b"),) and m.network.constraints == And(())


def test_htn_after_or_before_init_and_without_htn():
    p = parse("(define (problem p) (:domain d) (:init (p o1)) (:htn :tasks (and (t1 (top o1)))))")
    assert p.htn.subtasks[0].id == "t1"
    assert parse("(define (problem p) (:domain d) (:init) (:goal (p o1)))").htn is None


@pytest.mark.parametrize("text, where, words", [
    ("(define (domain d) (:method m :parameters (?x) :subtasks (and (a ?x))))", (1, 20), "has no :task"),
    ("(define (domain d) (:method m :task (t) :subtasks (a) :tasks (b)))", (1, 62), "two :subtasks sections"),
    ("(define (domain d) (:method m :task (t) :ordering (<= a b)))", (1, 52), "not an ordering relation"),
    ("(define (domain d) (:method m :task (t) :subtask (and (a))))", (1, 41), "did you mean ':subtasks'"),
    ("(define (problem p) (:domain d) (:htn :tasks (and (t1 (a))) (:init))", (1, 61), "unexpected '('"),
])
def test_syntax_errors_are_located_and_worded(text, where, words):
    with pytest.raises(SourceError) as exc:
        parse(text)
    d = exc.value.first
    assert (d.loc.line, d.loc.col) == where
    assert words in d.render()


def test_every_copied_file_parses_and_checks():
    for folder in sorted(p for p in DATA.iterdir() if p.is_dir()):
        for prob in folder.glob("*.hddl"):
            if "domain" in prob.stem:
                continue
            dom = next(d for d in (folder / f"domain-{prob.name}", folder / "domain.hddl",
                                   folder / f"{prob.stem}-domain.hddl") if d.exists())
            domain, problem, _ = load_htn(dom, prob)
            assert (domain.methods or domain.actions) and problem.htn is not None


def test_detects_hddl_by_extension_or_content(tmp_path):
    assert is_hddl(DATA / "transport" / "p01.hddl")
    hidden = tmp_path / "problem.pddl"
    hidden.write_text("; (:htn in a comment does not count\n(define (problem p) (:domain d) (:init))")
    assert not is_hddl(hidden)
    hidden.write_text("(define (problem p) (:domain d) (:HTN :tasks (t)) (:init))")
    assert is_hddl(hidden)


# --------------------------------------------------------------------------- checks


def _first(errors):
    assert errors, "expected an error"
    return errors[0]


def test_benign_domain_and_problem_check_clean():
    assert errors_of(DOMAIN, PROBLEM) == []


def test_undefined_subtask_is_an_error_at_its_name():
    e = _first(errors_of(DOMAIN.replace("(b (act ?y))", "(b (akt ?y))")))
    assert "d.hddl:11:" in e and "undefined task 'akt'" in e and "did you mean 'act'" in e
    assert "in method 'm-top'" in e


def test_method_for_undefined_task_or_for_an_action():
    assert "undefined task 'tpo'" in _first(errors_of(DOMAIN.replace(":task (top ?x)", ":task (tpo ?x)")))
    assert "which is an action" in _first(errors_of(DOMAIN.replace(":task (sub ?x)", ":task (act ?x)")))


def test_ordering_id_not_declared():
    e = _first(errors_of(DOMAIN.replace("(< a c)", "(< a d)")))
    assert "subtask id 'd' is used in :ordering but not declared" in e and "d.hddl:12:" in e


def test_cyclic_ordering_names_the_cycle():
    e = _first(errors_of(DOMAIN.replace("(< a b) (< a c)", "(< a b) (< b c) (< c a)")))
    assert "the ordering is cyclic: a < b < c < a" in e


def test_method_parameters_must_cover_the_task():
    e = _first(errors_of(DOMAIN.replace(":parameters (?x ?y - thing)\n    :task (top ?x)",
                                        ":parameters (?y - thing)\n    :task (top ?x)")))
    assert "argument '?x' of the method's task is not a parameter of method 'm-top'" in e


def test_arity_types_and_duplicates():
    assert "task 'sub' takes 1 argument" in _first(errors_of(DOMAIN.replace("(a (sub ?x))", "(a (sub ?x ?y))")))
    assert "subtask id 'a' is declared twice" in _first(errors_of(DOMAIN.replace("(b (act ?y))", "(a (act ?y))")))
    assert "method 'm-sub' is defined twice" in _first(errors_of(DOMAIN.replace(
        "(:action act", "(:method m-sub :parameters (?x - thing) :task (sub ?x))\n  (:action act")))
    assert "both as a compound task and as an action" in _first(errors_of(DOMAIN.replace(
        "(:task sub :parameters (?x - thing))", "(:task sub :parameters (?x - thing)) (:task act)")))


def test_precondition_and_problem_network_are_checked():
    assert "undefined predicate 'pp'" in _first(errors_of(DOMAIN.replace(":precondition (p ?x)",
                                                                        ":precondition (pp ?x)")))
    assert "undefined object 'o3'" in _first(errors_of(DOMAIN, PROBLEM.replace("(top ?z)", "(top o3)")))
    assert "unbound variable '?w'" in _first(errors_of(DOMAIN, PROBLEM.replace("(top ?z)", "(top ?w)")))


def test_hierarchy_requirements_are_not_warned_about():
    domain = parse(DOMAIN.replace(":hierarchy", ":hierarchy :method-preconditions"), "d.hddl")
    from tampcli.htn.load import check_htn

    assert [w.message for w in check_htn(domain, parse(PROBLEM, "p.hddl"))] == []
