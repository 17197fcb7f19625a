"""A grasp that holds in physics: a deep side grasp of a tall box keeps it where a shallow one lets it go.

examples/blocked's obstacle (8 cm deep along the approach, 12 cm tall) seen 1.6 cm short of where
it stands and turned 0.05 rad: the hand goes to the sighting, as the executor's does. With the
pads the gripper's depth (2 cm) past the face they close over the face's front edge, the squeeze
turns the box out of the hand; as deep as the hand allows they close on the face.
"""
from dataclasses import replace
from pathlib import Path
import random

import pytest

from tampcli.geometry.grasps import box_grasps
from tampcli.geometry.poses import Pose, quat_from_rpy, quat_multiply, quat_rotate

BLOCKED = Path(__file__).resolve().parents[2] / "examples" / "blocked" / "scene.json"
SHORT = 0.016       # m the obstacle stands beyond where it is seen, along the approach
TURN = 0.05         # rad it is turned from how it is seen


def carried(scene, grasp):
    """The slip events of a pick of the obstacle, seen SHORT off, in `grasp`, carried through a
    turn of the arm and back, at the scene's gripper force; None when the arm cannot take it."""
    from tampcli.geometry.approach import plan_approach
    from tampcli.geometry.execution import MOVE, PICK, Segment
    from tampcli.geometry.ik import InverseKinematics
    from tampcli.geometry.trajectory import timed
    from tampcli.geometry.world import World
    from tampcli.replay.simulation import SLIPPED, simulate

    true = scene.body("obstacle").pose
    along = quat_rotate(grasp.tool_pose(true).orientation, (0.0, 0.0, 1.0))
    seen = Pose(tuple(c - SHORT * a for c, a in zip(true.position, along)),
                quat_multiply(quat_from_rpy(0.0, 0.0, TURN), true.orientation))
    with World(scene) as world:
        approach = plan_approach(world, InverseKinematics(world), "obstacle", seen, grasp, random.Random(0))
        if approach is None:
            return None
        down, up = approach.executed(holding=False)
        lifted = approach.approach_conf
        turned = (lifted[0] + 1.2, *lifted[1:])
        motions = [(PICK, down, None, None), (PICK, up, "obstacle", ("obstacle", seen)),
                   (MOVE, timed(world, [lifted, turned], approach.attachment), "obstacle", None),
                   (MOVE, timed(world, [turned, lifted], approach.attachment), "obstacle", None)]
    segments, clock = [], 0.0
    for kind, trajectory, holding, grasped in motions:
        segments.append(Segment(1, "(pick obstacle)", kind, trajectory, clock, holding, grasped=grasped,
                                touching=approach.touching if kind == PICK else None))
        clock += trajectory.duration
    return [e for e in simulate(scene, segments, settle=0.3).events if e.kind == SLIPPED]


def test_a_deep_side_grasp_holds_a_tall_box_seen_short_where_a_shallow_one_slips():
    pytest.importorskip("pybullet", reason="physics needs pybullet (the robot extra)")
    from tampcli.geometry.scene_file import load_scene

    scene = load_scene(BLOCKED)
    gripper = scene.robot.gripper
    shallow = replace(gripper, palm=0.0)        # the gripper's depth past the face, as before
    box = scene.body("obstacle").shape

    def from_the_robot(g):      # the side grasps through the face towards the robot (the other is 8 mm from the target)
        return g.kind == "side" and g.tool_in_object.position[0] < 0

    deep = [g for g in box_grasps("obstacle", box, gripper) if from_the_robot(g)]
    old = [g for g in box_grasps("obstacle", box, shallow) if from_the_robot(g)]
    # the deep grasp goes past the gripper's depth, its hand 5 mm short of the face
    assert all(g.tool_in_object.position[0] == pytest.approx(-0.04 + gripper.palm - 0.005) for g in deep)
    assert all(g.tool_in_object.position[0] == pytest.approx(-0.04 + gripper.depth) for g in old)
    # the same grasp (heading and flip) each way, the first the arm takes both ways
    for new, before in zip(deep, old):
        held, slipped = carried(scene, new), carried(scene, before)
        if held is not None and slipped is not None:
            break
    assert held == []
    assert slipped and "obstacle slipped in the hand" in slipped[0].detail
