"""The HDDL and stream-file writers, and `tamp fmt` on every kind of file (folders too)."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

from tampcli import exitcodes
from tampcli.cli import main
from tampcli.lang.detect import grammar_of
from tampcli.lang.parser import parse_file, parse_text
from tampcli.lang.canonical import write

ROOT = Path(__file__).resolve().parents[2]
HDDL_FILES = sorted([*(ROOT / "tests").rglob("*.hddl"), *(ROOT / "examples").rglob("*.hddl")])
STREAM_FILES = sorted(p for p in [*(ROOT / "tests").rglob("*.pddl"), *(ROOT / "examples").rglob("*.pddl")]
                      if grammar_of(p) == "stream")


def run(argv) -> int:
    with pytest.raises(SystemExit) as exc:
        main([str(a) for a in argv])
    return exc.value.code


def roundtrip(text: str, grammar: str):
    """The written text, after checking parse(write(parse(t))) == parse(t) and write(parse(write(x))) == write(x)."""
    model = parse_text(text, "edge", grammar)
    written = write(model)
    again = parse_text(written, "edge (written)", grammar)
    assert again == model
    assert write(again) == written
    return written


def test_the_file_lists_are_not_empty():
    assert len(HDDL_FILES) >= 20 and any(p.parts[-3] == "examples" for p in HDDL_FILES)
    assert len(STREAM_FILES) >= 6 and {p.name for p in STREAM_FILES} == {"stream.pddl"}


@pytest.mark.parametrize("path", HDDL_FILES + STREAM_FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_hddl_and_stream_file_round_trips(path):
    grammar = grammar_of(path)
    model = parse_file(path, grammar)
    written = write(model)
    again = parse_text(written, f"{path} (written)", grammar)
    assert again == model
    assert write(again) == written
    assert written == written.lower() and written.endswith(")\n")
    assert all(line == line.rstrip() for line in written.splitlines())


# --------------------------------------------------------------------------- HDDL

MESSY_HTN_DOMAIN = """(define (domain D) (:requirements :hierarchy :typing)
  (:types place thing)
  (:predicates (at ?t - thing ?p - place) (free))
  (:task Move :parameters (?t - thing ?p - place)) (:task noop)
  (:method m-direct :parameters (?t - thing ?a ?b - place) :task (move ?t ?b)
     :precondition (and (at ?t ?a))
     :subtasks (and (s2 (carry ?t ?a ?b)) (s1 (pick ?t ?a)) (drop ?t ?b))
     :ordering (and (> s2 s1)) :constraints (and (not (= ?a ?b)) (sortof ?t - thing)))
  (:method m-chain :parameters (?t - thing ?p - place) :task (move ?t ?p)
     :ordered-subtasks (and (x (pick ?t ?p)) (y (carry ?t ?p ?p)) (z (noop))) :ordering (< x z))
  (:method m-none :parameters () :task (noop) :ordered-subtasks ())
  (:action pick :parameters (?t - thing ?p - place) :precondition (at ?t ?p) :effect (not (at ?t ?p)))
  (:action carry :parameters (?t - thing ?a ?b - place) :effect (free))
  (:action drop :parameters (?t - thing ?p - place) :effect (at ?t ?p)))
"""

CANONICAL_HTN_DOMAIN = """(define (domain d)
  (:requirements :hierarchy :typing)
  (:types place thing)
  (:predicates
    (at ?t - thing ?p - place)
    (free))
  (:task move :parameters (?t - thing ?p - place))
  (:task noop :parameters ())

  (:method m-direct
    :parameters (?t - thing ?a ?b - place)
    :task (move ?t ?b)
    :precondition (and (at ?t ?a))
    :subtasks (and (s2 (carry ?t ?a ?b)) (s1 (pick ?t ?a)) (drop ?t ?b))
    :ordering (< s1 s2)
    :constraints (and (not (= ?a ?b)) (sortof ?t - thing)))

  (:method m-chain
    :parameters (?t - thing ?p - place)
    :task (move ?t ?p)
    :ordered-subtasks (and (x (pick ?t ?p)) (y (carry ?t ?p ?p)) (z (noop)))
    :ordering (< x z))

  (:method m-none
    :parameters ()
    :task (noop)
    :ordered-subtasks ())

  (:action pick
    :parameters (?t - thing ?p - place)
    :precondition (at ?t ?p)
    :effect (not (at ?t ?p)))

  (:action carry
    :parameters (?t - thing ?a ?b - place)
    :precondition (and)
    :effect (free))

  (:action drop
    :parameters (?t - thing ?p - place)
    :precondition (and)
    :effect (at ?t ?p))
)
"""

MESSY_HTN_PROBLEM = """(define (problem P) (:domain d) (:objects a b - place box - thing)
  (:htn :parameters (?p - place) :subtasks (and (t1 (move box ?p)) (t2 (noop))) :ordering (and (< t1 t2)))
  (:init (at box a)))
