"""Two arms moving at once (geometry/team.py, team_motion.py): the product joint space, its
validity check of the arms against each other, the planner, and `tamp validate`'s walk of a team
motion with both arms where they are at each checked instant."""
import json
import math
import random
from dataclasses import replace

import pytest

pytest.importorskip("pybullet", reason="the robots' URDFs come from pybullet_data")
pytest.importorskip("ompl", reason="team motions are planned with OMPL's bindings")

from tampcli.geometry import paths
from tampcli.geometry.ik import InverseKinematics
from tampcli.geometry.motion import MotionPlanner
from tampcli.geometry.poses import Pose, quat_from_rpy
from tampcli.geometry.scene_file import parse_scene
from tampcli.geometry.team import TeamChecker, TeamSpace, TeamTrajectory, first_team_collision
from tampcli.geometry.team_motion import TeamMotionPlanner
from tampcli.geometry.world import World
from tampcli.plan import Plan, PlanStep
from tampcli.validate.geometry import validate_geometry

SCENE_JSON = {
    "robots": [{"name": "left", "model": "panda", "base": [0, 0, 0.7]},
               {"name": "right", "model": "panda", "base": {"xyz": [1.2, 0, 0.7], "rpy_deg": [0, 0, 180]}}],
    "fixed": [{"name": "table", "box": [0.8, 0.6, 0.7], "pose": [0.6, 0, 0.35]}]}
SCENE = parse_scene(json.dumps(SCENE_JSON), "scene.json")


def reach(arm, x: float, y: float, z: float = 1.0) -> tuple:
    q = InverseKinematics(arm).solve(Pose((x, y, z), quat_from_rpy(math.pi, 0, 0)), random.Random(0),
                                     collision_free=False)
    assert q is not None
    return q


@pytest.fixture(scope="module")
def crossing():
    """The left hand sweeps across the middle (y 0.3 -> -0.3 at x 0.6) while the right hand comes
    in along y = 0 (x 0.85 -> 0.58): each way is free with the other arm where it starts (as one
    arm's motion is planned, the other standing), but the two hands meet half way when both go
    straight at once."""
    w = World(SCENE)
    left, right = w.arm("left"), w.arm("right")
    ends = {"left": (reach(left, 0.6, 0.3), reach(left, 0.6, -0.3)),
            "right": (reach(right, 0.85, 0.0), reach(right, 0.58, 0.0))}
    yield w, ends
    w.close()


def test_each_arm_planned_alone_goes_straight_but_the_two_collide_at_once(crossing):
    w, ends = crossing
    left, right = w.arm("left"), w.arm("right")
    alone = {}
    for arm, other in ((left, right), (right, left)):
        with w.placed(arms={other.robot.name: ends[other.robot.name][0]}):
            path = MotionPlanner(arm).plan(*ends[arm.robot.name])
        assert path is not None and len(path) == 2, "planned alone, each arm goes straight"
        alone[arm.robot.name] = path
    together = TeamSpace([left, right]).timed([TeamSpace([left, right]).join(q) for q in zip(*alone.values())])
    found = first_team_collision(w, together)
    assert found is not None and 0 < found.time < together.duration
    assert {c.a.split("/")[0] for c in found.contacts} | {c.b.split("/")[0] for c in found.contacts} == {"left", "right"}


def test_the_team_planner_plans_both_arms_at_once_around_each_other(crossing):
    w, ends = crossing
    space = TeamSpace([w.arm("left"), w.arm("right")])
    start, goal = space.join([ends["left"][0], ends["right"][0]]), space.join([ends["left"][1], ends["right"][1]])
    planner = TeamMotionPlanner(space, seed=0)
    with w.saved():
        free = TeamChecker(space).compile()
        planner.setup(free, start, goal)
        status = planner.solve(10.0)
        assert status == "exact" and planner.planner == "rrtconnect" and len(planner.path) > 2    # not straight
        trapezoid, fastest = space.timed(planner.path), space.timed(planner.path, free)
    for motion in (trapezoid, fastest):
        assert motion.robots == ("left", "right") and motion.parts[0].start == ends["left"][0]
        assert motion.parts[0].end == ends["left"][1] and motion.parts[1].end == ends["right"][1]
        assert first_team_collision(w, motion) is None
    assert fastest.duration <= trapezoid.duration and trapezoid.motion["timing"] == "trapezoid"
    planner.clear()
    assert planner.path is None


def test_the_team_check_sees_the_arms_and_what_they_hold(crossing):
    w, ends = crossing
    space = TeamSpace([w.arm("left"), w.arm("right")])
    free = TeamChecker(space).compile()
    with w.saved():
        assert free(space.join([ends["left"][0], ends["right"][0]]))
        both_at_middle = space.join([reach(w.arm("left"), 0.6, 0.0), reach(w.arm("right"), 0.6, 0.0)])
        assert not free(both_at_middle)
        contacts = TeamChecker(space).contacts(both_at_middle)
    assert any(c.a.startswith("left/") and c.b.startswith("right/") or c.a.startswith("right/")
               and c.b.startswith("left/") for c in contacts), contacts


