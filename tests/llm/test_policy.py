"""`tamp policy` against the scripted server on 127.0.0.1: the mistakes a model makes in policy
code are refused with the line and the reason, that reason is the next prompt, a repaired policy
runs in the kitchen scene, and its run file validates."""
import itertools
import json
from pathlib import Path

import pytest
from scripted_server import ScriptedServer

from tampcli import exitcodes
from tampcli.commands.group import click_main
from tampcli.record import read_run

pytest.importorskip("pybullet", reason="the kitchen scene needs pybullet (the robot extra)")
pytest.importorskip("openai", reason="the model client needs openai (the llm extra)")

SCENE = str(Path(__file__).resolve().parents[2] / "examples" / "kitchen" / "scene.json")
RIGHT = "cup = detect('cup')\ngrasp(cup)\nplace(cup, 'counter')\nsay('the cup is on the counter')\n"
MISTAKES = [        # (policy, the line and reason tamp must answer with)
    ("import os\nos.remove('run.mcap')\n", "line 1, column 1: imports are not allowed"),
    ("cup = detect('cup')\nkind = cup.__class__\n", "line 2, column 8: attribute access `cup.__class__`"),
    ("x = getattr(detect('cup'), 'pose')\n", "line 1, column 5: `getattr` is not allowed"),
    ("log = open('/tmp/log.txt')\n", "line 1, column 7: `open` is not allowed"),
    ("while True:\n    grasp('cup')\n", "line 1, column 1: while loops are not allowed"),
    ("pick_up('cup')\n", "line 1, column 1: unknown skill `pick_up`"),
    ("grasp('cup')\nplace('cup', 'counter', 'gently')\n",
     "line 2, column 1: `place(obj, surface)` takes 2 arguments, given 3"),
    ("place('cup', 'counter')\n", "line 1, column 1: place('cup', 'counter') failed: the hand holds nothing"),
]


def policy(code):
    return json.dumps({"code": code})


@pytest.mark.parametrize("answer, code", [
    (policy(RIGHT), RIGHT),
    ("```json\n" + policy(RIGHT) + "\n```", RIGHT),         # the JSON asked for, fenced
    ("```python\n" + RIGHT + "```", RIGHT),                  # the policy alone, fenced
    ('{"code": "  "}', None),
])
def test_the_policy_is_read_from_the_answer_however_it_is_wrapped(answer, code):
    from tampcli.llm.policy.loop import answer_code

    assert answer_code(answer) == code


def tamp_policy(server, *args):
    return click_main(["policy", "put the cup on the counter", "--scene", SCENE, "--llm-url", server.url, *args])


def last_prompt(request):
    return request["messages"][-1]["content"]


def test_each_mistake_is_refused_fed_back_and_repaired(tmp_path, capsys):
    run = tmp_path / "run.mcap"
    with ScriptedServer([policy(code) for code, _ in MISTAKES] + [policy(RIGHT)]) as server:
        code = tamp_policy(server, "--llm-rounds", str(len(MISTAKES) + 1), "-o", str(run))
    assert code == exitcodes.SUCCESS, capsys.readouterr().err
    assert len(server.requests) == len(MISTAKES) + 1
    for number, (_, said) in enumerate(MISTAKES):
        following = server.requests[number + 1]
        assert said in last_prompt(following)
        assert following["messages"][-2] == {"role": "assistant", "content": policy(MISTAKES[number][0])}
    assert server.requests[0]["response_format"]["json_schema"]["schema"]["required"] == ["code"]
    out = capsys.readouterr()
    assert "(place cup " in out.out and "the policy said: the cup is on the counter" in out.err

    recorded = read_run(run)
    assert recorded.inputs["policy"].text == RIGHT
    assert "(:goal (and (on cup counter)))" in recorded.inputs["problem"].text
    assert [s.action for s in recorded.plan.steps] == ["move-free", "pick", "move-holding", "place"]
    exchanges = recorded.channels["/llm"]
    assert [e["purpose"] for e in exchanges] == ["policy"] * (len(MISTAKES) + 1)
    assert exchanges[-1]["answer"] == policy(RIGHT)
    assert click_main(["validate", str(run)]) == exitcodes.SUCCESS


def test_a_policy_using_above_move_to_and_loops_runs_and_validates(tmp_path):
    code = ("for o in objects():\n"
            "    if on(o, 'counter'):\n"
            "        move_to(above(o))\n"
            "        grasp(o)\n"
            "        place(o, 'table')\n"
            "move_to(home())\n"
            "if on('plate', 'table') and holding() is None:\n"
            "    say('done')\n")
    run = tmp_path / "run.mcap"
    with ScriptedServer([policy(code)]) as server:
        assert tamp_policy(server, "-o", str(run)) == exitcodes.SUCCESS
    steps = read_run(run).plan.steps
    assert [s.action for s in steps] == ["move-free", "pick", "move-holding", "place", "move-free"]
    assert steps[1].args[0] == "plate" and steps[-1].args[-1] == "q0"
    assert click_main(["validate", str(run)]) == exitcodes.SUCCESS


