"""`tamp plan -p llm`: each mistake a model makes is caught by tamp's validator, told back in
words (the next request's last message) and repaired, by the model or by the fallback search;
the plan printed is always valid."""
import json
from pathlib import Path

import pytest
from cli_support import tamp
from mcap.reader import make_reader
from scripted_server import ScriptedServer

from tampcli import exitcodes
from tampcli.lang import load_task
from tampcli.plan import Plan, PlanStep
from tampcli.validate import validate_plan

DATA = Path(__file__).resolve().parent.parent / "data"
GRIPPER = (str(DATA / "gripper" / "domain.pddl"), str(DATA / "gripper" / "p01.pddl"))
PARAMS = {"move": ("from", "to"), "pick": ("obj", "room", "gripper"), "drop": ("obj", "room", "gripper")}
RIGHT = ["pick ball1 rooma left", "pick ball2 rooma right", "move rooma roomb", "drop ball1 roomb left",
         "drop ball2 roomb right", "move roomb rooma", "pick ball3 rooma left", "pick ball4 rooma right",
         "move rooma roomb", "drop ball3 roomb left", "drop ball4 roomb right"]


def answer(key: str, name_key: str, params: dict, calls) -> str:
    """The JSON a model answers: under `key`, each call ("pick ball1 rooma left", or a tuple; a
    goal literal may start with "not") with its arguments named as `params` says."""
    out = []
    for call in calls:
        words = call.split() if isinstance(call, str) else list(call)
        negated = words[0] == "not"
        name, *args = words[1:] if negated else words
        names = params.get(name, tuple(f"x{i}" for i in range(len(args))))
        item = {name_key: name, "args": dict(zip(names, args)) if len(names) >= len(args) else args}
        if key == "goal":
            item["negated"] = negated
        out.append(item)
    return json.dumps({key: out})


def proposal(steps) -> str:
    return answer("steps", "action", PARAMS, steps)


def printed_plan(out: str) -> Plan:
    """The plan on stdout (not a terminal: the IPC plan, one step a line)."""
    steps = []
    for line in out.splitlines():
        if line.startswith("("):
            name, *args = line[1:line.index(")")].split()
            steps.append(PlanStep(name, tuple(args)))
    return Plan(tuple(steps))


def assert_valid(out: str) -> Plan:
    plan = printed_plan(out)
    assert plan.steps
    assert validate_plan(*load_task(*GRIPPER)[:2], plan).valid
    return plan


def feedback(server, n=1) -> str:
    """What tamp said to the model after its n-th answer: the last message of the next request."""
    return server.requests[n]["messages"][-1]["content"]


MISTAKES = {
    # what the model answers first -> words the feedback must contain
    "unsatisfied precondition": (RIGHT[:2] + RIGHT[3:], ["step 3 (drop ball1 roomb left) cannot be applied",
                                                        "(at-robby roomb) must hold", "repair:"]),
    "missing step": (RIGHT[:-1], ["the goal is not reached", "(at ball4 roomb)"]),
    "hallucinated object": (["pick ball9 rooma left"] + RIGHT[1:], ["step 1 (pick ball9 rooma left)", "'ball9' is not an object"]),
    "hallucinated action": (["teleport ball1 roomb"] + RIGHT, ["step 1 (teleport ball1 roomb)", "no action 'teleport'"]),
    "wrong arity": (["move rooma"] + RIGHT, ["step 1 (move rooma)", "move takes 2 arguments", "gives 1"]),
}


