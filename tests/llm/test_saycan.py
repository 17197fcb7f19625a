"""The saycan planner against the scripted server: the argmax of usefulness x affordance, so an
action the model prefers but that cannot be done now is never executed; the goal reached on a
small blocks problem; every step explained; a model that wanders is stopped by the step limit and
reported (exit 12), or finished by the fallback search."""
import json
import re
from pathlib import Path

import pytest
from scripted_server import ScriptedServer

from tampcli import exitcodes
from tampcli.commands.group import click_main
from tampcli.llm.saycan import choose

pytest.importorskip("openai", reason="the model client needs openai (the llm extra)")

DATA = Path(__file__).resolve().parents[1] / "data" / "blocks"
PLAN = ["(pick-up b)", "(stack b a)", "(pick-up c)", "(stack c b)", "(pick-up d)", "(stack d c)"]
TEMPTING = "(stack a d)"        # a ground action of the task that never applies from the start (a is not held)


def candidates(body) -> list[str]:
    return re.findall(r"^- (\(.*\))$", body["messages"][-1]["content"], re.MULTILINE)


def taken(body) -> int:
    done = body["messages"][-1]["content"].split("Steps taken so far:\n")[1].split("\nThe state now")[0]
    return 0 if done == "none yet" else len(done.splitlines())


def knows_the_plan(body) -> str:
    """Scores the next step of PLAN 0.9, the other candidates 0.1, and an action that cannot be
    done now, and one the task does not have, 1.0."""
    step = PLAN[taken(body)]
    scores = [{"action": c, "score": 0.9 if c == step else 0.1} for c in candidates(body)]
    return json.dumps({"scores": [{"action": TEMPTING, "score": 1.0}, {"action": "(fly a)", "score": 1.0}, *scores]})


def wanders(body) -> str:
    """Picks a up and puts it down again, for ever."""
    return json.dumps({"scores": [{"action": c, "score": 1.0 if c in ("(pick-up a)", "(put-down a)") else 0.0}
                                  for c in candidates(body)]})


def tamp_plan(server, planner, *args):
    return click_main(["plan", str(DATA / "domain.pddl"), str(DATA / "p01.pddl"), "-p", planner,
                       "--llm-url", server.url, *args])


def test_saycan_reaches_the_goal_and_never_executes_what_cannot_be_done(tmp_path, capsys):
    plan_file = tmp_path / "plan"
    with ScriptedServer([knows_the_plan]) as server:
        code = tamp_plan(server, "saycan", "--explain", "--plan-file", str(plan_file))
    out = capsys.readouterr()
    assert code == exitcodes.SUCCESS, out.err
    assert plan_file.read_text().splitlines()[:-1] == PLAN
    assert len(server.requests) == len(PLAN)               # one request per step
    first = server.requests[0]
    listed = first["response_format"]["json_schema"]["schema"]["properties"]["scores"]["items"]
    assert listed["properties"]["action"]["enum"] == candidates(first)
    assert TEMPTING not in candidates(first)
    assert "saycan step 1: (pick-up b)" in out.err
    assert f"ignored: {TEMPTING} (1.00): it does not apply in this state" in out.err
    assert "ignored: (fly a) (1.00): the task has no such action" in out.err
    assert "(pick-up b) 0.90x1=0.90" in out.err
    assert "saycan: the goal holds after 6 steps" in out.err
    assert click_main(["validate", str(DATA / "domain.pddl"), str(DATA / "p01.pddl"), str(plan_file)]) == 0


def test_a_wandering_model_is_stopped_and_reported():
    with ScriptedServer([wanders]) as server:
        code = tamp_plan(server, "saycan")
    assert code == exitcodes.UNSOLVED_INCOMPLETE
    assert len(server.requests) == 100


def test_the_fallback_finishes_what_the_model_could_not(capsys):
    with ScriptedServer([wanders]) as server:
        code = tamp_plan(server, "saycan(fallback=lama-first)")
    assert code == exitcodes.SUCCESS
    assert "lama-first finished the plan" in capsys.readouterr().err


def test_the_argmax_is_of_usefulness_times_affordance_and_ties_go_to_the_first_listed():
    answer = json.dumps({"scores": [{"action": "(a)", "score": 0.9}, {"action": "(b)", "score": 0.5},
                                    {"action": "(C)", "score": 0.5}]})
    affordances = {0: 0.5, 1: 1.0, 2: 1.0}
    choice = choose(answer, [0, 1, 2], ["(a)", "(b)", "(c)"], 0, {}, lambda state, a: affordances[a], 1)
    assert choice.chosen == "(b)"                           # 0.45 < 0.5 = 0.5: the first of the ties
    unread = choose("not json", [0, 1], ["(a)", "(b)"], 0, {}, None, 1)
    assert unread.chosen == "(a)" and unread.unread.startswith("not valid JSON")


def test_saycan_and_the_policy_modes_are_listed_by_tamp_planners(capsys):
    assert click_main(["planners", "--json"]) == 0
    names = {entry["name"] for entry in json.loads(capsys.readouterr().out)}
    assert {"saycan", "llm", "tamp policy", "tamp policy --monologue", "tamp policy --saycan"} <= names