def test_when_every_round_is_refused_the_exit_code_says_so(capsys):
    with ScriptedServer([policy("import os\n")]) as server:
        code = tamp_policy(server, "--llm-rounds", "2")
    assert code == exitcodes.MODEL_REJECTED
    assert len(server.requests) == 2
    err = capsys.readouterr().err
    assert "no plan: none of the model's 2 policies" in err and "imports are not allowed" in err


def test_an_answer_without_code_is_asked_again():
    with ScriptedServer(['{"text": "sure"}', policy(RIGHT)]) as server:
        assert tamp_policy(server) == exitcodes.SUCCESS
    assert 'answer with JSON {"code": "..."}' in last_prompt(server.requests[1])


def test_place_skips_a_spot_where_another_object_stands(monkeypatch):
    """The pose test and the approach test each refuse a spot on top of the plate."""
    from tampcli.geometry.poses import Pose
    from tampcli.llm.policy.scene_skills import SceneSkills
    from tampcli.streams import load_task

    kitchen = Path(SCENE).parent
    task = load_task(kitchen / "domain.pddl", kitchen / "problem.pddl")
    geometry = task.code.module.GEOMETRY
    plate = task.values["p0-plate"].value
    on_the_plate = Pose((plate.position[0], plate.position[1], 0.85), plate.orientation)   # the cup's height there
    sampled = geometry.sample_pose
    monkeypatch.setattr(geometry, "sample_pose",
                        lambda obj, place, rng: itertools.chain([on_the_plate], sampled(obj, place, rng)))
    skills = SceneSkills(task)
    skills.call("grasp", ("cup",))
    skills.call("place", ("cup", "counter"))
    placed = skills.values[skills.poses["cup"]]
    assert placed != on_the_plate and skills.poses["cup"] != "p1"      # p1: the first sample, refused


def test_a_transfer_carries_the_attachment_the_pick_closed_with(monkeypatch):
    """One attachment from the pick on: the motion checked and recorded carries the pick's, even
    where the motion stream's (from the grasp alone) is off from it by a fraction of a millimetre."""
    from dataclasses import replace

    from tampcli.geometry.execution import execution
    from tampcli.geometry.poses import Pose
    from tampcli.llm.policy.scene_skills import SceneSkills
    from tampcli.streams import load_task

    kitchen = Path(SCENE).parent
    task = load_task(kitchen / "domain.pddl", kitchen / "problem.pddl")
    geometry = task.code.module.GEOMETRY
    planned = geometry.plan_holding_motion

    def nominal(*args, **kwargs):
        for motion in planned(*args, **kwargs):
            yield None if motion is None else replace(motion, attachment=replace(
                motion.attachment, object_in_link=motion.attachment.object_in_link * Pose((0.0003, 0.0, 0.0))))
    monkeypatch.setattr(geometry, "plan_holding_motion", nominal)
    skills = SceneSkills(task)
    skills.call("grasp", ("cup",))
    skills.call("place", ("cup", "counter"))
    segments = execution(skills.plan())
    pick = next(s for s in segments if s.kind == "pick" and s.attachment is not None)
    transfer = next(s for s in segments if s.action.startswith("(move-holding"))
    assert transfer.attachment == pick.attachment


def test_in_the_blocked_scene_the_geometry_says_why_and_the_model_moves_the_obstacle(tmp_path, capsys):
    blocked = str(Path(SCENE).parents[1] / "blocked" / "scene.json")
    answers = ["grasp('target')\nplace('target', 'counter')\n",
               "grasp('obstacle')\nplace('obstacle', 'counter')\n",
               "grasp('obstacle')\nplace('obstacle', 'table')\ngrasp('target')\nplace('target', 'counter')\n"]
    run = tmp_path / "run.mcap"
    with ScriptedServer([policy(code) for code in answers]) as server:
        code = click_main(["policy", "put the target on the counter", "--scene", blocked, "--llm-url", server.url,
                           "-o", str(run)])
    assert code == exitcodes.SUCCESS
    assert ("line 1, column 1: grasp('target') failed: no grasp of target: every approach the arm can reach runs "
            "the hand or target into obstacle") in last_prompt(server.requests[1])
    assert "no (stackable obstacle counter) in its :init" in last_prompt(server.requests[2])
    capsys.readouterr()
    assert click_main(["validate", str(run)]) == exitcodes.SUCCESS, capsys.readouterr()


@pytest.mark.parametrize("flags,said", [(["--monologue", "--saycan"], "choose one"),
                                        (["--steps", "3"], "--steps is for --monologue and --saycan"),
                                        (["--no-physics"], "--no-physics for --monologue")])
def test_modes_that_do_not_go_together_are_refused_before_any_model_or_scene(flags, said, capsys, monkeypatch):
    # no --llm-url and no endpoint in the environment: the usage error must come first, not exit 40
    for name in ("TAMP_LLM_URL", "OPENAI_BASE_URL"):
        monkeypatch.delenv(name, raising=False)
    code = click_main(["policy", "put the cup on the counter", "--scene", SCENE, *flags])
    assert code == exitcodes.USAGE_ERROR
    assert said in capsys.readouterr().err