"""

CANONICAL_HTN_PROBLEM = """(define (problem p)
  (:domain d)
  (:objects a b - place box - thing)
  (:htn
    :parameters (?p - place)
    :subtasks (and (t1 (move box ?p)) (t2 (noop)))
    :ordering (< t1 t2))
  (:init
    (at box a))
)
"""


def test_hddl_domain_canonical_text():
    assert roundtrip(MESSY_HTN_DOMAIN, "hddl") == CANONICAL_HTN_DOMAIN


def test_hddl_problem_canonical_text():
    assert roundtrip(MESSY_HTN_PROBLEM, "hddl") == CANONICAL_HTN_PROBLEM


def test_ordered_subtasks_write_only_the_pairs_beyond_their_chain():
    model = parse_text(MESSY_HTN_DOMAIN, "d.hddl", "hddl")
    chain = next(m for m in model.methods if m.name == "m-chain")
    assert chain.network.ordering == (("x", "y"), ("y", "z"), ("x", "z"))   # the model holds the chain
    assert write(model).count("(< x y)") == 0


def test_a_problem_with_a_goal_and_no_network_keeps_its_goal():
    text = "(define (problem p) (:domain d) (:objects a - place) (:init) (:goal (free)))"
    written = roundtrip(text, "hddl")
    assert "(:htn" not in written and "(:goal (free))" in written


def test_a_long_parameter_list_is_filled_not_left_wide():
    names = " ".join(f"?parameter-number-{i} - a-rather-long-type-name-{i}" for i in range(6))
    text = (f"(define (domain d) (:types {' '.join(f'a-rather-long-type-name-{i}' for i in range(6))})"
            f" (:task t :parameters ({names})) (:method m :parameters ({names}) :task (t"
            f" {' '.join(f'?parameter-number-{i}' for i in range(6))}) :subtasks ()))")
    written = roundtrip(text, "hddl")
    task_lines = written[written.index("(:task"):written.index("(:method")].splitlines()
    assert len(task_lines) > 2 and all(len(line) <= 100 for line in task_lines)
    assert not any(line.lstrip().startswith("-") for line in written.splitlines())


# --------------------------------------------------------------------------- stream files

MESSY_STREAMS = """(define (stream S)
  (:stream Sample-Pose :certified (and (pose ?b ?p)) :outputs (?p) :domain (and (block ?b)) :inputs (?b))
  (:rule :inputs (?b ?p) :domain (pose ?b ?p) :certified (and (block ?b)))
  (:stream test-free :inputs (?b ?p) :domain (and (block ?b) (pose ?b ?p)) :fluents (at) :certified (free ?b ?p))
  (:predicate (blocked ?b) (block ?b))
  (:function (dist ?p ?q) (and (pose ?b ?p) (pose ?b ?q)))
  (:optimizer gurobi (:variables (?p) :inputs (?b) :domain (block ?b) :graph (pose ?b ?p))
    (:constraint (near ?p ?q) :necessary (and (pose ?b ?p) (pose ?b ?q))) (:objective dist)))
