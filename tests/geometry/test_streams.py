"""The geometric streams, called through tampcli.streams' protocol as the planner calls them."""
import json
import math
import os
import random
import subprocess
import sys
from itertools import islice, pairwise
from pathlib import Path

import pytest
from scenes import panda_table

from tampcli.geometry.approach import Approach
from tampcli.geometry.checks import Walked, first_collision, timed_samples, trajectory_pose_free
from tampcli.geometry.placements import is_on
from tampcli.geometry.poses import Pose
from tampcli.geometry.scene_file import parse_scene
from tampcli.geometry.trajectory import Trajectory, check_limits
from tampcli.streams.protocol import Code, Sampler, StreamCodeError, truth

pytest.importorskip("pybullet", reason="robot streams need pybullet (the robot extra)")
pytest.importorskip("ompl", reason="motion streams need OMPL's bindings (the robot extra)")
from tampcli.geometry.streams import GeometricStreams


@pytest.fixture(scope="module")
def geo():
    g = GeometricStreams(parse_scene(panda_table(), "scene.json"))
    yield g
    g.close()


def draw(geo, name, *inputs, fluents=None, n_outputs=1, rng=None):
    """One output of a stream, through the protocol's Sampler (what the algorithms use)."""
    code = Code.of(name, geo.streams()[name], name)
    sampler = Sampler(code, inputs, n_outputs, fluents=fluents, rng=rng or random.Random(0))
    for _ in range(10):
        out = sampler.draw()
        if out:
            return out[0] if n_outputs > 1 else out[0][0]
        if sampler.exhausted:
            return None
    return None


def limits(world):
    return [j.max_velocity for j in world.joints], [j.max_acceleration for j in world.joints]


def at_start(geo):
    v = geo.values()
    return [("AtPose", o, v[f"p0-{o}"]) for o in ("box", "cup")]


def test_values_and_signatures(geo):
    v = geo.values()
    assert v["q0"] == geo.world.start_conf and v["p0-cup"] == geo.scene.body("cup").pose
    assert Code.of("m", geo.plan_free_motion, "m").wants_fluents
    assert Code.of("p", geo.sample_pose, "p").wants_rng


def test_pick_and_place_streams(geo):
    w = geo.world
    before = w.snapshot()
    v = geo.values()
    rng = random.Random(3)
    pose0 = v["p0-box"]
    grasp = approach = None
    for grasp in geo.sample_grasp("box", rng=rng):
        found = draw(geo, "inverse-kinematics", "box", pose0, grasp, n_outputs=2, rng=rng)
        if found:
            q_pick, approach = found
            break
    assert isinstance(approach, Approach) and q_pick == approach.approach_conf
    dpos, _ = w.tool_pose(approach.grasp_conf).distance(grasp.tool_pose(pose0))
    assert dpos < 1e-3
    into, out = approach.executed(holding=False)
    assert into.attachment is None and out.attachment is not None and out.attachment.body == "box"

    free = draw(geo, "plan-free-motion", v["q0"], q_pick, fluents=at_start(geo))
    assert isinstance(free, Trajectory) and free.start == v["q0"] and free.end == pytest.approx(q_pick)
    assert check_limits(free, *limits(w)) is None

    pose1 = draw(geo, "sample-pose", "box", "counter", rng=rng)
    assert is_on(geo.scene.body("box"), pose1, geo.scene.place("counter"))
    place = draw(geo, "inverse-kinematics", "box", pose1, grasp, n_outputs=2, rng=rng)
    assert place is not None
    q_place, approach2 = place
    carry = draw(geo, "plan-holding-motion", q_pick, q_place, "box", grasp,
                 fluents=[("AtPose", "cup", v["p0-cup"])])
    assert carry is not None and carry.attachment == out.attachment
    assert check_limits(carry, *limits(w)) is None

    # Every motion of the plan is collision-free in the world as the plan leaves it.
    with w.placed(poses={"box": pose0}):
        for t in (free, into):
            assert first_collision(w, t) is None
    for t in (out, carry, approach2.executed(holding=True)[0]):
        assert first_collision(w, t) is None
    with w.placed(poses={"box": pose1}):
        assert first_collision(w, approach2.executed(holding=True)[1]) is None
    assert w.snapshot() == before


