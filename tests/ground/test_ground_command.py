"""`tamp ground`: counts and timings, as a table and as JSON, and its exit codes."""
from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from ground_helpers import DATA, ROOT
from tampcli import exitcodes
from tampcli.cli import main
from tampcli.ground import GroundingStats, ground
from tampcli.lang import load_task


def run(capsys, *argv):
    with pytest.raises(SystemExit) as exit_:
        main(["ground", *map(str, argv)])
    out, err = capsys.readouterr()
    return exit_.value.code, out, err


def test_json_counts_match_the_grounded_task(capsys):
    folder = DATA / "network"
    code, out, _ = run(capsys, "--json", folder / "domain.pddl", folder / "p01.pddl")
    assert code == exitcodes.SUCCESS
    report = json.loads(out)
    domain, problem, _ = load_task(folder / "domain.pddl", folder / "p01.pddl")
    stats = GroundingStats()
    task = ground(domain, problem, stats)
    assert report["counts"] == {"facts": len(task.facts), "derived_facts": len(task.derived),
                                "actions": len(task.actions), "axioms": len(task.axioms),
                                "axiom_layers": len({a.layer for a in task.axioms}),
                                "irrelevant_facts": stats.irrelevant_facts,
                                "irrelevant_actions": stats.irrelevant_actions}
    assert set(report["times"]) == {"parse", "check", "normalize", "ground", "total"}
    assert set(report["ground_phases"]) == set(stats.times)
    assert all(t >= 0 for t in report["times"].values())


def test_table_output(capsys):
    folder = DATA / "tolls"
    code, out, _ = run(capsys, folder / "domain.pddl", folder / "p01.pddl")
    assert code == exitcodes.SUCCESS
    for word in ("facts", "actions", "axiom layers", "parse", "check", "normalize", "ground", "total"):
        assert word in out


def test_dump_lists_actions(capsys):
    folder = DATA / "tolls"
    code, out, _ = run(capsys, "--dump", "--keep-irrelevant", folder / "domain.pddl", folder / "p01.pddl")
    assert code == exitcodes.SUCCESS
    assert "(drive a b) cost 2" in out and "(at a)" in out


def test_an_unreachable_goal_leaves_nothing_relevant(capsys):
    # tolls p01 has no toll for c -> d, so (drive c d) does not exist and (visited d) is unreachable
    folder = DATA / "tolls"
    code, out, _ = run(capsys, "--dump", folder / "domain.pddl", folder / "p01.pddl")
    assert code == exitcodes.SUCCESS
    assert "; 0 actions" in out and "(drive a b)" not in out


def test_unsupported_feature_exit_code(tmp_path):
    domain = tmp_path / "d.pddl"
    problem = tmp_path / "p.pddl"
    domain.write_text("""(define (domain t) (:requirements :numeric-fluents) (:predicates (p))
      (:functions (level) - number)
      (:action a :parameters () :precondition (> (level) 1) :effect (p)))""")
    problem.write_text("(define (problem t1) (:domain t) (:init (= (level) 2)) (:goal (p)))")
    result = subprocess.run([sys.executable, "-m", "tampcli", "ground", str(domain), str(problem)],
                            capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert result.returncode == exitcodes.UNSUPPORTED
    assert "numeric condition" in result.stderr and "Traceback" not in result.stderr


def test_grounding_is_deterministic_across_hash_seeds():
    from cli_support import outputs_under_hash_seeds

    folder = DATA / "ipc" / "miconic-fulladl"
    script = ("import sys; from tampcli.lang import load_task; from tampcli.ground import ground;"
              "t = ground(*load_task(sys.argv[1], sys.argv[2])[:2]);"
              "print(t.facts, [(a.label, a.pre, a.conditional) for a in t.actions], t.axioms)")
    assert len(outputs_under_hash_seeds("-c", script, folder / "domain.pddl", folder / "p01.pddl", seeds=("1", "2"))) == 1
