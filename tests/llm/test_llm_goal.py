"""`tamp plan D P --goal TEXT` (LLM+P): the model's goal is checked by tamp's own parser and
checker, a located error goes back to it as the next prompt; a goal that stays wrong (exit 41)
or cannot be reached (exit 11) is reported, not planned."""
import json

import pytest
from cli_support import tamp
from mcap.reader import make_reader
from scripted_server import ScriptedServer
from test_llm_plan import GRIPPER, answer, proposal

from tampcli import exitcodes


def goal(*literals) -> str:
    """A goal answer from ("at", "ball1", "roomb") tuples; ("not", ...) negates."""
    return answer("goal", "predicate", {"at": ("obj", "room"), "at-robby": ("room",)}, literals)


def test_the_models_goal_is_printed_and_planned(capsys, tmp_path):
    run = tmp_path / "run.mcap"
    with ScriptedServer([goal(("at", "ball1", "roomb"), ("not", "at-robby", "rooma"))]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "--goal", "take ball 1 to room b and stay there",
                              "--llm-url", server.url, "-o", str(run))
    assert code == exitcodes.SUCCESS, err
    assert "goal (written by the model, checked by tamp): (and (at ball1 roomb) (not (at-robby rooma)))" in err
    assert "take ball 1 to room b and stay there" in server.requests[0]["messages"][-1]["content"]
    assert "(pick ball1 rooma" in out and "(drop ball1 roomb" in out and "ball2" not in out
    code, out, _ = tamp(capsys, "validate", str(run))      # against the goal that was planned
    assert code == exitcodes.SUCCESS, out


@pytest.mark.parametrize("wrong, words", [
    (goal(("on", "ball1", "roomb")), ["undefined predicate 'on'", "^"]),
    (goal(("at", "ball1")), ["'at'", "2"]),
    (goal(("at", "ball1", "kitchen")), ["kitchen"]),
    ('{"goal": [', ["not valid JSON"]),
])
def test_a_goal_tamp_refuses_is_told_back_located_and_the_corrected_one_planned(capsys, wrong, words):
    with ScriptedServer([wrong, goal(("at", "ball1", "roomb"))]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "--goal", "ball 1 to room b", "--llm-url", server.url)
    assert code == exitcodes.SUCCESS, err
    said = server.requests[1]["messages"][-1]["content"]
    for word in words:
        assert word in said, (word, said)
    assert "(drop ball1 roomb" in out


def test_a_goal_wrong_in_every_round_is_reported_not_planned(capsys):
    with ScriptedServer([goal(("on", "ball1", "roomb"))]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "--goal", "ball 1 on room b", "--llm-rounds", "2",
                              "--llm-url", server.url)
    assert code == exitcodes.MODEL_REJECTED
    assert len(server.requests) == 2
    assert "undefined predicate 'on'" in err and not out.strip()


def test_an_unreachable_goal_is_reported_not_planned(capsys):
    # (at ball1 left): a ball is never "at" a gripper; the goal type-checks but no plan reaches it
    with ScriptedServer([goal(("at", "ball1", "left"))]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "--goal", "ball 1 in the left hand", "--llm-url", server.url)
    assert code == exitcodes.UNSOLVABLE
    assert "cannot be reached" in err and "(at ball1 left)" in err and not out.strip()


def test_the_model_can_write_the_goal_and_propose_its_plan(capsys, tmp_path):
    run = tmp_path / "run.mcap"
    answers = [goal(("at", "ball1", "roomb")), proposal(["pick ball1 rooma left", "move rooma roomb"]),
               proposal(["pick ball1 rooma left", "move rooma roomb", "drop ball1 roomb left"])]
    with ScriptedServer(answers) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "--goal", "ball 1 to room b", "-p", "llm",
                              "--llm-url", server.url, "-o", str(run))
    assert code == exitcodes.SUCCESS, err
    assert "the goal is not reached" in server.requests[2]["messages"][-1]["content"]
    assert "(drop ball1 roomb left)" in out
    with open(run, "rb") as f:
        purposes = [json.loads(m.data)["purpose"] for _, c, m in make_reader(f).iter_messages() if c.topic == "/llm"]
    assert purposes == ["goal", "plan", "plan"]


def test_an_ill_typed_goal_is_told_back_with_the_type_and_the_corrected_one_planned(capsys):
    depots = (GRIPPER[0].replace("gripper", "depots"), GRIPPER[1].replace("gripper", "depots"))
    wrong = json.dumps({"goal": [{"predicate": "on", "args": {"x": "truck0", "y": "pallet2"}, "negated": False}]})
    right = json.dumps({"goal": [{"predicate": "on", "args": {"x": "crate0", "y": "pallet2"}, "negated": False}]})
    with ScriptedServer([wrong, right]) as server:
        code, out, err = tamp(capsys, "plan", *depots, "--goal", "crate 0 on pallet 2", "--llm-url", server.url)
    assert code == exitcodes.SUCCESS, err
    said = server.requests[1]["messages"][-1]["content"]
    assert "object 'truck0' has type 'truck'" in said and "of predicate 'on' has type 'crate'" in said and "^" in said
    assert "goal (written by the model, checked by tamp): (and (on crate0 pallet2))" in err