def test_cfree_tests(geo):
    v = geo.values()
    box, cup = v["p0-box"], v["p0-cup"]
    tests = geo.streams()
    code = Code.of("t", tests["test-cfree-pose-pose"], "t")
    assert truth(code, ("box", box, "cup", cup))
    assert not truth(code, ("box", box, "cup", Pose.translation(*box.position)))
    grasp = next(geo.sample_grasp("box", rng=random.Random(0)))
    above = Pose.translation(box.position[0], box.position[1], box.position[2] + 0.06)
    assert geo.test_cfree_approach_pose("box", box, grasp, "cup", cup)
    if grasp.kind == "top":
        assert not geo.test_cfree_approach_pose("box", box, grasp, "cup", above)


def test_traj_pose_finds_an_object_in_the_way(geo):
    w = geo.world
    v = geo.values()
    q1 = (0.6, 0.3, 0.0, -2.0, 0.0, 2.3, 0.8)
    motion = draw(geo, "plan-free-motion", v["q0"], q1, fluents=at_start(geo))
    assert motion is not None
    assert geo.test_cfree_traj_pose(motion, "cup", v["p0-cup"])
    mid = motion.at(motion.duration / 2)
    in_the_way = w.tool_pose(mid)
    assert not geo.test_cfree_traj_pose(motion, "cup", in_the_way)
    assert not trajectory_pose_free(w, motion, "cup", in_the_way)
    # The samples walked are dense: consecutive ones at most the resolution apart.
    samples = [q for _, q in timed_samples(motion)]
    assert max(sum((a - b) ** 2 for a, b in zip(x, y)) ** 0.5 for x, y in pairwise(samples)) <= 0.02 + 1e-9


def test_a_walk_counts_what_it_handed_out_and_no_more():
    motion = Trajectory(("a", "b"), ((0.0, 0.0), (0.1, 0.0), (0.1, 0.0), (0.1, 0.05)), (0.0, 1.0, 1.0, 2.0))
    walked = Walked()
    every = list(timed_samples(motion, 0.02, walked))
    assert walked == Walked(samples=4, interpolated=len(every) - 4) and len(every) == 4 + 4 + 2
    walked = Walked()
    taken = list(islice(timed_samples(motion, 0.02, walked), 8))     # stopped inside the third gap
    assert walked == Walked(samples=3, interpolated=5) and taken == every[:8]


def test_supported_and_reachable(geo):
    v = geo.values()
    assert geo.test_supported("box", v["p0-box"], "table")
    assert not geo.test_supported("box", v["p0-box"], "counter")
    grasp = next(geo.sample_grasp("cup", rng=random.Random(0)))
    assert geo.test_reachable("cup", v["p0-cup"], grasp)
    far = Pose.translation(3.0, 0.0, 0.75)
    assert not geo.test_reachable("cup", far, grasp)
    assert geo.distance((0, 0), (3, 4)) == 5


def test_the_region_test_is_decided_for_real_poses_only(geo):
    # eager: decided when a pose is made (the start poses too); not optimistic: never assumed for
    # a pose not sampled yet, which lies in the place its own sampler certifies
    code = Code.of("test-supported", geo.streams()["test-supported"], "test-supported")
    assert code.eager and not code.optimistic_test
    assert Code.of("test-cfree-pose-pose", geo.streams()["test-cfree-pose-pose"], "t").optimistic_test
    v = geo.values()
    pose = next(geo.sample_pose("box", "corner", rng=random.Random(0)))
    assert truth(code, ("box", pose, "corner"), None, None) and truth(code, ("box", pose, "table"), None, None)
    assert not truth(code, ("box", v["p0-box"], "corner"), None, None)


def test_reachable_lets_the_iiwa_suction_tool_touch_what_it_grasps(tmp_path):
    # the kitchen with the iiwa and its default suction tool, whose flange reaches past the face
    kitchen = (Path(__file__).resolve().parents[2] / "examples" / "kitchen" / "scene.json").read_text()
    assert '"franka_panda/panda.urdf"' in kitchen
    (tmp_path / "scene.json").write_text(kitchen.replace('"franka_panda/panda.urdf"', '"kuka_iiwa/model.urdf"'))
    geo = GeometricStreams.from_file(tmp_path / "scene.json")
    try:
        pose = geo.values()["p0-plate"]
        found = ((g, a) for g in geo.sample_grasp("plate", rng=random.Random(0))
                 for a in islice(geo.inverse_kinematics("plate", pose, g, rng=random.Random(0)), 3) if a)
        grasp, (_, approach) = next(found)
        w = geo.world
        with w.placed(poses={"plate": pose}, park_others=True):
            # at the grasp the IK stream found, the tool overlaps the plate beyond the tolerance
            assert [c.b for c in w.checker.contacts(approach.grasp_conf)] == ["plate"]
        assert geo.test_reachable("plate", pose, grasp, rng=random.Random(0))
        # the exemption is the grasped object's only: the same grasp sunk 5 cm into the counter is not
        sunk = Pose.translation(0.0, 0.0, -0.05) * pose
        assert not geo.test_reachable("plate", sunk, grasp, rng=random.Random(0))
    finally:
        geo.close()