def test_a_team_motion_reads_back_from_its_json(crossing):
    w, ends = crossing
    space = TeamSpace([w.arm("left"), w.arm("right")])
    motion = space.timed([space.join([ends["left"][0], ends["right"][0]]), space.join([ends["left"][1], ends["right"][1]])])
    assert TeamTrajectory.from_json(json.loads(json.dumps(motion.to_json()))) == motion
    combined = motion.combined()
    assert combined.joint_names[0] == "left/panda_joint1" and combined.joint_names[-1] == "right/panda_joint7"
    with pytest.raises(ValueError, match="same times"):
        TeamTrajectory((motion.parts[0], replace(motion.parts[1], times=tuple(2 * t for t in motion.parts[1].times))))


def _plan(*values) -> Plan:
    return Plan(tuple(PlanStep(f"step{k}", (f"t{k}",), values={f"t{k}": {"value": v.to_json()}})
                      for k, v in enumerate(values, 1)))


def test_validate_walks_a_team_motion_with_both_arms_at_each_instant(crossing):
    """Both arms from their scene starts to where the crossing starts, then straight across together:
    the hands touch half way, which validate reports with both robots named; the same two
    motions one after the other pass."""
    w, ends = crossing
    left, right = w.arm("left"), w.arm("right")
    space = TeamSpace([left, right])
    start = space.join([left.start_conf, right.start_conf])
    there = space.join([ends["left"][0], ends["right"][0]])
    with w.saved():
        planner = TeamMotionPlanner(space, seed=0)
        planner.setup(TeamChecker(space).compile(), start, there)
        assert planner.solve(10.0) == "exact"
    getting_there = space.timed(planner.path)
    across = space.timed([there, space.join([ends["left"][1], ends["right"][1]])])
    report = validate_geometry(SCENE, _plan(getting_there, across))
    collisions = [f for f in report.failures if f.kind == "collision"]
    assert [f.step for f in collisions] == [2], report.render()
    begin = getting_there.duration
    assert begin < collisions[0].time < begin + across.duration
    assert {b.split("/")[0] for b in collisions[0].bodies} == {"left", "right"}
    one_by_one = _plan(getting_there, across.parts[0], across.parts[1])
    assert validate_geometry(SCENE, one_by_one).valid


def test_validate_checks_each_part_of_a_team_motion_starts_where_its_robot_stands(crossing):
    w, ends = crossing
    left, right = w.arm("left"), w.arm("right")
    space = TeamSpace([left, right])
    jump = space.timed([space.join([left.start_conf, ends["right"][1]]), space.join([left.start_conf, right.start_conf])])
    report = validate_geometry(SCENE, _plan(jump))
    assert [f.kind for f in report.failures if f.kind == "continuity"] == ["continuity"], report.render()
    assert paths.distance(jump.parts[1].start, right.start_conf) > 0.1


def test_the_cfree_tests_take_a_team_motion_arm_by_arm(crossing):
    from tampcli.geometry.streams import GeometricStreams

    w, ends = crossing
    g = GeometricStreams(SCENE)
    try:
        space = TeamSpace([g.world.arm("left"), g.world.arm("right")])
        motion = space.timed([space.join([ends["left"][0], ends["right"][0]]),
                              space.join([ends["left"][1], ends["right"][1]])])
        assert g.test_cfree_traj_conf(motion, "right", ends["right"][0])      # its own robot: checked as planned
        # the table (the scene has no movable object) where it stands, and lifted into the hands' way
        assert g.test_cfree_traj_pose(motion, "table", Pose((0.6, 0.0, 0.35)))
        assert not g.test_cfree_traj_pose(motion, "table", Pose((0.6, 0.0, 0.65)))
    finally:
        g.close()


def test_an_object_both_hands_hold_stays_held_when_one_lets_go():
    """A handover's moment: both hands on the box, the taker's then the giver's; the giver letting
    go leaves it in the other hand, still colliding with the table as a held object does."""
    scene = parse_scene(json.dumps({**SCENE_JSON,
                                    "movable": [{"name": "box", "box": [0.05, 0.05, 0.05], "pose": [0.6, 0.2, 0.725]}]}),
                        "scene.json")
    with World(scene) as w:
        left, right = w.arm("left"), w.arm("right")
        into_table = reach(left, 0.6, 0.0, z=0.78)          # the hand 8 cm over the table
        below = Pose((0.0, 0.0, -0.1))                      # the box hangs 10 cm below the tool: in the table
        assert left.checker.conf_free(into_table)
        left.attach(left.attachment_for("box", below))
        assert not left.checker.conf_free(into_table)
        right.attach(right.attachment_for("box", below))
        right.detach()
        assert left.attachment is not None and not left.checker.conf_free(into_table)
