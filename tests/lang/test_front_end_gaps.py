"""Files PDDL tools take in practice that the standard's letter does not: a problem named by a
number, (:metric minimize (total-time)); and numeric fluents, parsed but not planned (exit 34)."""
from __future__ import annotations

from pathlib import Path

import pytest

from tampcli import exitcodes
from tampcli.ground import ground
from tampcli.lang import load_task
from tampcli.lang.errors import SourceError, UnsupportedError

GRIPPER = Path(__file__).resolve().parents[1] / "data" / "gripper" / "domain.pddl"
PROBLEM = """(define (problem {name}) (:domain gripper-strips)
 (:objects rooma roomb ball1 left right)
 (:init (room rooma) (room roomb) (ball ball1) (gripper left) (gripper right) (at-robby rooma)
        (at ball1 rooma) (free left) (free right))
 (:goal (at ball1 roomb)) {metric})"""


def _problem(tmp_path, name="g1", metric=""):
    path = tmp_path / "p.pddl"
    path.write_text(PROBLEM.format(name=name, metric=metric))
    return path


@pytest.mark.parametrize("name", ["0", "17", "3blocks", "0-a_b"])
def test_a_problem_named_by_a_number_parses_with_a_warning(tmp_path, name):
    _, problem, warnings = load_task(GRIPPER, _problem(tmp_path, name))
    assert problem.name == name
    assert any("starts with a digit" in w.message for w in warnings)
    with pytest.raises(SourceError, match="starts with a digit"):
        load_task(GRIPPER, _problem(tmp_path, name), strict=True)


def test_a_domain_name_still_starts_with_a_letter(tmp_path):
    path = tmp_path / "d.pddl"
    path.write_text(GRIPPER.read_text().replace("(domain gripper-strips)", "(domain 0)"))
    with pytest.raises(SourceError):
        load_task(path, _problem(tmp_path))


def test_total_time_is_predefined_and_means_the_plans_length(tmp_path):
    domain, problem, warnings = load_task(GRIPPER, _problem(tmp_path, metric="(:metric minimize (total-time))"))
    assert any("'total-time'" in w.message and "length" in w.message for w in warnings)
    task = ground(domain, problem)
    assert not task.uses_costs                      # every step costs one: the plan's length is minimised


def test_total_time_is_no_function_with_arguments(tmp_path):
    with pytest.raises(SourceError, match="undefined function 'total-time'"):
        load_task(GRIPPER, _problem(tmp_path, metric="(:metric minimize (total-time rooma))"))


NUMERIC_DOMAIN = """(define (domain counters) (:requirements :numeric-fluents)
 (:predicates (done)) (:functions (value))
 (:action inc :parameters () :precondition (< (value) 3) :effect (increase (value) 1))
 (:action finish :parameters () :precondition (>= (value) 3) :effect (done)))"""


def test_numeric_fluents_parse_and_planning_them_is_unsupported_naming_the_construct(tmp_path):
    domain_path, problem_path = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain_path.write_text(NUMERIC_DOMAIN)
    problem_path.write_text("(define (problem c) (:domain counters) (:init (= (value) 0)) (:goal (done)))")
    domain, problem, _ = load_task(domain_path, problem_path)
    with pytest.raises(UnsupportedError, match=r"numeric condition \(< \.\.\.\) at .*d\.pddl:3:") as info:
        ground(domain, problem)
    assert info.value.exit_code == exitcodes.UNSUPPORTED