@pytest.mark.parametrize("spelling", ["AtPose", "at-pose", "at_pose"])
def test_motion_streams_read_the_obstacles_whatever_the_at_pose_spelling(geo, spelling):
    # The kitchen's domain writes at-pose; an obstacle the stream did not see once let a motion
    # pass through the cup.
    pose = geo.values()["p0-cup"]
    assert geo._poses([(spelling, "cup", pose), ("on", "cup", "table")]) == {"cup": pose}
    assert geo._poses([(spelling, "cup", pose)], held="cup") == {}


# One sample-pose drawn with the streams' own generator and one planned motion around the wall,
# after configure(seed=...). In a fresh process each: OMPL takes its seed only before its first
# sampler exists, so a second seed in one process would not reach it.
SEEDED_DRAWS = """
import json, sys
from scenes import LEFT, RIGHT, panda_table
from tampcli.geometry.scene_file import parse_scene
from tampcli.geometry.streams import GeometricStreams

geo = GeometricStreams(parse_scene(panda_table(wall=True), "scene.json"))
geo.configure(seed=int(sys.argv[1]))
pose = next(p for p in geo.sample_pose("box", "counter") if p is not None)
motion = next(t for t in geo.plan_free_motion(LEFT, RIGHT) if t is not None)
print(json.dumps({"pose": [pose.position, pose.orientation], "motion": motion.positions,
                  "planners": [q.planner for q in geo.planner.queries]}))
"""


def seeded_draws(*seeds: int) -> list[dict]:
    """SEEDED_DRAWS's answer for each seed, each from a process of its own (run side by side)."""
    import tampcli

    here = Path(__file__).resolve().parent
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(Path(tampcli.__file__).resolve().parents[1]),
                                                       os.environ.get("PYTHONPATH", "")]))
    runs = [subprocess.Popen([sys.executable, "-c", SEEDED_DRAWS, str(seed)], cwd=here, env=env, text=True,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE) for seed in seeds]
    out = []
    for run in runs:
        stdout, stderr = run.communicate(timeout=120)
        assert run.returncode == 0, stderr
        out.append(json.loads(stdout))
    return out


def test_the_seed_given_to_configure_decides_the_samples_and_the_motions():
    first, again, other = seeded_draws(3, 3, 4)
    assert first["planners"] == ["rrtconnect"]          # the motion went through OMPL
    assert first == again
    assert first["pose"] != other["pose"]
    assert first["motion"] != other["motion"]


def test_the_plan_command_hands_its_seed_to_the_geometry():
    from tampcli import streams
    from tampcli.commands.stream_plan import configure_geometry

    kitchen = Path(__file__).resolve().parents[2] / "examples" / "kitchen"
    task = streams.load_task(kitchen / "domain.pddl", kitchen / "problem.pddl")
    configure_geometry(task, {}, 7)
    assert task.code.module.GEOMETRY.settings.seed == 7


# --------------------------------------------------------------------------- planning as validate checks