"""

CANONICAL_STREAMS = """(define (stream s)
  (:stream sample-pose
    :inputs (?b)
    :domain (block ?b)
    :outputs (?p)
    :certified (pose ?b ?p))

  (:stream test-free
    :inputs (?b ?p)
    :domain (and (block ?b) (pose ?b ?p))
    :fluents (at)
    :certified (free ?b ?p))

  (:function (dist ?p ?q) (and (pose ?b ?p) (pose ?b ?q)))

  (:predicate (blocked ?b) (block ?b))

  (:rule
    :inputs (?b ?p)
    :domain (pose ?b ?p)
    :certified (block ?b))

  (:optimizer gurobi
    (:variables (?p)
      :inputs (?b)
      :domain (block ?b)
      :graph (pose ?b ?p))
    (:constraint (near ?p ?q)
      :necessary (and (pose ?b ?p) (pose ?b ?q)))
    (:objective dist))
)
"""


def test_stream_file_canonical_text():
    assert roundtrip(MESSY_STREAMS, "stream") == CANONICAL_STREAMS


def test_a_long_stream_domain_is_one_atom_per_line():
    atoms = " ".join(f"(some-long-predicate-name-{i} ?input-variable-{i})" for i in range(5))
    text = f"(define (stream s) (:stream g :inputs (?x) :domain (and {atoms}) :certified (ok ?x)))"
    written = roundtrip(text, "stream")
    assert "    :domain (and\n      (some-long-predicate-name-0 ?input-variable-0)\n" in written


# --------------------------------------------------------------------------- tamp fmt


def test_fmt_formats_hddl_and_stream_files(tmp_path, capsys):
    for name, messy, canonical in (("d.hddl", MESSY_HTN_DOMAIN, CANONICAL_HTN_DOMAIN),
                                   ("stream.pddl", MESSY_STREAMS, CANONICAL_STREAMS)):
        path = tmp_path / name
        path.write_text(messy)
        assert run(["fmt", path]) == exitcodes.SUCCESS
        assert capsys.readouterr().out == canonical


def test_fmt_reads_a_stream_file_from_standard_input(monkeypatch, capsys):
    import io

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(MESSY_STREAMS.encode())))
    assert run(["fmt", "-"]) == exitcodes.SUCCESS
    assert capsys.readouterr().out == CANONICAL_STREAMS


def test_fmt_goes_through_a_folder_recursively(tmp_path, capsys):
    (tmp_path / "sub").mkdir()
    (tmp_path / ".hidden").mkdir()
    (tmp_path / "sub" / "d.hddl").write_text(MESSY_HTN_DOMAIN)
    (tmp_path / "stream.pddl").write_text(CANONICAL_STREAMS)
    (tmp_path / ".hidden" / "x.pddl").write_text("not pddl")
    (tmp_path / "scene.json").write_text("{}")   # not a file fmt formats: left out of a folder
    assert run(["fmt", "--check", tmp_path]) == exitcodes.PLAN_INVALID
    out = capsys.readouterr()
    assert out.out.splitlines() == [str(tmp_path / "sub" / "d.hddl")]
    assert "1 file of 2 not in canonical form" in out.err
    assert run(["fmt", "-i", tmp_path]) == exitcodes.SUCCESS
    assert (tmp_path / "sub" / "d.hddl").read_text() == CANONICAL_HTN_DOMAIN
    assert run(["fmt", "--check", tmp_path]) == exitcodes.SUCCESS


def test_fmt_usage_errors_for_folders_and_scene_files(tmp_path, capsys):
    assert run(["fmt", tmp_path]) == exitcodes.USAGE_ERROR          # printing a folder: --check or -i
    assert run(["fmt", "--check", tmp_path]) == exitcodes.USAGE_ERROR   # nothing to format in it
    assert "no .pddl or .hddl files" in capsys.readouterr().err
    scene = tmp_path / "scene.json"
    scene.write_text("{}")
    assert run(["fmt", "--check", scene]) == exitcodes.USAGE_ERROR
    assert f"tamp check {scene}" in capsys.readouterr().err


def test_the_examples_are_canonical(capsys):
    """.ci/run runs the same command: the project's own files are in the form fmt writes."""
    assert run(["fmt", "--check", ROOT / "examples"]) == exitcodes.SUCCESS, capsys.readouterr().out
