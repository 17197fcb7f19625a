"""`tamp validate` end to end: verdicts, exit codes, the summary line, --json and --junit."""
from __future__ import annotations

import json
import sys
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import pytest

from tampcli import exitcodes

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "record"))
from cli_support import tamp
from run_fixtures import DATA, costed_plan, make_run, task_files

DEPOTS = [DATA / "depots" / "domain.pddl", DATA / "depots" / "p01.pddl"]
GOOD = DATA / "depots" / "plans-fd" / "p01.sat.plan"
DOMAINS = sorted(p.name for p in DATA.iterdir() if (p / "plans-fd" / "p01.sat.plan").exists())


@pytest.fixture
def broken(tmp_path):
    """The depots plan without its third step (the truck never drives to distributor0)."""
    lines = GOOD.read_text().splitlines()
    path = tmp_path / "dropped.plan"
    path.write_text("\n".join(lines[:2] + lines[3:-1]) + "\n")
    return path


def test_valid_plan_files_exit_0_with_a_summary(capsys):
    code, out, _ = tamp(capsys, "validate", *DEPOTS, GOOD, DATA / "depots" / "plans" / "p01.plan")
    assert code == exitcodes.SUCCESS
    assert f"{GOOD}: valid: 10 steps, cost 10 (unit cost)" in out
    assert out.strip().splitlines()[-1] == "2 plans checked: 2 valid, 0 invalid, 0 unreadable"


def test_an_invalid_plan_names_the_step_the_false_literal_and_its_cause(capsys, broken):
    code, out, _ = tamp(capsys, "validate", *DEPOTS, broken, GOOD)
    assert code == exitcodes.PLAN_INVALID
    assert f"{broken}: INVALID: step 3 of 9, (lift hoist1 crate0 pallet1 distributor0)" not in out  # lift is fine
    assert f"{broken}: INVALID: step 4 of 9, (load hoist1 crate0 truck1 distributor0)" in out
    assert f"{broken}:4: step 4 (load hoist1 crate0 truck1 distributor0) cannot be applied" in out
    assert "(at truck1 distributor0) must hold, but it is false in the initial state" in out
    assert "repair: insert a step before step 4 that adds (at truck1 distributor0) (actions that add 'at': drive" in out
    assert "2 plans checked: 1 valid, 1 invalid, 0 unreadable" in out


def test_json_report(capsys, broken):
    code, out, _ = tamp(capsys, "validate", "--json", *DEPOTS, GOOD, broken)
    doc = json.loads(out)
    assert code == exitcodes.PLAN_INVALID == doc["exit_code"]
    assert [p["valid"] for p in doc["plans"]] == [True, False]
    assert doc["summary"] == {"checked": 2, "valid": 1, "invalid": 1, "unreadable": 0}
    failure = doc["plans"][1]["failures"][0]
    assert failure["step"] == 4 and failure["conditions"][0]["literal"] == "(at truck1 distributor0)"


def test_junit_xml_has_a_test_case_per_plan(tmp_path, capsys, broken):
    junit = tmp_path / "report.xml"
    unreadable = tmp_path / "garbage.plan"
    unreadable.write_text("this is not a plan\n")
    code, _, err = tamp(capsys, "validate", "--junit", junit, *DEPOTS, GOOD, broken, unreadable)
    assert code == exitcodes.INPUT_ERROR
    assert f"{unreadable}:1:1: error: expected a plan step" in err
    suite = ET.parse(junit).getroot().find("testsuite")
    assert (suite.get("tests"), suite.get("failures"), suite.get("errors")) == ("3", "1", "1")
    cases = suite.findall("testcase")
    assert [c.get("name") for c in cases] == [str(GOOD), str(broken), str(unreadable)]
    assert cases[0].find("failure") is None and cases[0].get("classname") == "tamp.validate.depot"
    assert cases[1].find("failure").get("type") == "precondition"
    assert cases[2].find("error").get("type") == "unreadable-input"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dropped.plan", "garbage.plan", "report.xml"]


def test_a_wrong_claimed_cost_is_invalid(tmp_path, capsys):
    plan = tmp_path / "p01.plan"
    plan.write_text((DATA / "elevators" / "plans-fd" / "p01.sat.plan").read_text().replace("cost = 93", "cost = 90"))
    code, out, _ = tamp(capsys, "validate", *task_files("elevators"), plan)
    assert code == exitcodes.PLAN_INVALID
    assert "the plan claims cost 90, but its steps cost 93 in total" in out


def test_a_domain_that_does_not_parse_makes_every_plan_unreadable(tmp_path, capsys):
    domain = tmp_path / "domain.pddl"
    domain.write_text("(define (domain d) (:predicates (p)) (:action a :effect (p))")
    code, _, err = tamp(capsys, "validate", domain, DEPOTS[1], GOOD)
    assert code == exitcodes.INPUT_ERROR and f"{domain}:" in err


def test_run_files_of_every_domain_validate(tmp_path, capsys):
    runs = [make_run(tmp_path / f"{name}.mcap", name) for name in DOMAINS]
    code, out, _ = tamp(capsys, "validate", *runs)
    assert code == exitcodes.SUCCESS, out
    assert f"{len(runs)} plans checked: {len(runs)} valid, 0 invalid, 0 unreadable" in out
    assert len(runs) == 18


def test_a_run_whose_recorded_step_cost_is_wrong_is_invalid(tmp_path, capsys):
    plan = costed_plan("sokoban")
    push = next(i for i, s in enumerate(plan.steps) if s.cost == 1)
    steps = list(plan.steps)
    steps[push] = replace(steps[push], cost=0)
    path = make_run(tmp_path / "run.mcap", "sokoban", plan=replace(plan, steps=tuple(steps)))
    code, out, _ = tamp(capsys, "validate", path)
    assert code == exitcodes.PLAN_INVALID
    assert f"step {push + 1} {plan.steps[push].label} is recorded with cost 0, but it costs 1" in out


def test_run_files_and_pddl_files_cannot_be_mixed(tmp_path, capsys):
    run = make_run(tmp_path / "run.mcap", "blocks")
    code, _, err = tamp(capsys, "validate", *DEPOTS, run)
    assert code == exitcodes.USAGE_ERROR and "either run files" in err


def test_an_unwritable_junit_path_is_a_usage_error(tmp_path, capsys):
    code, out, err = tamp(capsys, "validate", "--junit", tmp_path / "missing" / "r.xml", *DEPOTS, GOOD)
    assert code == exitcodes.USAGE_ERROR and "does not exist" in err
    assert out == ""                    # refused before any plan is checked


def test_a_domain_and_problem_without_a_plan_say_the_plan_file_is_missing(capsys):
    code, out, err = tamp(capsys, "validate", *DEPOTS)
    assert code == exitcodes.USAGE_ERROR
    assert "a plan file is missing" in err and "tamp validate DOMAIN PROBLEM PLAN" in err
    assert "looks like a plan file" not in err
