"""A `-p llm` or `--goal` run that ends without a plan still writes its run file (-o): no steps,
why there is none, and every exchange on /llm, so the model's answers can be audited; `tamp
validate` on it says there is no plan (exit 1)."""
import json

import pytest
from cli_support import tamp
from mcap.reader import make_reader
from scripted_server import ScriptedServer
from test_llm_goal import goal
from test_llm_plan import GRIPPER, RIGHT, proposal

from tampcli import exitcodes
from tampcli.record import read_run


def llm_messages(run) -> list[dict]:
    with open(run, "rb") as f:
        return [json.loads(m.data) for _, channel, m in make_reader(f).iter_messages() if channel.topic == "/llm"]


def test_a_plan_the_model_never_got_right_leaves_a_run_file_with_its_answers(capsys, tmp_path):
    run = tmp_path / "run.mcap"
    with ScriptedServer([proposal(RIGHT[:-1])]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-rounds", "2", "--llm-url", server.url,
                              "-o", str(run))
    assert code == exitcodes.UNSOLVED_INCOMPLETE and not out.strip()
    assert "no valid plan from the model in 2 rounds" in err
    messages = llm_messages(run)
    assert [m["answer"] for m in messages] == [proposal(RIGHT[:-1])] * 2
    assert "the goal is not reached" in messages[1]["messages"][-1]["content"]
    recorded = read_run(run)
    assert not recorded.plan.steps and recorded.metadata["tamp.run"]["exit_code"] == exitcodes.UNSOLVED_INCOMPLETE
    assert recorded.metadata["tamp.llm"]["url"] == server.url
    code, out, _ = tamp(capsys, "validate", str(run))
    assert code == exitcodes.PLAN_INVALID
    assert "INVALID: the run has no plan" in out and "exited 12: no plan: no valid plan from the model" in out
    assert "holds the 2 requests to the language model" in out and "0 valid, 1 invalid" in out
    # replay accepts what validate accepts and no more: there is nothing to re-simulate
    code, out, err = tamp(capsys, "replay", str(run))
    assert code == exitcodes.PLAN_INVALID and not out
    assert "nothing to replay: the run has no plan: it exited 12" in err
    code, out, _ = tamp(capsys, "replay", "--json", str(run))
    assert code == exitcodes.PLAN_INVALID and json.loads(out)["kind"] == "no-plan"


def test_validate_json_reports_a_run_without_a_plan_as_invalid(capsys, tmp_path):
    run = tmp_path / "run.mcap"
    with ScriptedServer([proposal(["teleport ball1 roomb"])]) as server:
        tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-rounds", "1", "--llm-url", server.url, "-o", str(run))
    code, out, _ = tamp(capsys, "validate", "--json", str(run))
    assert code == exitcodes.PLAN_INVALID
    report = json.loads(out)["plans"][0]
    assert report["valid"] is False and report["failures"][0]["kind"] == "no-plan"


def test_a_goal_refused_in_every_round_leaves_a_run_file_with_its_answers(capsys, tmp_path):
    run = tmp_path / "run.mcap"
    with ScriptedServer([goal(("on", "ball1", "roomb"))]) as server:
        code, _, err = tamp(capsys, "plan", *GRIPPER, "--goal", "ball 1 on room b", "--llm-rounds", "2",
                            "--llm-url", server.url, "-o", str(run))
    assert code == exitcodes.MODEL_REJECTED, err
    messages = llm_messages(run)
    assert [m["purpose"] for m in messages] == ["goal", "goal"]
    assert "undefined predicate 'on'" in messages[1]["messages"][-1]["content"]
    assert read_run(run).inputs["problem"].text == open(GRIPPER[1]).read()    # the problem as given: no goal passed
    code, out, _ = tamp(capsys, "validate", str(run))
    assert code == exitcodes.PLAN_INVALID and f"exited {exitcodes.MODEL_REJECTED}: no plan: no goal" in out


def test_a_classical_run_without_a_plan_still_writes_no_run_file(capsys, tmp_path):
    run = tmp_path / "run.mcap"
    unsolvable = tmp_path / "p.pddl"
    unsolvable.write_text(open(GRIPPER[1]).read().replace("(at ball1 roomb)", "(at ball1 left)"))
    code, _, _ = tamp(capsys, "plan", GRIPPER[0], str(unsolvable), "-o", str(run))
    assert code == exitcodes.UNSOLVABLE and not run.exists()


def test_a_policy_refused_in_every_round_leaves_a_run_file_with_its_answers(capsys, tmp_path):
    pytest.importorskip("pybullet", reason="the kitchen scene needs pybullet (the robot extra)")
    from test_policy import SCENE, policy

    run = tmp_path / "run.mcap"
    with ScriptedServer([policy("import os\n")]) as server:
        code, _, _ = tamp(capsys, "policy", "put the cup on the counter", "--scene", SCENE, "--llm-url", server.url,
                          "--llm-rounds", "2", "-o", str(run))
    assert code == exitcodes.MODEL_REJECTED
    assert [m["answer"] for m in llm_messages(run)] == [policy("import os\n")] * 2
    code, out, _ = tamp(capsys, "validate", str(run))
    assert code == exitcodes.PLAN_INVALID and "the run has no plan" in out and f"exited {exitcodes.MODEL_REJECTED}" in out
