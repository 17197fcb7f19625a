"""The writer (model -> canonical PDDL) and `tamp fmt`."""
from __future__ import annotations

import os
import stat
import sys
from pathlib import Path

import pytest

from tampcli import exitcodes
from tampcli.cli import main
from tampcli.lang import parse_file, parse_text
from tampcli.lang.model import (
    And, AndEffect, Arithmetic, Atom, Comparison, Forall, FunctionTerm, Not, Number, NumericEffect, Or,
    TypedName, WhenEffect,
)
from tampcli.lang.parser import MAX_NESTING
from tampcli.lang.writer import (
    WIDTH, write, write_domain, write_effect, write_expression, write_formula, write_number, write_problem,
    write_typed,
)

DATA = Path(__file__).resolve().parent.parent / "data"
# the IPC domains copied from ../shared/benchmarks/classical (other folders of tests/data are tamp's own)
IPC_DOMAINS = (
    "blocks", "briefcaseworld", "childsnack", "depots", "elevators", "freecell", "gripper", "logistics00",
    "miconic-fulladl", "mprime", "parcprinter", "psr-middle", "rovers", "satellite", "schedule", "sokoban",
    "storage", "visitall",
)
IPC_FILES = sorted(p for d in IPC_DOMAINS for p in (DATA / d).glob("*.pddl"))


def roundtrip(text: str, name: str = "edge.pddl"):
    """(model, written text), after checking the round trip and idempotence."""
    model = parse_text(text, name)
    written = write(model)
    again = parse_text(written, name + " (written)")
    assert again == model
    assert write(again) == written
    return model, written


# --------------------------------------------------------------------------- the IPC files in tests/data


def test_every_ipc_domain_has_files():
    domains = {p.parent.name for p in IPC_FILES}
    assert domains == set(IPC_DOMAINS)
    for d in domains:
        names = [p.name for p in IPC_FILES if p.parent.name == d]
        assert any(n.startswith("domain") for n in names) and any(n.startswith("p") for n in names), d


