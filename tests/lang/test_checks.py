"""Semantic checks: what real files do must pass; what is wrong must be found, all of it, located."""
from __future__ import annotations

from pathlib import Path

import pytest

from tampcli.lang import Reporter, SourceError, check, parse_text
from tampcli.lang.checks import check_domain, check_problem, expand_requirements

DATA = Path(__file__).resolve().parent.parent / "data"


def ipc_pairs():
    for folder in sorted(p for p in DATA.iterdir() if p.is_dir()):
        for problem in sorted(folder.glob("p[0-9]*.pddl")):
            own = folder / f"domain-{problem.name}"
            yield (own if own.exists() else folder / "domain.pddl"), problem


def diagnostics(domain_text: str, problem_text: str | None = None, *, strict=False, limit=20, **options):
    """Every diagnostic of checking the texts (errors and warnings), as (severity, line, col, message)."""
    sources = {"d.pddl": domain_text}
    domain = parse_text(domain_text, "d.pddl")
    reporter = Reporter(sources=sources, strict=strict, limit=limit)
    check_domain(domain, reporter)
    if problem_text is not None:
        sources["p.pddl"] = problem_text
        check_problem(domain, parse_text(problem_text, "p.pddl"), reporter, **options)
    return [(d.severity, d.loc.line if d.loc else None, d.loc.col if d.loc else None, d.message)
            for d in reporter.diagnostics]


def errors(*args, **kwargs):
    return [d for d in diagnostics(*args, **kwargs) if d[0] == "error"]


# --------------------------------------------------------------------------- real files pass


