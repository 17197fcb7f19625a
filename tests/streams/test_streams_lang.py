"""Stream files: the grammar, the model it builds, located errors, and checks against the domain."""
from __future__ import annotations

import pytest

from tampcli.lang import Reporter, SourceError, parse_text
from tampcli.lang.checks import check_domain
from tampcli.lang.model import Atom
from tampcli.lang.stream_checks import check_streams
from tampcli.lang.stream_model import StreamFile
from tampcli.streams.loading import complete_domain

DOMAIN = """(define (domain d) (:requirements :strips)
  (:predicates (block ?b) (pose ?b ?p) (at ?b ?p) (kin ?b ?p ?q))
  (:functions (dist ?p ?q))
  (:action move :parameters (?b ?p ?q) :precondition (and (at ?b ?p) (kin ?b ?p ?q))
     :effect (and (at ?b ?q) (not (at ?b ?p)) (increase (total-cost) (dist ?p ?q)))))"""


def parse(text: str, name: str = "s.pddl"):
    return parse_text(text, name, grammar="stream")


PROBLEM = "(define (problem p) (:domain d) (:init (block a)))"


def check(streams_text: str, domain_text: str = DOMAIN, problem_text: str = PROBLEM) -> list:
    """The errors of checking a stream file as the loader does: the domain completed by the streams."""
    domain = parse_text(domain_text, "d.pddl")
    streams = parse(streams_text)
    problem = parse_text(problem_text, "p.pddl")
    reporter = Reporter(sources={"d.pddl": domain_text, "s.pddl": streams_text})
    check_domain(complete_domain(domain, streams, problem), reporter)
    check_streams(domain, streams, reporter, problem)
    return [d for d in reporter.diagnostics if d.severity == "error"]


def test_every_item_kind_builds_its_model():
    f = parse("""(define (stream s)
      (:stream sample :inputs (?b) :domain (block ?b) :outputs (?p) :certified (and (pose ?b ?p)))
      (:stream test :inputs (?b ?p) :domain (and (block ?b) (pose ?b ?p)) :fluents (at) :certified (ok ?b ?p))
      (:function (dist ?p ?q) (and (pose ?b ?p)))
      (:predicate (blocked ?b) (block ?b))
      (:rule :inputs (?b ?p) :domain (pose ?b ?p) :certified (block ?b)))""")
    assert isinstance(f, StreamFile) and f.name == "s"
    sample, test = f.streams
    assert sample.input_names == ("?b",) and sample.output_names == ("?p",) and not sample.is_test
    assert sample.certified == (Atom("pose", ("?b", "?p")),)
    assert test.is_test and test.fluents == ("at",)
    assert f.functions[0].name == "dist" and f.functions[0].input_names == ("?p", "?q")
    assert f.predicates[0].name == "blocked" and f.rules[0].certified == (Atom("block", ("?b",)),)
    assert f.certified_predicates() == {"pose", "ok", "block", "blocked"}


def test_keyword_items_come_in_any_order_and_names_are_lower_case():
    f = parse("(define (stream S) (:stream Gen :certified (Pose ?B ?P) :outputs (?P) :domain (Block ?B) :inputs (?B)))")
    s = f.streams[0]
    assert (s.name, s.input_names, s.output_names) == ("gen", ("?b",), ("?p",))


def test_empty_outputs_and_domain_are_allowed():
    s = parse("(define (stream s) (:stream t :inputs () :domain () :outputs () :certified (ok)))").streams[0]
    assert s.is_test and s.domain == () and s.inputs == ()