@pytest.mark.parametrize("path", IPC_FILES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_ipc_file_round_trips(path):
    model = parse_file(path)
    written = write(model)
    again = parse_text(written, f"{path} (written)")
    assert again == model
    assert write(again) == written
    assert written.endswith(")\n") and not written.endswith("\n\n")
    assert written == written.lower()
    assert "\t" not in written and "\r" not in written
    for line in written.splitlines():
        assert line == line.rstrip()
        assert len(line) <= WIDTH, line
        indent = len(line) - len(line.lstrip(" "))
        assert indent % 2 == 0, line


@pytest.mark.parametrize("path", IPC_FILES[:6], ids=lambda p: f"{p.parent.name}/{p.name}")
def test_canonical_file_is_a_fixed_point_of_fmt(path, tmp_path, capsys):
    target = tmp_path / path.name
    target.write_text(write(parse_file(path)))
    assert run(["fmt", "--check", str(target)]) == exitcodes.SUCCESS
    assert run(["fmt", str(target)]) == exitcodes.SUCCESS
    assert capsys.readouterr().out == target.read_text()


# --------------------------------------------------------------------------- the canonical form, exactly

MESSY_DOMAIN = """; a comment
(DEFINE (DOMAIN Toy)
  (:predicates (ON ?x - block ?y - block) (clear ?x - block)
     (holding ?x - block))
  (:requirements :strips :typing)
  (:action Stack :parameters (?x - block ?y - block)
    :precondition (AND (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (on ?x ?y) (clear ?x)))
  (:types block)
  (:predicates (handempty))
)"""

CANONICAL_DOMAIN = """\
(define (domain toy)
  (:requirements :strips :typing)
  (:types block)
  (:predicates
    (on ?x ?y - block)
    (clear ?x - block)
    (holding ?x - block)
    (handempty))

  (:action stack
    :parameters (?x ?y - block)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (on ?x ?y) (clear ?x)))
)
"""

MESSY_PROBLEM = """(define (problem T1) (:domain toy)
  (:goal (and (on a b) (on b c)))
  (:init (= (total-cost) 0.0) (clear a) (on a b) (= (f a) 2.50))
  (:objects a - block b - block c - block t - table)
  (:metric minimize (total-cost)))"""

CANONICAL_PROBLEM = """\
(define (problem t1)
  (:domain toy)
  (:objects a b c - block t - table)
  (:init
    (clear a)
    (on a b)
    (= (total-cost) 0)
    (= (f a) 2.5))
  (:goal (and (on a b) (on b c)))
  (:metric minimize (total-cost))
)
"""


def test_domain_canonical_text():
    model, written = roundtrip(MESSY_DOMAIN)
    assert written == CANONICAL_DOMAIN
    assert write_domain(model) == written


def test_problem_canonical_text():
    model, written = roundtrip(MESSY_PROBLEM)
    assert written == CANONICAL_PROBLEM
    assert write_problem(model) == written


def test_long_formula_one_conjunct_per_line():
    conjuncts = " ".join(f"(connected-to-the-long-named-place ?x place-{i})" for i in range(4))
    text = f"""(define (domain d) (:predicates (connected-to-the-long-named-place ?x ?y) (p ?x))
      (:action go :parameters (?x) :precondition (and {conjuncts} (or (p ?x) (not (p ?x))))
       :effect (forall (?y) (when (and {conjuncts}) (p ?y)))))"""
    _, written = roundtrip(text)
    assert """\
    :precondition (and
      (connected-to-the-long-named-place ?x place-0)
      (connected-to-the-long-named-place ?x place-1)
      (connected-to-the-long-named-place ?x place-2)
      (connected-to-the-long-named-place ?x place-3)
      (or (p ?x) (not (p ?x))))
    :effect (forall (?y)
      (when
        (and
          (connected-to-the-long-named-place ?x place-0)
""" in written
    assert written.endswith("""\
          (connected-to-the-long-named-place ?x place-3))
        (p ?y))))
)
""")


def test_long_typed_list_one_type_per_line_and_wrapped():
    objects = " ".join(f"loc{i}" for i in range(40))
    text = f"(define (problem p) (:domain d) (:objects r1 r2 - robot {objects} - location) (:init) (:goal (and)))"
    model, written = roundtrip(text)
    lines = written.splitlines()
    start = lines.index("  (:objects")
    assert lines[start + 1] == "    r1 r2 - robot"
    assert lines[start + 2].startswith("    loc0 loc1 ")
    assert lines[start + 3].startswith("    loc")  # the run of locations wraps, indented alike
    assert all(len(line) <= WIDTH for line in lines)
    assert len(model.objects) == 42


def test_init_one_fact_per_line():
    text = "(define (problem p) (:domain d) (:init (a) (b x) (c x y)) (:goal (a)))"
    _, written = roundtrip(text)
    assert "  (:init\n    (a)\n    (b x)\n    (c x y))\n" in written


# --------------------------------------------------------------------------- every construct round-trips

EDGE_DOMAIN = """(define (domain Edge)
 (:requirements :adl :numeric-fluents :derived-predicates :action-costs)
 (:types a b - object c - (either a b) c - b d e f)
 (:constants k1 k2 - a k3 - object k4 - c k5)
 (:predicates (p ?x ?y - a) (q) (r ?x - (either a b) ?y))
 (:functions (f ?x - a) - number (g) (h ?x) - object (total-cost) - number)
 (:action act :parameters (?x ?y - a ?z)
   :precondition (and (= ?x ?y) (not (= ?x k1)) (< (f ?x) -3) (>= (g) (- (f ?y))) (= (g) 2.5) (= (g) h)
      (<= (+ (f ?x) 1 2) (* (g) 1e3)) (= 1 2) (imply (p ?x ?y) (q)) (or) (and)
      (exists (?v - (either a b) ?w) (forall (?u) (r ?u ?v))))
   :effect (and (when (q) (forall (?w) (when (p ?w ?w) (and (not (q)) (increase (g) -2.0)))))
     (assign (f ?x) (/ (g) 3)) (scale-up (total-cost) 1.5) (scale-down (g) 2)
     (decrease (total-cost) (- 4 (- 2 1) -1)) (increase (total-cost) (f ?x))))
 (:action empty :parameters () :precondition () :effect ())
 (:action bare)
 (:action only-effect :parameters (?x) :effect (and))
 (:derived (q) (exists (?v) (p ?v ?v)))
 (:derived (r ?x - a ?y) (or (p ?x ?y) (q)))
)"""

EDGE_PROBLEM = """(define (problem P) (:domain edge) (:requirements :typing :negative-preconditions)
 (:objects o1 - a o2 o3 - (either a b) o4)
 (:init (p o1 o1) (= (f o1) -1.50) (= (g) 1e20) (= (total-cost) 0) (r 3 o1) (r -2.50 o2) (not (q)))
 (:goal (and (not (q)) (forall (?x - a) (imply (p ?x ?x) (exists (?y) (r ?y ?x)))) (> (g) -0.5)))
 (:metric maximize (- (g) (* 2 (total-cost)) (- 1))))"""


def test_edge_domain_round_trips():
    model, written = roundtrip(EDGE_DOMAIN)
    assert [t.name for t in model.types].count("c") == 2  # multiple inheritance survives
    assert "(:types a b - object c - (either a b) c - b d e f)" in written
    assert "(:constants k1 k2 - a k3 - object k4 - c k5)" in written
    assert "(f ?x - a) - number\n    (g)\n    (h ?x) - object\n    (total-cost))" in written
    assert "(< (f ?x) -3)" in written and "(= (g) (h))" in written and "(* (g) 1000)" in written
    assert "(= ?x ?y)" in written and "(or)" in written and "(increase (g) -2)" in written
    assert "(decrease (total-cost) (- 4 (- 2 1) -1))" in written
    assert "(exists (?v - (either a b) ?w) (forall (?u) (r ?u ?v)))" in written
    assert written.count(":precondition (and)") == 3 and written.count(":effect (and)") == 3
    assert "(:derived (q) (exists (?v) (p ?v ?v)))" in written
    assert "(:derived (r ?x - a ?y) (or (p ?x ?y) (q)))" in written


def test_edge_problem_round_trips():
    model, written = roundtrip(EDGE_PROBLEM)
    assert "(:objects o1 - a o2 o3 - (either a b) o4)" in written
    assert "(= (f o1) -1.5)" in written and "(= (g) 1e+20)" in written and "(= (total-cost) 0)" in written
    assert "(r 3 o1)" in written and "(r -2.50 o2)" in written  # numbers as objects stay as spelt
    assert "(> (g) -0.5)" in written
    assert "(:metric maximize (- (g) (* 2 (total-cost)) (- 1)))" in written
    assert model.metric.direction == "maximize"


def test_negation_and_negative_numbers_stay_apart():
    model, written = roundtrip(
        "(define (problem p) (:domain d) (:goal (and (= (f) (- 3)) (= (f) -3) (= (f) (- -3)))))")
    left = [c.right for c in model.goal.parts]
    assert left == [Arithmetic("-", (Number(3),)), Number(-3), Arithmetic("-", (Number(-3),))]
    assert "(= (f) (- 3)) (= (f) -3) (= (f) (- -3))" in written


def test_object_run_before_a_typed_run_keeps_its_type():
    model, written = roundtrip("(define (problem p) (:domain d) (:objects x - object y z - t w) (:goal (and)))")
    assert "(:objects x - object y z - t w)" in written
    assert [o.types for o in model.objects] == [("object",), ("t",), ("t",), ("object",)]


def test_empty_problem_sections():
    _, written = roundtrip("(define (problem p) (:domain d) (:goal ()))")
    assert written == "(define (problem p)\n  (:domain d)\n  (:init)\n  (:goal (and))\n)\n"


def test_minimal_domain():
    _, written = roundtrip("(define (domain d))")
    assert written == "(define (domain d)\n)\n"


@pytest.mark.parametrize("value, text", [
    (3, "3"), (3.0, "3"), (-2.0, "-2"), (2.5, "2.5"), (-0.125, "-0.125"), (0.1, "0.1"), (1e20, "1e+20"),
    (1.5e-7, "1.5e-07"), (12345678901234567890, "12345678901234567890"), (float("inf"), "1e999"),
])
def test_numbers(value, text):
    assert write_number(value) == text
    problem = parse_text(f"(define (problem p) (:domain d) (:init (= (f) {text})) (:goal (and)))")
    assert problem.numeric_init[0].value == value


def test_nan_is_refused():
    with pytest.raises(ValueError):
        write_number(float("nan"))


# --------------------------------------------------------------------------- deep formulas


def _deepest(open_: str, leaf: str, close: str = ")"):
    """The deepest goal the parser takes: the define and :goal take two levels."""
    depth = MAX_NESTING - 2
    return f"(define (problem p) (:domain d) (:goal {open_ * (depth - 1)}{leaf}{close * (depth - 1)}))", depth


@pytest.mark.parametrize("open_", ["(not ", "(and (q) ", "(forall (?x) "])
def test_formula_as_deep_as_the_parser_allows_writes(open_):
    text, depth = _deepest(open_, "(p)")
    problem = parse_text(text)
    written = write(problem)
    again = parse_text(written)
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 20 * depth))  # dataclass == recurses; the writer does not
    try:
        assert again == problem
    finally:
        sys.setrecursionlimit(old)
    assert write(again) == written
    assert written.count("(p)") == 1


