"""`tamp check` end to end: exit codes, one screen of output, tracebacks only with --debug, --json."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from tampcli import exitcodes
from tampcli.cli import cli

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"
CORPUS = Path(__file__).resolve().parent / "corpus"
BLOCKS = [str(DATA / "depots" / "domain.pddl"), str(DATA / "depots" / "p01.pddl")]
SCREEN = 40   # lines


def tamp(*args):
    """Run the real command line (cli.main: exit codes, error printing, --debug)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    env.pop("TAMP_DEBUG", None)
    return subprocess.run([sys.executable, "-m", "tampcli", *args], capture_output=True, text=True, cwd=ROOT,
                          env=env)


def invoke(*args):
    return CliRunner().invoke(cli, ["check", *args], catch_exceptions=False, standalone_mode=False)


def test_a_correct_task_prints_the_summary_and_exits_0():
    result = invoke(*BLOCKS)
    assert result.return_value == exitcodes.SUCCESS
    out = result.output
    for word in ("domain depot", "requirements", ":typing", "types", "predicates", "at/2", "actions", "drive/3",
                 "problem depotprob1818", "objects", "init facts", "goal", "(on crate0 pallet2)"):
        assert word in out, word
    assert out.rstrip().endswith("ok")


def test_a_domain_alone_is_checked():
    result = invoke(str(DATA / "psr-middle" / "domain.pddl"))
    assert result.return_value == exitcodes.SUCCESS
    assert "axioms" in result.output and "upstream" in result.output


def test_warnings_are_printed_and_strict_makes_them_errors():
    domain = str(CORPUS / "problem" / "domain.pddl")
    problem = str(CORPUS / "problem" / "domain-name-mismatch.pddl")
    out = tamp("check", domain, problem)
    assert out.returncode == exitcodes.SUCCESS
    assert "warning: the problem is for domain 'blocksworld', but the domain is 'blocks'" in out.stderr
    assert "ok, 1 warning" in out.stdout
    strict = tamp("check", "--strict", domain, problem)
    assert strict.returncode == exitcodes.INPUT_ERROR
    assert f"{problem}:2:12: error: the problem is for domain 'blocksworld'" in strict.stderr


def test_a_broken_file_exits_31_with_one_screen_and_no_traceback():
    path = CORPUS / "syntax" / "missing-paren-at-eof.pddl"
    out = tamp("check", str(path))
    assert out.returncode == exitcodes.INPUT_ERROR == 31
    assert out.stderr.startswith(f"{path}:6:20: error: unexpected end of file")
    assert "Traceback" not in out.stderr
    assert len(out.stderr.splitlines()) <= SCREEN
    assert out.stdout == ""


def test_debug_shows_the_traceback():
    out = tamp("--debug", "check", str(CORPUS / "syntax" / "missing-paren-at-eof.pddl"))
    assert out.returncode != 0
    assert "Traceback" in out.stderr and "SourceError" in out.stderr


def test_many_errors_stop_at_max_errors_and_fit_one_screen(tmp_path):
    atoms = " ".join(f"(q{i} ?x)" for i in range(50))
    path = tmp_path / "many.pddl"
    path.write_text(f"(define (domain d) (:predicates (p ?x))\n (:action a :parameters (?x)\n :precondition (and {atoms})))")
    out = tamp("check", str(path))
    assert out.returncode == exitcodes.INPUT_ERROR
    assert out.stderr.count(": error: undefined predicate") == 10
    assert "stopped after 10 errors; --max-errors N shows more" in out.stderr
    assert len(out.stderr.splitlines()) <= 60
    more = tamp("check", "--max-errors", "30", str(path))
    assert more.stderr.count(": error: undefined predicate") == 30


def test_a_50_mb_file_is_refused_with_a_located_error(file_of_50_mb):
    path = file_of_50_mb
    out = tamp("check", str(path))
    assert out.returncode == exitcodes.INPUT_ERROR
    assert out.stderr.startswith(f"{path}:1:1: error: file is ")
    assert len(out.stderr.splitlines()) <= SCREEN


def test_problem_given_as_the_domain():
    out = tamp("check", BLOCKS[1], BLOCKS[0])
    assert out.returncode == exitcodes.INPUT_ERROR
    assert "this is a problem file, but a domain file is expected here" in out.stderr


def test_json_report_of_a_correct_task():
    result = invoke("--json", *BLOCKS)
    assert result.return_value == exitcodes.SUCCESS
    report = json.loads(result.output)
    assert report["ok"] is True and report["errors"] == [] and report["warnings"] == []
    assert report["counts"] == {"requirements": 1, "types": 9, "constants": 0, "predicates": 6, "functions": 0,
                                "actions": 5, "axioms": 0, "objects": 13, "init": 18, "numeric_init": 0,
                                "goal_atoms": 2}
    assert [a["name"] for a in report["domain"]["actions"]] == ["drive", "lift", "drop", "load", "unload"]
    assert report["problem"]["goal"] == "(and (on crate0 pallet2) (on crate1 pallet1))"


def test_json_report_of_errors_exits_31():
    domain = str(CORPUS / "problem" / "domain.pddl")
    problem = str(CORPUS / "problem" / "wrong-type-init.pddl")
    out = tamp("check", "--json", domain, problem)
    assert out.returncode == exitcodes.INPUT_ERROR
    report = json.loads(out.stdout)
    assert report["ok"] is False
    assert report["errors"] == [{
        "severity": "error", "file": problem, "line": 4, "column": 41,
        "message": "object 'a' has type 'block', but argument 2 of predicate 'on-table' has type 'table'",
        "context": ["in problem 'wrong-type-init'", "in :init"],
    }]


def test_json_report_of_a_syntax_error():
    path = str(CORPUS / "syntax" / "misspelt-precondition.pddl")
    result = invoke("--json", path)
    assert result.return_value == exitcodes.INPUT_ERROR
    report = json.loads(result.output)
    assert report["domain"] is None
    (error,) = report["errors"]
    assert (error["file"], error["line"], error["column"]) == (path, 5, 5)
    assert error["expected"] == "':effect', ':precondition' or ')'"


@pytest.mark.parametrize("option,default", [("--strict", "off"), ("--json", "off"), ("--max-errors", "10")])
def test_help_shows_every_default(option, default):
    result = CliRunner().invoke(cli, ["check", "--help"])
    assert result.exit_code == 0
    text = " ".join(result.output.split())
    line = text[text.index(option):]
    assert "[default: " in line[:200] and default in line[:200]


def test_a_missing_file_is_a_usage_error():
    out = tamp("check", str(ROOT / "no-such-domain.pddl"))
    assert out.returncode == exitcodes.USAGE_ERROR
    assert "does not exist" in out.stderr and "Traceback" not in out.stderr


def test_a_durative_action_exits_34_in_check_and_in_check_json():
    path = str(CORPUS / "syntax" / "durative-action.pddl")
    out = tamp("check", path)
    assert out.returncode == exitcodes.UNSUPPORTED == 34
    assert "durative actions (PDDL 2.1 temporal planning) are not supported" in out.stderr
    assert invoke("--json", path).return_value == exitcodes.UNSUPPORTED