@pytest.mark.parametrize("text, message", [
    ("(define (stream s) (:stream g :inputs (?x) :domain (p ?x)))", "stream 'g' has no :certified"),
    ("(define (stream s) (:stream g :inputs (?x) :inputs (?y) :certified (p ?x)))", ":inputs is given twice"),
    ("(define (stream s) (:stream g :inputs (?x) :domain (not (p ?x)) :certified (q ?x)))",
     ":domain must be a conjunction of atoms"),
    ("(define (stream s) (:rule :inputs (?x) :certified (p ?x)))", "a rule has no :domain"),
])
def test_malformed_streams_are_located_errors(text, message):
    with pytest.raises(SourceError) as info:
        parse(text)
    assert message in info.value.first.message
    assert info.value.first.loc.file == "s.pddl" and info.value.first.loc.line == 1


def test_a_syntax_error_names_its_place():
    with pytest.raises(SourceError) as info:
        parse("(define (stream s)\n  (:stream g :inputs ?x))")
    assert info.value.first.loc.line == 2


@pytest.mark.parametrize("stream, message", [
    ("(:stream g :inputs (?b) :domain (block ?b) :outputs (?b) :certified (pose ?b ?b))",
     "output '?b' is also an input"),
    ("(:stream g :inputs (?b) :domain (block ?b) :outputs (?p ?q) :certified (pose ?b ?p))",
     "output '?q' is in no :certified fact"),
    ("(:stream g :inputs (?b) :domain (block ?b) :outputs (?p) :certified (pose ?b ?z))",
     "variable '?z' in :certified is neither an input nor an output"),
    ("(:stream g :inputs (?b ?c) :domain (block ?b) :outputs (?p) :certified (pose ?b ?p))",
     "input '?c' is in no :domain fact"),
    ("(:stream g :inputs (?b) :domain (blok ?b) :outputs (?p) :certified (pose ?b ?p))", "unknown predicate 'blok'"),
    ("(:stream g :inputs (?b) :domain (block ?b ?b) :outputs (?p) :certified (pose ?b ?p))",
     "predicate 'block' takes 1 argument(s)"),
    ("(:stream g :inputs (?b) :domain (block ?b) :outputs (?p) :certified (at ?b ?p))",
     "'at' is certified here, but actions change it"),
    ("(:stream g :inputs (?b) :domain (block ?b) :fluents (where) :certified (ok ?b))",
     "fluent 'where' is not a predicate of the domain"),
])
def test_check_errors(stream, message):
    errors = check(f"(define (stream s) {stream})")
    assert any(message in e.message for e in errors), [e.message for e in errors]


def test_unknown_predicate_suggests_the_close_one_and_points_at_it():
    errors = check("(define (stream s)\n"
                   "  (:stream g :inputs (?b) :domain (blok ?b) :outputs (?p) :certified (pose ?b ?p)))")
    (error,) = errors
    assert error.hint == "did you mean 'block'?"
    assert (error.loc.line, error.loc.col) == (2, 36)


def test_a_function_the_domain_uses_must_be_declared_somewhere():
    domain = DOMAIN.replace("(:functions (dist ?p ?q))", "")
    errors = check("(define (stream s) (:stream g :inputs (?b) :domain (block ?b) :outputs (?p) "
                   ":certified (pose ?b ?p)))", domain)
    assert any("function 'dist' is used in the domain but declared neither there nor in the stream file" in e.message
               for e in errors)
    ok = check("(define (stream s) (:function (dist ?p ?q) (and (pose ?b ?p))))", domain)
    assert not [e for e in ok if "dist" in e.message]


def test_without_a_problem_an_undeclared_domain_fact_is_a_warning():
    domain = parse_text(DOMAIN, "d.pddl")
    streams = parse("(define (stream s) (:stream g :inputs (?b) :domain (movable ?b) :outputs (?p) "
                    ":certified (pose ?b ?p)))")
    reporter = Reporter()
    check_streams(domain, streams, reporter)
    assert reporter.error_count == 0
    assert "only the initial state can make it true" in reporter.warnings[0].message


def test_predicates_only_streams_use_need_no_declaration():
    assert check("(define (stream s) (:stream g :inputs (?b) :domain (block ?b) :outputs (?g) "
                 ":certified (and (grasp ?b ?g) (graspable ?b))))") == []