def test_writer_does_not_recurse():
    formula, effect, expr = Atom("p", ()), Atom("p", ()), Number(1)
    depth = 10 * sys.getrecursionlimit()
    for _ in range(depth):
        formula = Not(formula)
        effect = WhenEffect(Atom("q", ()), effect)
        expr = Arithmetic("-", (expr,))
    assert write_formula(formula, width=None) == "(not " * depth + "(p)" + ")" * depth
    assert write_effect(effect, width=None) == "(when (q) " * depth + "(p)" + ")" * depth
    assert write_expression(expr).endswith("(- 1" + ")" * depth)


# --------------------------------------------------------------------------- helpers for other packages


def test_write_formula_and_effect_helpers():
    goal = And((Atom("on", ("a", "b")), Not(Atom("=", ("?x", "?y"))), Or(()),
                Comparison(">=", FunctionTerm("fuel", ("t",)), Number(2.0)),
                Forall((TypedName("?z", ("block",)),), Atom("clear", ("?z",)))))
    flat = "(and (on a b) (not (= ?x ?y)) (or) (>= (fuel t) 2) (forall (?z - block) (clear ?z)))"
    assert write_formula(goal) == flat
    assert write(goal) == flat
    assert write_formula(goal, width=40) == (
        "(and\n  (on a b)\n  (not (= ?x ?y))\n  (or)\n  (>= (fuel t) 2)\n  (forall (?z - block) (clear ?z)))")
    assert write_formula(goal, width=40, indent=4).splitlines()[1] == "      (on a b)"
    effect = AndEffect((Not(Atom("on", ("a", "b"))), NumericEffect("increase", FunctionTerm("total-cost", ()),
                                                                    Number(1))))
    assert write_effect(effect) == "(and (not (on a b)) (increase (total-cost) 1))"
    assert write_effect(Atom("holding", ("a",))) == "(holding a)"
    assert write_expression(Arithmetic("+", (FunctionTerm("f", ("?x",)), Number(-2)))) == "(+ (f ?x) -2)"
    assert write_typed((TypedName("?a", ("t",)), TypedName("?b", ("t",)), TypedName("?c"))) == "?a ?b - t ?c"
    assert write_typed((TypedName("x", ("u", "v")),)) == "x - (either u v)"


