"""Centring a grasp on where the object is best seen before the hand goes down."""
from __future__ import annotations

import math
import random
from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="executing a robot plan needs pybullet: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="planning the kitchen needs OMPL's bindings (the robot extra)")

from tampcli.execute import executor as executor_module  # noqa: E402
from tampcli.execute.executor import ExecuteOptions, Executor  # noqa: E402
from tampcli.execute.monitor import LOOKED  # noqa: E402
from tampcli.execute.noise import NoiseModel  # noqa: E402
from tampcli.geometry.approach import plan_approach, recentred  # noqa: E402
from tampcli.geometry.grasps import cylinder_grasp  # noqa: E402
from tampcli.geometry.ik import InverseKinematics  # noqa: E402
from tampcli.geometry.poses import Pose  # noqa: E402

KITCHEN = Path(__file__).resolve().parents[2] / "examples" / "kitchen"
PLANNER = {"time_limit": 60}
OFF = 0.025         # m: more than the hand's slack (2 cm) and the fingers' clearance about the cup (9 mm)


@pytest.fixture(scope="module")
def task():
    from tampcli.streams import load_task

    return load_task(KITCHEN / "domain.pddl", KITCHEN / "problem.pddl")


@pytest.fixture(scope="module")
def kitchen(task):
    from tampcli.geometry.world import World

    with World(task.code.module.GEOMETRY.scene) as world:
        yield world


def shifted(pose: Pose, dx: float, dy: float = 0.0) -> Pose:
    x, y, z = pose.position
    return Pose.of((x + dx, y + dy, z), pose.orientation)


def test_a_recentred_approach_starts_where_the_planned_one_did_and_grasps_the_object_where_it_is(kitchen):
    world, rng = kitchen, random.Random(0)
    cup = world.scene.body("cup")
    ik = InverseKinematics(world)
    grasp = cylinder_grasp("cup", cup.shape, world.scene.robot.gripper, "top", 0.0)
    with world.placed(park_others=True):
        planned = plan_approach(world, ik, "cup", cup.pose, grasp, rng)
        assert planned is not None
        there = shifted(cup.pose, 0.012, -0.008)
        moved = recentred(world, ik, planned, there, rng)
    assert moved is not None and moved.pose == there and moved.grasp == grasp
    assert moved.approach_conf == planned.approach_conf       # the plan's motion before it ends there
    _, back = moved.executed(holding=False)
    assert back.end == planned.approach_conf                  # and the plan's motion after it starts there
    reached, wanted = world.tool_pose(moved.grasp_conf), grasp.tool_pose(there)
    assert math.dist(reached.position, wanted.position) < 1e-3
    # the fingers come down over the object where it is, not where it was planned
    over = grasp.approach_pose(there).position
    assert min(math.dist(world.tool_pose(q).position, over) for q in moved.path.positions) < 1e-3


@pytest.fixture
def cup_seen_off(monkeypatch, task):
    """Where it starts, the cup is always seen OFF metres off along x; a closer look (sigma 0)
    and every other sighting are exact."""
    start = task.code.module.GEOMETRY.scene.body("cup").pose

    def observe(pose, noise, rng):
        if noise.pose_sigma and math.dist(pose.position, start.position) < 1e-3:
            return shifted(pose, OFF)
        return pose
    monkeypatch.setattr(executor_module, "observe", observe)


# what the robot believes of its sightings and looks (observe is the fixture's)
NOISE = NoiseModel(pose_sigma=0.01, look_sigma=0.0)


def test_resense_centres_the_grasp_on_a_closer_look_and_needs_no_replan(task, cup_seen_off):
    trial = Executor(task, ExecuteOptions("resense", noise=NOISE, planner=PLANNER)).trial(0)
    assert trial.success, trial.outcome
    # (a first plan the planner did not find in time, on a loaded machine, is looked again for)
    assert not [r for r in trial.replans if "look" in r.reason and "no first plan" not in r.reason]
    assert not [d for d in trial.divergences if d.kind == LOOKED]
    # the first pick is the one at the cup seen off (a plan may pick it again later, to regrasp it)
    centred = [o for o in trial.observations if o.get("when") == "centring the grasp of cup"]
    assert centred and centred[0]["before_step"] == next(
        k for k, s in enumerate(trial.executed, 1) if s.action == "pick" and s.args[0] == "cup")
    truth = task.code.module.GEOMETRY.scene.body("cup").pose
    assert math.dist(centred[0]["pose"].position[:2], truth.position[:2]) < 1e-3     # the true cup settles a little
    assert math.dist(centred[0]["planned"].position[:2], truth.position[:2]) == pytest.approx(OFF, abs=1e-6)
    # the step run is the centred one: its approach goes down to the cup where it is
    pick = next(s for s in trial.executed if s.action == "pick" and s.args[0] == "cup")
    assert pick.args[1].startswith("seen")


def test_open_loop_grasps_where_it_saw_the_cup(task, cup_seen_off):
    from tampcli.geometry.approach import Approach
    from tampcli.geometry.execution import motion_value

    trial = Executor(task, ExecuteOptions("open-loop", noise=NOISE, planner=PLANNER)).trial(0)
    assert not [o for o in trial.observations if o.get("when", "").startswith("centring")]
    truth = task.code.module.GEOMETRY.scene.body("cup").pose
    pick = next(s for s in trial.executed if s.action == "pick" and s.args[0] == "cup")
    approach = next(m for m in (motion_value(e["value"]) for e in pick.values.values()) if isinstance(m, Approach))
    assert math.dist(approach.pose.position[:2], truth.position[:2]) == pytest.approx(OFF, abs=1e-6)


def test_a_re_pick_after_a_place_counts_where_the_hand_put_the_object_as_a_sighting():
    # clean-and-cook puts the celery in the sink and picks it again: where the hand put it is
    # known as well as the celery sat in the hand, so the re-pick's estimate is better than the
    # sightings since the place alone make it (sigma / sqrt(n) for n sightings of sigma)
    from tampcli.streams import load_task

    folder = KITCHEN.parent / "clean-and-cook"
    task = load_task(folder / "domain.pddl", folder / "problem.pddl")
    noise = NoiseModel(pose_sigma=0.01)
    trial = Executor(task, ExecuteOptions("replan-on-divergence", noise=noise, planner=PLANNER)).trial(0)
    placed = [k for k, s in enumerate(trial.executed, 1) if s.action == "place" and s.args[0] == "celery"]
    again = [o for o in trial.observations if o.get("when") == "centring the grasp of celery"
             and placed and o["before_step"] > placed[0]]
    assert again, "no re-pick of the celery after its first place was centred"
    first = again[0]
    assert first["sigma"] < noise.pose_sigma / math.sqrt(first["sightings"]) - 1e-6
