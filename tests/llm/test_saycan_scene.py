"""SayCan on the robot kitchen (`tamp policy --saycan`): the affordance is the streams' success
rate for each skill, so a skill the model wants but the geometry cannot do is never done."""
import json
import re
from pathlib import Path

import pytest
from scripted_server import ScriptedServer

from tampcli import exitcodes
from tampcli.commands.group import click_main
from tampcli.record import read_run

pytest.importorskip("pybullet", reason="the kitchen scene needs pybullet (the robot extra)")
pytest.importorskip("openai", reason="the model client needs openai (the llm extra)")

KITCHEN = Path(__file__).resolve().parents[2] / "examples" / "kitchen"
INSTRUCTION = "put the cup on the counter and the plate on the table"


def following(plan, favourite=None):
    """A model that scores the next label of `plan` 0.9, the rest 0.1, and `favourite` always 1."""
    def answer(body):
        prompt = body["messages"][-1]["content"]
        done = prompt.split("Steps taken so far:\n")[1].split("\nThe steps")[0]
        step = plan[0 if done == "none yet" else len(done.splitlines())]
        listed = re.findall(r"^- (\(.*\))$", prompt, re.MULTILINE)
        return json.dumps({"scores": [{"action": a, "score": 1.0 if a == favourite else 0.9 if a == step else 0.1}
                                      for a in listed]})
    return answer


def test_saycan_in_the_kitchen_reaches_the_instruction_and_validates(tmp_path, capsys):
    run = tmp_path / "run.mcap"
    plan = ["(grasp cup)", "(place cup counter)", "(grasp plate)", "(place plate table)", "(done)"]
    with ScriptedServer([following(plan)]) as server:
        # seed 0's counter place for the cup happens to leave the plate no reachable grasp: SayCan
        # is greedy, one step at a time (seeds 1 and 2 reach the instruction too)
        code = click_main(["policy", INSTRUCTION, "--scene", str(KITCHEN / "scene.json"), "--saycan", "--explain",
                           "--llm-url", server.url, "-o", str(run), "--seed", "1"])
    err = capsys.readouterr().err
    assert code == exitcodes.SUCCESS, err
    assert len(server.requests) == 5
    assert "saycan step 1: (grasp cup)" in err and "saycan step 5: (done)" in err
    recorded = read_run(run)
    assert recorded.inputs["policy"].text.startswith("grasp('cup')\n")
    assert click_main(["validate", str(run)]) == exitcodes.SUCCESS


def test_a_skill_the_streams_cannot_do_has_no_affordance_and_is_never_done(monkeypatch):
    from tampcli.llm.openai_chat import OpenAIChat
    from tampcli.llm.policy.saycan_scene import saycan_in_scene
    from tampcli.streams import load_task

    task = load_task(KITCHEN / "domain.pddl", KITCHEN / "problem.pddl")
    geometry = task.code.module.GEOMETRY
    sample_grasp = geometry.sample_grasp
    monkeypatch.setattr(geometry, "sample_grasp", lambda obj, rng=None: iter(()) if obj == "cup" else sample_grasp(obj, rng))
    with ScriptedServer([following(["(grasp plate)", "(place plate table)", "(done)"], favourite="(grasp cup)")]) as server:
        outcome, choices = saycan_in_scene(OpenAIChat(server.url), INSTRUCTION, task)
    assert [c.chosen for c in choices] == ["(grasp plate)", "(place plate table)", "(done)"]
    first = {c.label: c for c in choices[0].candidates}
    assert first["(grasp cup)"].usefulness == 1.0 and first["(grasp cup)"].affordance == 0.0
    assert "(grasp cup) 1.00x0=0.00" in choices[0].render()
    assert outcome.validation.valid and all(s.args[0] != "cup" for s in outcome.plan.steps if s.action == "pick")


def test_tamp_plan_saycan_on_the_robot_problem_ends_when_its_goal_holds(tmp_path, capsys):
    run = tmp_path / "run.mcap"
    plan = ["(grasp plate)", "(place plate table)", "(grasp cup)", "(place cup counter)"]
    with ScriptedServer([following(plan)]) as server:
        code = click_main(["plan", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"), "-p", "saycan",
                           "--llm-url", server.url, "-o", str(run)])
    assert code == exitcodes.SUCCESS, capsys.readouterr().err
    assert len(server.requests) == 4                    # no (done) asked for: the validator says the goal holds
    assert "Instruction: reach the goal (and (on cup counter) (on plate table))" in \
        server.requests[0]["messages"][-1]["content"]
    recorded = read_run(run)
    assert "(:goal (and (on cup counter) (on plate table)))" in recorded.inputs["problem"].text
    assert click_main(["validate", str(run)]) == exitcodes.SUCCESS


def test_tamp_plan_saycan_that_stops_short_of_the_goal_says_so_once(capsys):
    with ScriptedServer([following(["(grasp plate)"], favourite="(done)")]) as server:
        code = click_main(["plan", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"), "-p", "saycan",
                           "--llm-url", server.url])
    err = capsys.readouterr().err
    assert code == exitcodes.UNSOLVED_INCOMPLETE, err
    assert err.count("no plan: ") == 1 and "no plan: the goal does not hold after the" in err