def test_unknown_node_is_a_type_error():
    with pytest.raises(TypeError):
        write_formula(And(("not a formula",)))


# --------------------------------------------------------------------------- tamp fmt


def run(argv) -> int:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    return exc.value.code


@pytest.fixture
def files(tmp_path):
    messy = tmp_path / "messy.pddl"
    messy.write_text(MESSY_DOMAIN)
    canonical = tmp_path / "canonical.pddl"
    canonical.write_text(CANONICAL_PROBLEM)
    broken = tmp_path / "broken.pddl"
    broken.write_text("(define (domain d) (:predicates (p))\n  (:action a :effect (and (p)))")  # one ')' short
    return messy, canonical, broken


def test_fmt_prints_canonical_text(files, capsys):
    messy, _, _ = files
    assert run(["fmt", str(messy)]) == exitcodes.SUCCESS
    assert capsys.readouterr().out == CANONICAL_DOMAIN
    assert messy.read_text() == MESSY_DOMAIN


def test_fmt_reads_standard_input(monkeypatch, capsys):
    import io

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(MESSY_PROBLEM.encode())))
    assert run(["fmt", "-"]) == exitcodes.SUCCESS
    assert capsys.readouterr().out == CANONICAL_PROBLEM


def test_fmt_check_exit_codes(files, capsys):
    messy, canonical, _ = files
    assert run(["fmt", "--check", str(canonical)]) == exitcodes.SUCCESS
    assert capsys.readouterr().out == ""
    assert run(["fmt", "--check", str(canonical), str(messy)]) == exitcodes.PLAN_INVALID
    out = capsys.readouterr()
    assert out.out.splitlines() == [str(messy)]
    assert "1 file of 2 not in canonical form" in out.err
    assert messy.read_text() == MESSY_DOMAIN  # --check writes nothing


