"""HTN run files: `tamp plan D.hddl P.hddl -o run.mcap` and `tamp validate run.mcap`."""
from __future__ import annotations

import copy
import json
import xml.etree.ElementTree as ET
from dataclasses import replace

import pytest
from cli_support import tamp
from htn_helpers import COFFEE

from tampcli import exitcodes
from tampcli.htn import plan
from tampcli.record import Channel, read_run, write_run
from tampcli.record.htn import (
    DECOMPOSITION_TOPIC,
    HTN_DECOMPOSITION,
    decomposition_of,
    is_htn_run,
    plan_of,
)

FILES = (COFFEE / "domain.hddl", COFFEE / "problem.hddl")


@pytest.fixture
def coffee_run(tmp_path, capsys):
    path = tmp_path / "coffee.mcap"
    code, out, _ = tamp(capsys, "plan", *FILES, "-o", path)
    assert code == exitcodes.SUCCESS and out.startswith("==>")
    return path


def rewrite(run, path, steps=None, message=None):
    """The run again, with other plan steps or another decomposition message."""
    message = run.channels[DECOMPOSITION_TOPIC][0] if message is None else message
    plan_ = run.plan if steps is None else replace(run.plan, steps=tuple(steps))
    write_run(path, plan_, run.inputs, channels=[Channel(DECOMPOSITION_TOPIC, HTN_DECOMPOSITION, [(0, message)])])
    return path


def test_the_run_holds_steps_inputs_and_the_decomposition(coffee_run):
    run = read_run(coffee_run)
    expected = plan(*FILES)
    assert run.plan == expected.plan
    assert run.inputs["domain"].text == FILES[0].read_text() and run.inputs["problem"].name == "problem.hddl"
    assert run.schema_names[DECOMPOSITION_TOPIC] == "tamp.HtnDecomposition"
    (message,) = run.channels[DECOMPOSITION_TOPIC]
    assert message["root"] == [7] and message["steps"] == list(range(7))
    assert {"id": 8, "task": "get-beans", "args": [], "method": "buy-beans", "subtasks": [0, 1, 2]} in message["nodes"]
    assert is_htn_run(run)
    assert decomposition_of(run) == expected.decomposition
    assert plan_of(run).decomposition == expected.decomposition
    assert run.metadata["tamp.planner"]["used"] == expected.planner


def test_trace_records_the_states(tmp_path, capsys):
    path = tmp_path / "traced.mcap"
    assert tamp(capsys, "plan", *FILES, "-o", path, "--trace", "-q")[0] == exitcodes.SUCCESS
    run = read_run(path)
    assert len(run.states) == len(run.plan) + 1 and "(in-cup coffee blue-mug)" in run.states[-1].facts


def test_validate_accepts_the_run(coffee_run, capsys, tmp_path):
    code, out, _ = tamp(capsys, "validate", coffee_run)
    assert code == exitcodes.SUCCESS and f"{coffee_run}: valid HTN plan: 7 steps, 3 decompositions" in out
    junit = tmp_path / "j.xml"
    code, out, _ = tamp(capsys, "validate", coffee_run, "--json", "--junit", junit)
    doc = json.loads(out)
    assert code == 0 and doc["plans"][0]["valid"] and doc["plans"][0]["decompositions"] == 3
    case = ET.parse(junit).getroot().find("testsuite/testcase")
    assert case.get("classname") == "tamp.validate.coffee" and case.find("failure") is None


def test_a_renamed_method_is_named(coffee_run, capsys, tmp_path):
    run = read_run(coffee_run)
    message = copy.deepcopy(run.channels[DECOMPOSITION_TOPIC][0])
    next(n for n in message["nodes"] if n["method"] == "buy-beans")["method"] = "buy-bean"
    code, out, _ = tamp(capsys, "validate", rewrite(run, tmp_path / "bad.mcap", message=message))
    assert code == exitcodes.PLAN_INVALID
    assert "the domain has no method 'buy-bean'" in out and "did you mean 'buy-beans'?" in out
    code, out, _ = tamp(capsys, "validate", tmp_path / "bad.mcap", "--json")
    assert json.loads(out)["plans"][0]["failures"][0]["kind"] == "unknown-method"