def test_a_graze_between_the_paths_checked_configurations_is_not_returned():
    """A 1 cm speck where the fingertip passes halfway along a straight motion, at a coarse
    resolution (0.2 rad) that puts the path's checked configurations on either side of it: the
    path check passes, the timed motion's samples (what `tamp validate` walks) hit it. The
    stream returns only motions that validate's check accepts."""
    from scenes import LEFT, RIGHT

    from tampcli.geometry import paths
    from tampcli.geometry.motion import MotionSettings
    from tampcli.geometry.streams import StreamSettings
    from tampcli.geometry.world import World

    scene = json.loads(panda_table())
    with World(parse_scene(json.dumps(scene), "scene.json")) as w:
        finger = {n: i for i, n in w.link_names.items()}["panda_leftfinger"]
        middle = tuple((a + b) / 2 for a, b in zip(LEFT, RIGHT))
        speck = w.link_pose(finger, middle) * Pose.translation(0, 0, 0.05)
    scene["fixed"].append({"name": "speck", "box": [0.01, 0.01, 0.01], "pose": list(speck.position)})
    # 10 s a query: the planner must find its way around on a loaded machine too (wall time); four
    # attempts, as OMPL's seed is set once a process and the tests before this one move it: some
    # of its paths graze the speck at 0.2 and 0.1 rad too
    settings = StreamSettings(motion=MotionSettings(resolution=0.2, time_limit=10.0), motion_attempts=4)
    geo = GeometricStreams(parse_scene(json.dumps(scene), "scene.json"), settings)
    try:
        w = geo.world
        with w.saved():
            assert paths.segment_free(w.checker.compile(), LEFT, RIGHT, 0.2)     # the gap is there
        motions = [t for t in geo.plan_free_motion(LEFT, RIGHT) if t is not None]
        assert motions, "the planner goes around the speck"
        assert all(first_collision(w, t, 0.2) is None for t in motions)
    finally:
        geo.close()


def test_traj_pose_rejects_a_graze_under_the_tolerance(geo):
    """A finger a fraction of a millimetre into a standing cup: within the 1 mm tolerance for
    resting contacts, but the arm may push no standing object, so validate rejects the motion
    with the cup there; cfree-traj-pose must say the same."""
    w = geo.world
    v = geo.values()
    motion = draw(geo, "plan-free-motion", v["q0"], (0.6, 0.3, 0.0, -2.0, 0.0, 2.3, 0.8), fluents=at_start(geo))
    assert motion is not None
    tool = w.tool_pose(motion.end)

    def cup_at(offset: float) -> Pose:
        return Pose.translation(tool.position[0], tool.position[1] + offset, tool.position[2] - 0.02)

    def deepest(offset: float) -> float:        # the arm's deepest overlap with the cup along the motion
        with w.placed(poses={"cup": cup_at(offset)}):
            return max((c.depth for _, q in timed_samples(motion) for c in w.checker.contacts(q)
                        if "cup" in (c.a, c.b)), default=0.0)

    inside, outside = 0.0, 0.15                 # the cup in the hand, the cup well clear of it
    for _ in range(40):
        offset = (inside + outside) / 2
        depth = deepest(offset)
        if 0.1e-3 < depth < 0.9e-3:
            break
        inside, outside = (offset, outside) if depth > 0.9e-3 else (inside, offset)
    assert 0.1e-3 < depth < w.checker.tolerance, depth
    assert not trajectory_pose_free(w, motion, "cup", cup_at(offset))
    with w.placed(poses={"cup": cup_at(offset)}):
        assert first_collision(w, motion) is not None


def test_traj_pose_agrees_with_the_whole_walk(geo):
    """The cfree test walks only the configurations whose bounding boxes come near the object
    (checks.Sweep): it says what the whole walk against the object says, wherever the object is."""
    w = geo.world
    v = geo.values()
    motion = draw(geo, "plan-free-motion", v["q0"], (0.6, 0.3, 0.0, -2.0, 0.0, 2.3, 0.8), fluents=at_start(geo))
    rng = random.Random(3)
    verdicts = set()
    for k in range(40):
        tool = w.tool_pose(motion.at(motion.duration * k / 39))
        pose = Pose.translation(*(c + rng.uniform(-0.12, 0.12) for c in tool.position))
        with w.placed(poses={"cup": pose}):
            whole = first_collision(w, motion, against="cup") is None
        assert trajectory_pose_free(w, motion, "cup", pose) == whole, (k, pose)
        verdicts.add(whole)
    assert verdicts == {True, False}          # both answers were asked for