@pytest.mark.parametrize("mistake", sorted(MISTAKES))
def test_a_mistake_is_told_back_in_words_and_the_corrected_plan_is_the_one_printed(capsys, mistake):
    wrong, words = MISTAKES[mistake]
    with ScriptedServer([proposal(wrong), proposal(RIGHT)]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    assert code == exitcodes.SUCCESS, err
    assert len(server.requests) == 2
    said = feedback(server)
    for word in words:
        assert word in said, (word, said)
    assert [f"{s.action} {' '.join(s.args)}" for s in assert_valid(out).steps] == RIGHT
    assert "the model's proposal, valid as it stood" in err


def test_malformed_json_is_told_back_and_the_next_answer_read(capsys):
    with ScriptedServer(['{"steps": [{"action": "pick", ', proposal(RIGHT)]) as server:
        code, out, _ = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    assert code == exitcodes.SUCCESS
    assert "not valid JSON" in feedback(server)
    assert len(assert_valid(out).steps) == len(RIGHT)


def test_every_request_asks_for_the_plan_schema_strictly_with_the_domains_actions(capsys):
    with ScriptedServer([proposal(RIGHT)]) as server:
        tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    response_format = server.requests[0]["response_format"]
    assert response_format["type"] == "json_schema" and response_format["json_schema"]["strict"] is True
    branches = response_format["json_schema"]["schema"]["properties"]["steps"]["items"]["anyOf"]
    assert sorted(b["properties"]["action"]["enum"][0] for b in branches) == ["drop", "move", "pick"]
    pick = next(b for b in branches if b["properties"]["action"]["enum"] == ["pick"])
    assert pick["properties"]["args"]["required"] == ["obj", "room", "gripper"]


def test_without_a_fallback_a_model_that_stays_wrong_gives_no_plan(capsys):
    with ScriptedServer([proposal(RIGHT[:-1])]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-rounds", "2", "--llm-url", server.url)
    assert code == exitcodes.UNSOLVED_INCOMPLETE
    assert len(server.requests) == 2
    assert not printed_plan(out).steps


@pytest.mark.parametrize("wrong", [RIGHT[:2] + RIGHT[3:], ["teleport ball1 roomb"], RIGHT[::-1], [],
                                   ["move rooma roomb"] * 5 + RIGHT[4:]])
def test_the_fallback_finishes_a_wrong_proposal_with_a_valid_plan(capsys, wrong, tmp_path):
    run = tmp_path / "run.mcap"
    with ScriptedServer([proposal(wrong)]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm(fallback=lama-first)", "--llm-rounds", "2",
                              "--llm-url", server.url, "-o", str(run))
    assert code == exitcodes.SUCCESS, err
    assert_valid(out)
    assert len(server.requests) == 2
    code, out, _ = tamp(capsys, "validate", str(run))
    assert code == exitcodes.SUCCESS, out


@pytest.mark.parametrize("wrong", [
    RIGHT[:2] + RIGHT[3:],                              # a step missing: bridged
    RIGHT[:2] + ["move roomb rooma"] + RIGHT[3:],       # a wrong step in its place: dropped, the right one bridged
])
def test_the_fallback_keeps_what_the_proposal_got_right(capsys, wrong):
    with ScriptedServer([proposal(wrong)]) as server:
        code, out, err = tamp(capsys, "plan", *GRIPPER, "-p", "llm(fallback=lama-first)", "--llm-rounds", "1",
                              "--llm-url", server.url)
    assert code == exitcodes.SUCCESS
    assert [f"{s.action} {' '.join(s.args)}" for s in assert_valid(out).steps] == RIGHT
    assert "the model's proposal, repaired by search" in err


def test_the_run_file_records_every_exchange_on_the_llm_channel(capsys, tmp_path):
    run = tmp_path / "run.mcap"
    with ScriptedServer([proposal(RIGHT[:-1]), proposal(RIGHT)], model="tiny") as server:
        code, _, _ = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url, "-o", str(run))
    assert code == exitcodes.SUCCESS
    with open(run, "rb") as f:
        messages = [json.loads(m.data) for _, channel, m in make_reader(f).iter_messages() if channel.topic == "/llm"]
    assert [m["index"] for m in messages] == [1, 2]
    assert messages[0]["answer"] == proposal(RIGHT[:-1]) and messages[1]["answer"] == proposal(RIGHT)
    assert messages[1]["messages"][-1]["content"] == feedback(server)
    assert {m["model"] for m in messages} == {"tiny"} and not any(m["cached"] for m in messages)
    assert messages[0]["schema"]["properties"]["steps"]
    with open(run, "rb") as f:
        settings = {r.name: r.metadata for r in make_reader(f).iter_metadata()}["tamp.llm"]
    assert settings["url"] == server.url and "key" not in " ".join(settings)
    code, out, _ = tamp(capsys, "validate", str(run))
    assert code == exitcodes.SUCCESS, out


def test_planners_lists_the_llm_planner(capsys):
    code, out, _ = tamp(capsys, "planners", "--json")
    assert code == exitcodes.SUCCESS
    assert any(e["name"] == "llm" for e in json.loads(out))


def test_htn_problems_are_refused_before_any_model_is_asked(capsys):
    htn = DATA / "htn" / "coffee-handwritten"
    with ScriptedServer([proposal(RIGHT)]) as server:
        code, _, err = tamp(capsys, "plan", str(htn / "domain.hddl"), str(htn / "problem.hddl"), "-p", "llm",
                            "--llm-url", server.url)
    assert code == exitcodes.USAGE_ERROR and "classical problems" in err
    assert not server.requests


def test_a_valid_proposal_with_a_step_irrelevant_to_the_goal_is_accepted_without_it(capsys):
    # (move rooma rooma) is valid but changes nothing: the grounder leaves it out of the task
    with ScriptedServer([proposal(["move rooma rooma"] + RIGHT)]) as server:
        code, out, _ = tamp(capsys, "plan", *GRIPPER, "-p", "llm", "--llm-url", server.url)
    assert code == exitcodes.SUCCESS and len(server.requests) == 1
    assert [f"{s.action} {' '.join(s.args)}" for s in assert_valid(out).steps] == RIGHT