def test_swapped_steps_are_named(coffee_run, capsys, tmp_path):
    run = read_run(coffee_run)
    steps = list(run.plan.steps)
    steps[0], steps[1] = steps[1], steps[0]   # buy at the market before walking there
    code, out, _ = tamp(capsys, "validate", rewrite(run, tmp_path / "swapped.mcap", steps=steps))
    assert code == exitcodes.PLAN_INVALID
    assert "step 1 (buy market) cannot be applied" in out
    assert "method 'buy-beans' orders" in out and "(go-to market)" in out


@pytest.mark.parametrize("damage, says", [
    (lambda m: m.pop("root"), "it lacks the field 'root'"),
    (lambda m: m["steps"].pop(), "6 step ids for 7 plan steps"),
    (lambda m: m["nodes"][0].update(id=0), "id 0 is used twice"),
])
def test_a_malformed_decomposition_is_unreadable(coffee_run, capsys, tmp_path, damage, says):
    run = read_run(coffee_run)
    message = copy.deepcopy(run.channels[DECOMPOSITION_TOPIC][0])
    damage(message)
    code, _, err = tamp(capsys, "validate", rewrite(run, tmp_path / "bad.mcap", message=message))
    assert code == exitcodes.INPUT_ERROR and says in err


def test_an_htn_run_without_the_channel_is_unreadable(coffee_run, capsys, tmp_path):
    run = read_run(coffee_run)
    write_run(tmp_path / "bare.mcap", run.plan, run.inputs)
    bare = read_run(tmp_path / "bare.mcap")
    assert is_htn_run(bare) and decomposition_of(bare) is None and plan_of(bare).decomposition is None
    code, _, err = tamp(capsys, "validate", tmp_path / "bare.mcap")
    assert code == exitcodes.INPUT_ERROR and f"without {DECOMPOSITION_TOPIC}" in err


def test_no_run_file_without_a_plan(tmp_path, capsys):
    problem = tmp_path / "sold-out.hddl"
    problem.write_text(FILES[1].read_text().replace("(sold-out corner-shop)",
                                                     "(sold-out corner-shop) (sold-out market)"))
    path = tmp_path / "run.mcap"
    code, _, err = tamp(capsys, "plan", FILES[0], problem, "-o", path)
    assert code in (exitcodes.UNSOLVABLE, exitcodes.UNSOLVED_INCOMPLETE) and "no plan" in err
    assert not path.exists() and list(tmp_path.iterdir()) == [problem]


def test_the_channel_is_documented():
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "run-format.md").read_text()
    section = doc[doc.index("## HTN runs"):]
    assert f"| `{DECOMPOSITION_TOPIC}` | `{HTN_DECOMPOSITION['title']}` |" in section
    for field in (*HTN_DECOMPOSITION["properties"], *HTN_DECOMPOSITION["properties"]["nodes"]["items"]["properties"]):
        assert f"`{field}`" in section, field


def test_an_htn_run_replays_its_primitive_steps(coffee_run, capsys):
    code, out, _ = tamp(capsys, "replay", coffee_run)
    assert code == exitcodes.SUCCESS, out
    steps = read_run(coffee_run).plan.steps
    assert f"{len(steps)} steps, domain domain.hddl" in out
    assert all(s.label in out for s in steps)


def test_tamp_check_reads_hddl(capsys, tmp_path):
    code, out, _ = tamp(capsys, "check", *FILES)
    assert code == exitcodes.SUCCESS, out
    assert "tasks" in out and "prepare-drink/1" in out and "methods" in out and out.rstrip().endswith("ok")
    broken = tmp_path / "broken.hddl"
    broken.write_text("(define (domain d) (:requirements :hierarchy)\n  (:task t :parameters ())\n"
                      "  (:method m :parameters () :task (u) :ordered-subtasks (and)))\n")
    code, out, err = tamp(capsys, "check", broken)
    assert code == exitcodes.INPUT_ERROR
    assert f"{broken}:3:36: error: undefined task 'u'" in out + err