@pytest.mark.parametrize("domain,problem", list(ipc_pairs()), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_ipc_files_check_without_errors(domain, problem):
    d, p = domain.read_text(), problem.read_text()
    assert errors(d, p) == []


def test_pddl_1_2_unary_predicates_as_types_are_a_warning():
    # miconic-fulladl's IPC-2000 original quantifies over `?p - conflict_A`, a predicate
    text = (DATA / "miconic-fulladl" / "orig-domain.pddl").read_text()
    found = diagnostics(text)
    assert not [d for d in found if d[0] == "error"]
    assert ("warning", 51, 15, "the unary predicate 'conflict_a' is used as a type (PDDL 1.2 style)") in found


DOMAIN = """(define (domain d)
  (:requirements :strips :typing)
  (:types vehicle place - object
          truck - vehicle
          car - vehicle
          amphibian - car
          amphibian - boat
          boat - vehicle)
  (:constants depot - place)
  (:predicates (at ?v - vehicle ?p - place) (wet ?b - boat) (fast ?c - (either car boat)) (in ?x ?x))
  (:action sail
    :parameters (?c - car ?p - place)
    :precondition (wet ?c)
    :effect (at ?c depot)))
"""


def test_multiple_inheritance_lets_a_car_variable_be_a_boat():
    assert errors(DOMAIN) == []  # a car can be wet: the amphibian is both


def test_disjoint_types_cannot_match():
    text = DOMAIN.replace("(wet ?c)", "(wet ?p)")
    assert errors(text) == [
        ("error", 13, 24, "variable '?p' has type 'place', but argument 1 of predicate 'wet' has type 'boat'")]


def test_either_types_and_supertypes_match_when_they_overlap():
    text = DOMAIN.replace("(wet ?c)", "(and (fast ?c) (at ?c ?p))").replace("(?c - car", "(?c - vehicle")
    assert errors(text) == []


PROBLEM = """(define (problem p) (:domain d)
  (:objects t1 - truck c1 - car a1 - amphibian home - place)
  (:init (at t1 home) (wet a1) (fast c1) (fast a1) (in t1 home))
  (:goal (at c1 depot)))
"""


def test_init_objects_must_be_of_the_type():
    assert errors(DOMAIN, PROBLEM) == []
    broken = PROBLEM.replace("(wet a1)", "(wet c1)").replace("(fast c1)", "(fast t1)")
    assert errors(DOMAIN, broken) == [
        ("error", 3, 28, "object 'c1' has type 'car', but argument 1 of predicate 'wet' has type 'boat'"),
        ("error", 3, 38, "object 't1' has type 'truck', but argument 1 of predicate 'fast' has type "
                         "'(either car boat)'"),
    ]


def test_init_atoms_passed_by_their_sets_of_admitted_objects_are_those_check_atom_passes(monkeypatch):
    """:init's atoms are checked by the objects each parameter admits (_ground_atom_fits), the rest
    by check_atom: every atom the domain's predicates (and one it lacks) can be written with, over
    the objects, a constant, an undeclared name and a variable, gets the same diagnostics as
    check_atom alone gives it."""
    import itertools

    from tampcli.lang import checks

    terms = ["t1", "c1", "a1", "home", "depot", "nowhere", "?x"]
    atoms = [f"({name} {' '.join(args)})" for name, arity in (("at", 2), ("wet", 1), ("fast", 1), ("in", 2), ("gone", 1))
             for args in itertools.product(terms, repeat=arity)]
    atoms += ["(wet)", "(at t1 home home)"]
    problem = PROBLEM.replace("(:init (at t1 home) (wet a1) (fast c1) (fast a1) (in t1 home))",
                              "(:init " + " ".join(atoms) + ")")
    found = diagnostics(DOMAIN, problem, limit=10_000)
    monkeypatch.setattr(checks._Checker, "_ground_atom_fits", lambda self, atom: False)
    assert found == diagnostics(DOMAIN, problem, limit=10_000)
    assert len([d for d in found if d[0] == "error"]) > len(atoms) // 2      # most are wrong somewhere


def test_untyped_strips_domains_take_any_object():
    text = "(define (domain u) (:predicates (on ?x ?y)) (:action a :parameters (?x ?y) :effect (on ?x ?y)))"
    problem = "(define (problem p) (:domain u) (:objects a b) (:init (on a b)) (:goal (on b a)))"
    assert diagnostics(text, problem) == []


def test_type_and_predicate_may_share_a_name():
    text = ("(define (domain t) (:requirements :typing) (:types temperature) (:predicates (temperature ?t - temperature))"
            " (:action a :parameters (?t - temperature) :effect (temperature ?t)))")
    assert diagnostics(text) == []


def test_type_declared_twice_under_the_same_parent_is_a_warning():
    text = "(define (domain t) (:requirements :typing) (:types a - object a - object) (:predicates (p ?x - a)))"
    assert diagnostics(text) == [
        ("warning", 1, 63, "type 'a' is declared twice with the same parent (first at line 1, column 52)")]


def test_every_error_is_found_in_one_pass_up_to_the_limit():
    atoms = " ".join(f"(q{i} ?x)" for i in range(30))
    text = f"(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :precondition (and {atoms})))"
    assert len(errors(text)) == 20
    assert len(errors(text, limit=5)) == 5
    assert len(errors(text, limit=100)) == 30


def test_constant_redeclared_as_object_is_only_a_warning():
    problem = PROBLEM.replace("home - place)", "home depot - place)")
    assert diagnostics(DOMAIN, problem) == [
        ("warning", 2, 53, "object 'depot' is already a constant of the domain")]
    assert errors(DOMAIN, problem, strict=True) == []


def test_variables_of_a_quantifier_are_bound_only_inside_it():
    text = """(define (domain q) (:requirements :adl)
  (:predicates (p ?x) (r ?x ?y))
  (:action a :parameters (?x)
    :precondition (and (exists (?y) (r ?x ?y)) (forall (?z) (imply (p ?z) (r ?z ?x))))
    :effect (and (forall (?w) (when (p ?w) (not (p ?w)))) (p ?y))))"""
    assert errors(text) == [
        ("error", 5, 62, "unbound variable '?y': it is neither a parameter of the action nor bound by an "
                         "enclosing forall or exists")]


def test_unbound_variable_in_a_derived_predicate():
    text = """(define (domain dp) (:requirements :derived-predicates)
  (:predicates (p ?x) (q ?x))
  (:derived (q ?x) (p ?y)))"""
    assert errors(text) == [
        ("error", 3, 23, "unbound variable '?y': it is neither a parameter of the derived predicate nor bound "
                         "by an enclosing forall or exists")]


# --------------------------------------------------------------------------- requirements


FEATURES = """(define (domain f) (:requirements :strips)
  (:predicates (p ?x) (q ?x))
  (:action a :parameters (?x)
    :precondition (and (not (p ?x)) (or (p ?x) (q ?x)) (exists (?y) (q ?y)) (forall (?z) (q ?z)) (not (= ?x ?x)))
    :effect (and (when (p ?x) (q ?x)) (forall (?w) (p ?w)))))"""


def test_features_without_their_requirement_are_warnings():
    found = diagnostics(FEATURES)
    assert [d for d in found if d[0] == "error"] == []
    assert [(line, col, message) for _, line, col, message in found] == [
        (4, 24, "a negative condition '(not ...)' used without the requirement :negative-preconditions or "
                ":disjunctive-preconditions"),
        (4, 37, "a disjunction 'or' used without the requirement :disjunctive-preconditions"),
        (4, 56, "an existential quantifier 'exists' used without the requirement :existential-preconditions"),
        (4, 77, "a universal quantifier 'forall' used without the requirement :universal-preconditions"),
        (4, 103, "equality '=' used without the requirement :equality"),
        (5, 18, "a conditional effect 'when' used without the requirement :conditional-effects"),
    ]


def test_features_without_their_requirement_are_errors_under_strict():
    assert len(errors(FEATURES, strict=True)) == 6


def test_adl_implies_its_parts():
    assert diagnostics(FEATURES.replace(":strips", ":adl")) == []
    assert expand_requirements([":adl"]) >= {":existential-preconditions", ":universal-preconditions",
                                             ":conditional-effects", ":equality", ":typing"}


def test_quantified_preconditions_implies_both_quantifiers():
    text = FEATURES.replace(":strips", ":strips :quantified-preconditions :disjunctive-preconditions :equality "
                                       ":conditional-effects")
    assert diagnostics(text) == []


def test_typing_derived_predicates_and_action_costs_need_their_requirements():
    text = """(define (domain r)
  (:types block)
  (:predicates (p ?x - block) (q ?x - block))
  (:functions (total-cost) - number)
  (:derived (q ?x - block) (p ?x))
  (:action a :parameters (?x - block) :effect (and (p ?x) (increase (total-cost) 1))))"""
    assert [message for _, _, _, message in diagnostics(text)] == [
        "a :types section used without the requirement :typing",
        "a derived predicate ':derived' used without the requirement :derived-predicates",
        "an action cost '(increase (total-cost) ...)' used without the requirement :action-costs or "
        ":numeric-fluents",
    ]


def test_unknown_and_unsupported_requirements_are_warnings():
    text = "(define (domain r) (:requirements :strips :negative-precondition :durative-actions) (:predicates (p)))"
    found = diagnostics(text)
    assert found == [
        ("warning", 1, 43, "unknown requirement ':negative-precondition'"),
        ("warning", 1, 66, "requirement ':durative-actions' is not supported by tamp"),
    ]


def test_unknown_requirement_gets_a_did_you_mean():
    domain = parse_text("(define (domain r) (:requirements :negative-precondition) (:predicates (p)))", "r.pddl")
    warnings = check(domain)
    assert warnings[0].hint == "did you mean ':negative-preconditions'?"


# --------------------------------------------------------------------------- numeric fluents and costs


NUMERIC = """(define (domain n) (:requirements :strips :numeric-fluents)
  (:predicates (at ?x))
  (:functions (fuel ?v) (distance ?a ?b) (total-cost))
  (:action go :parameters (?v ?a ?b)
    :precondition (and (at ?a) (>= (fuel ?v) (distance ?a ?b)))
    :effect (and (at ?b) (decrease (fuel ?v) (* 2 (distance ?a ?b))) (assign (total-cost) 0))))"""


def test_numeric_fluents_parse_and_check():
    assert diagnostics(NUMERIC) == []
    problem = """(define (problem p) (:domain n) (:objects v a b)
  (:init (at a) (= (fuel v) 10) (= (distance a b) 3))
  (:goal (and (at b) (> (fuel v) 1))) (:metric minimize (total-cost)))"""
    assert diagnostics(NUMERIC, problem) == []


def test_function_arity_is_checked_everywhere():
    text = NUMERIC.replace("(>= (fuel ?v) (distance ?a ?b))", "(>= (fuel) (distance ?a ?b ?v))")
    assert [(line, col, message) for _, line, col, message in errors(text)] == [
        (5, 37, "function 'fuel' takes 1 argument, but 0 arguments are given here"),
        (5, 59, "function 'distance' takes 2 arguments, but 3 arguments are given here"),
    ]
    problem = "(define (problem p) (:domain n) (:objects v) (:init (= (fuel v v) 10)) (:goal (at v)))"
    assert errors(NUMERIC, problem) == [
        ("error", 1, 64, "function 'fuel' takes 1 argument, but 2 arguments are given here")]


def test_undeclared_total_cost_is_a_warning():
    # PDDLStream domains increase total-cost without declaring it
    text = "(define (domain c) (:predicates (p)) (:action a :parameters () :effect (and (p) (increase (total-cost) 1))))"
    assert diagnostics(text) == [
        ("warning", 1, 81, "an action cost '(increase (total-cost) ...)' used without the requirement "
                           ":action-costs or :numeric-fluents"),
        ("warning", 1, 92, "'total-cost' is used but not declared in :functions"),
    ]


def test_predicates_declared_elsewhere_and_objects_named_only_in_init():
    # what a PDDLStream problem does: streams certify `cash`, numbers are objects
    domain = "(define (domain s) (:predicates (has ?p ?c)) (:action a :parameters (?p ?c) :effect (has ?p ?c)))"
    problem = "(define (problem s) (:domain s) (:init (has me 2) (cash 2)) (:goal (has me 3)))"
    assert [m for _, _, _, m in errors(domain, problem)] == [
        "undefined object 'me'", "a number, 2, where an object name is expected", "undefined predicate 'cash'",
        "a number, 2, where an object name is expected", "undefined object 'me'",
        "a number, 3, where an object name is expected"]
    assert errors(domain, problem, extra_predicates={"cash": 1}, objects_from_init=True) == [
        ("error", 1, 76, "a number, 3, where an object name is expected")]


def test_checks_without_source_text_point_at_the_expression():
    domain = parse_text("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :effect (p ?x ?x)))", "d")
    with pytest.raises(SourceError) as info:
        check(domain)  # no sources: the '(' of the atom is the best location there is
    assert (info.value.first.loc.line, info.value.first.loc.col) == (1, 77)