def test_fmt_check_counts_line_endings_and_comments(tmp_path, capsys):
    crlf = tmp_path / "crlf.pddl"
    crlf.write_bytes(CANONICAL_PROBLEM.replace("\n", "\r\n").encode())
    commented = tmp_path / "commented.pddl"
    commented.write_text("; note\n" + CANONICAL_PROBLEM)
    assert run(["fmt", "--check", str(crlf), str(commented)]) == exitcodes.PLAN_INVALID
    assert capsys.readouterr().out.splitlines() == [str(crlf), str(commented)]


def test_fmt_parse_error_is_input_error(files, capsys):
    messy, _, broken = files
    assert run(["fmt", "--check", str(messy), str(broken)]) == exitcodes.INPUT_ERROR
    assert f"{broken}:" in capsys.readouterr().err


def test_fmt_in_place_rewrites_atomically(files, capsys):
    messy, canonical, _ = files
    messy.chmod(0o640)
    before = canonical.stat().st_mtime_ns
    os.utime(canonical, ns=(before - 10**9, before - 10**9))
    before = canonical.stat().st_mtime_ns
    assert run(["fmt", "-i", str(messy), str(canonical)]) == exitcodes.SUCCESS
    err = capsys.readouterr().err
    assert f"rewrote {messy} (comments dropped)" in err and "1 file rewritten, 1 already canonical" in err
    assert messy.read_text() == CANONICAL_DOMAIN
    assert stat.S_IMODE(messy.stat().st_mode) == 0o640
    assert canonical.stat().st_mtime_ns == before  # a canonical file is not touched
    assert sorted(p.name for p in messy.parent.iterdir()) == ["broken.pddl", "canonical.pddl", "messy.pddl"]
    assert run(["fmt", "--check", str(messy), str(canonical)]) == exitcodes.SUCCESS


def test_fmt_in_place_touches_nothing_when_a_file_fails_to_parse(files, capsys):
    messy, _, broken = files
    broken_text = broken.read_text()
    assert run(["fmt", "--in-place", str(messy), str(broken)]) == exitcodes.INPUT_ERROR
    assert broken.read_text() == broken_text
    assert messy.read_text() == MESSY_DOMAIN  # parsed fine, but nothing is written before all parse
    assert len(list(messy.parent.iterdir())) == 3


def test_fmt_in_place_follows_symlinks(files, tmp_path):
    messy, _, _ = files
    link = tmp_path / "link.pddl"
    link.symlink_to(messy)
    assert run(["fmt", "-i", str(link)]) == exitcodes.SUCCESS
    assert link.is_symlink() and messy.read_text() == CANONICAL_DOMAIN


@pytest.mark.parametrize("argv", [
    ["fmt", "--check", "-i", "FILE"],
    ["fmt", "FILE", "FILE"],
    ["fmt", "-i", "-"],
    ["fmt", "missing.pddl"],
    ["fmt"],
])
def test_fmt_usage_errors(argv, files, capsys):
    messy, _, _ = files
    argv = [str(messy) if a == "FILE" else a for a in argv]
    assert run(argv) == exitcodes.USAGE_ERROR
    assert messy.read_text() == MESSY_DOMAIN


def test_fmt_help_names_the_options(capsys):
    assert run(["fmt", "--help"]) == exitcodes.SUCCESS
    out = capsys.readouterr().out
    assert "--check" in out and "--in-place" in out and "-i" in out