def test_cfree_approach_pose_agrees_with_the_walk_along_the_line(geo):
    """The bounding-box shortcut of test-cfree-approach-pose says what the walk along the
    approach line says (box lifted straight up in a top grasp, the cup near and far)."""
    w = geo.world
    box = geo.values()["p0-box"]
    grasp = next(g for g in geo.sample_grasp("box", rng=random.Random(0)) if g.kind == "top")
    end = grasp.approach_pose(box) * grasp.tool_in_object.inverse()
    verdicts = set()
    for k in range(24):
        u = k / 23
        x, y, z = (a + (b - a) * u for a, b in zip(box.position, end.position))
        for dy in (0.03, 0.05, 0.08, 0.3):
            cup = Pose.translation(x, y + dy, z)
            with w.placed(poses={"cup": cup}):
                walked = True
                for i in range(21):
                    xyz = tuple(a + (b - a) * i / 20 for a, b in zip(box.position, end.position))
                    w.set_pose("box", Pose(xyz, box.orientation))
                    walked &= w.checker.overlap("box", "cup") <= w.checker.tolerance
            assert geo.test_cfree_approach_pose("box", box, grasp, "cup", cup) == walked, (k, dy)
            verdicts.add(walked)
    assert verdicts == {True, False}


def test_sample_pose_on_follows_the_support_where_the_state_has_it():
    scene = json.loads(panda_table())
    scene["movable"].append({"name": "cube", "box": [0.04, 0.04, 0.04], "pose": [0.3, -0.3, 0.72]})
    scene["surfaces"].append({"name": "box-top", "body": "box"})
    g = GeometricStreams(parse_scene(json.dumps(scene), "scene.json"))
    try:
        moved = Pose.translation(0.35, 0.1, 0.75)            # where the plan has put the box by then
        pose = draw(g, "sample-pose-on", "cube", "box-top", "box", moved)
        assert pose.position == pytest.approx((0.35, 0.1, 0.82), abs=0.005)
        # a block's top is no place for sample-pose (the scene's pose of the box is its start),
        # nor for sample-pose-on with another object than the one it lies on
        for name, inputs in (("sample-pose", ("cube", "box-top")),
                             ("sample-pose-on", ("cube", "box-top", "cup", moved))):
            with pytest.raises(StreamCodeError, match="box-top"):
                draw(g, name, *inputs)
        with pytest.raises(ValueError, match="sample-pose-on"):
            g.test_supported("cube", pose, "box-top")
    finally:
        g.close()


def test_the_first_grasps_are_those_the_arm_takes_with_its_hand_turned_least(geo):
    """A top grasp of the box and its twin half a turn about the hand's axis hold it alike; the
    streams give first the one the hand reaches turned least from its start posture."""
    turn = geo._hand_turn(geo.scene.body("box"))
    for seed in range(4):
        grasps = list(geo.sample_grasp("box", random.Random(seed)))
        assert [turn(g) for g in grasps] == sorted(turn(g) for g in grasps)
        assert turn(grasps[0]) < 0.8


def test_an_objects_next_answer_is_seeded_from_its_answer_in_the_same_grasp():
    """IK for the box moved 4 cm, in the grasp it was answered for: seeded from that answer, in
    whichever posture of the arm it was (here one far from the start's), not from the start."""
    from tampcli.geometry import paths

    g = GeometricStreams(parse_scene(panda_table(), "scene.json"))
    try:
        box = g.scene.body("box").pose
        grasp = next(g.sample_grasp("box", random.Random(0)))
        target = grasp.tool_pose(box)
        first = next(a for a in g.inverse_kinematics("box", box, grasp, random.Random(0)) if a)[1].grasp_conf
        with g.world.placed(poses={"box": box}, park_others=True):
            other = next(q for q in g._ik.solutions(target, random.Random(2), include_start=False, limit=60,
                                                    touching="box") if paths.distance(q, first) > 1.5)
        g._answered["box"] = [(grasp, target, other)]      # as if that posture had been answered
        moved = Pose.translation(0.0, 0.04, 0.0) * box
        answer = next(a for a in g.inverse_kinematics("box", moved, grasp, random.Random(0)) if a)[1].grasp_conf
        assert paths.distance(answer, other) < 0.5 < paths.distance(answer, first)
    finally:
        g.close()


def test_sampled_poses_turn_with_the_arm(geo):
    from tampcli.geometry.placements import bearing
    from tampcli.geometry.poses import quat_yaw

    base, start = geo.scene.robot.base.position, geo.scene.body("cup").pose
    poses = list(islice(geo.sample_pose("cup", "table", random.Random(3)), 10))
    assert len(poses) == 10
    for pose in poses:
        turn = bearing(base, pose.position) - bearing(base, start.position)
        assert math.remainder(quat_yaw(pose.orientation) - quat_yaw(start.orientation) - turn, 2 * math.pi) \
            == pytest.approx(0.0, abs=1e-9)
