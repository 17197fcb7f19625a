"""Validation of stream plans: every certified fact the plan relies on is checked again."""
from __future__ import annotations

import copy
from dataclasses import replace

import pytest

from streams_helpers import EXAMPLES, solve_example
from tampcli import streams
from tampcli.lang.errors import TampError
from tampcli.record import read_run
from tampcli.commands.stream_plan import write_stream_run
from tampcli.streams.validation import validate_plan
from tampcli.validate.stream_report import stream_report


def moved(plan, stream: str, value):
    """The plan with every value of `stream` replaced by `value` (as a tampered run file would hold)."""
    steps = []
    for step in plan.steps:
        values = copy.deepcopy(step.values)
        for entry in (values or {}).values():
            if entry.get("stream") == stream:
                entry["value"] = value
        steps.append(replace(step, values=values))
    return replace(plan, steps=tuple(steps))


def test_a_value_that_breaks_a_test_is_caught_with_its_step():
    task, solution = solve_example("continuous-blocks", algorithm="focused", seed=0)
    report = validate_plan(task, moved(solution.plan, "sample-placement", [7.0, 0.0]))
    assert not report.valid
    failed = report.failed_checks
    assert failed and all(c.stream == "test-cfree" and c.how == "re-tested" for c in failed)
    assert "relies on (cfree" in report.failure
    assert "plan INVALID" in report.render()


def test_a_broken_step_is_a_replay_failure():
    task, solution = solve_example("point-robot", algorithm="focused", seed=0)
    plan = solution.plan
    swapped = replace(plan, steps=plan.steps[::-1])
    report = validate_plan(task, swapped)
    assert not report.valid and "step 1" in report.failure and "precondition is false" in report.failure


def test_a_check_hook_decides_facts_of_samplers(tmp_path):
    code = tmp_path / "streams.py"
    code.write_text(f"exec(open({str(EXAMPLES / 'continuous-blocks' / 'streams.py')!r}).read())\n"
                    "def check_inverse_kinematics(block, pose, grasp, conf):\n"
                    "    return conf == (pose[0] - grasp[0], pose[1] - grasp[1])\n")
    task, solution = solve_example("continuous-blocks", streams_code=str(code), algorithm="focused", seed=0)
    report = validate_plan(task, solution.plan)
    assert report.valid and any(c.how == "checked" and c.stream == "inverse-kinematics" for c in report.checks)
    bad = validate_plan(task, moved(solution.plan, "inverse-kinematics", [0.0, 0.0]))
    assert any(c.how == "checked" and not c.ok for c in bad.checks)


def test_a_run_file_validates_from_its_attachments(tmp_path):
    task, solution = solve_example("point-robot", algorithm="adaptive", seed=2)
    path = tmp_path / "run.mcap"
    write_stream_run(str(path), solution, task)
    run = read_run(path)
    assert set(run.inputs) == {"domain", "problem", "stream", "code"}
    assert run.plan.steps == solution.plan.steps and run.plan.steps[0].values == solution.plan.steps[0].values
    assert streams.validate_run(run).valid


def test_attached_code_runs_only_when_trusted(tmp_path, monkeypatch):
    task, solution = solve_example("point-robot", algorithm="focused", seed=0)
    path = tmp_path / "run.mcap"
    write_stream_run(str(path), solution, task)
    run = read_run(path)
    # the run names its code file (which exists here): it is not imported for saying so
    imported = []
    monkeypatch.setattr("tampcli.streams.stream_code.load_module", lambda code: imported.append(code))
    untrusted = streams.validate_run(run)
    assert imported == [] and untrusted.valid and untrusted.skipped
    assert all(c.how != "re-tested" for c in untrusted.checks)
    assert "--streams PATH" in untrusted.render() and "not re-run" in untrusted.render()
    monkeypatch.undo()
    trusted = streams.validate_run(run, trust_run_code=True)
    assert trusted.valid and not trusted.skipped and any(c.how == "re-tested" for c in trusted.checks)
    named = streams.validate_run(run, streams=str(EXAMPLES / "point-robot" / "streams.py"))
    assert named.valid and not named.skipped


def test_the_verdict_reads_as_the_validators_report():
    task, solution = solve_example("continuous-blocks", algorithm="focused", seed=0)
    good = stream_report(validate_plan(task, solution.plan), "run.mcap", solution.plan)
    assert good.valid and not good.failures
    bad_plan = moved(solution.plan, "sample-placement", [7.0, 0.0])
    bad = stream_report(validate_plan(task, bad_plan), "run.mcap", bad_plan)
    assert not bad.valid and bad.failures[0].kind == "precondition" and bad.failures[0].step is not None
