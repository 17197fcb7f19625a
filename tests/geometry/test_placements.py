"""Placements: upright, on the surface or in the region, clear of the fixed bodies."""
import math
import random
from itertools import islice

import pytest

from tampcli.geometry.placements import footprint, is_on, sample_placements, spread_out
from tampcli.geometry.poses import Pose


@pytest.mark.parametrize("obj, place", [("box", "table"), ("cup", "counter"), ("box", "corner")])
def test_placements_are_stable_and_free(world, obj, place):
    rng = random.Random(1)
    surface, body = world.scene.place(place), world.scene.body(obj)
    poses = [p for p, _ in zip(sample_placements(world, obj, surface, rng), range(10))]
    assert len(poses) == 10
    for pose in poses:
        assert is_on(body, pose, surface)
        assert world.checker.pose_free(obj, pose, [b.name for b in world.scene.fixed])
        assert pose.position[2] == pytest.approx(surface.pose.position[2] + 0.05)
        if surface.within:
            assert is_on(body, pose, world.scene.place(surface.within))
    assert world.pose(obj) == world.scene.body(obj).pose


def test_placements_avoid_obstacles(wall_world):
    rng = random.Random(2)
    table = wall_world.scene.place("table")
    poses = list(islice(sample_placements(wall_world, "box", table, rng), 30))
    assert len(poses) == 30                 # the wall leaves room on the table
    for pose in poses:
        assert wall_world.checker.pose_free("box", pose, ["wall"])
        assert wall_world.checker.pose_free("box", pose, ["table"])


def test_is_on_rejects_poses_off_the_surface(world):
    body, table = world.scene.body("box"), world.scene.place("table")
    assert is_on(body, world.pose("box"), table)
    assert not is_on(body, Pose.translation(0.5, 0.2, 0.9), table)                 # floating
    assert not is_on(body, Pose.translation(0.9, 0.0, 0.75), table)                # over the edge
    assert not is_on(body, Pose.from_rpy((0.5, 0.2, 0.75), (1.0, 0.0, 0.0)), table)  # tipped over


def test_footprint_turns_with_the_box(world):
    box = world.scene.body("box")
    assert footprint(box, 0.0) == pytest.approx((0.025, 0.025))
    assert footprint(box, 0.785398)[0] == pytest.approx(0.025 * 2 ** 0.5)


def test_too_small_a_surface_gives_nothing(world):
    from dataclasses import replace
    tiny = replace(world.scene.place("table"), size=(0.03, 0.03))
    assert list(sample_placements(world, "box", tiny, random.Random(0), max_failures=5)) == []


def test_placements_keep_off_the_robot_base(world):
    base = world.scene.robot.base
    on_the_mount = Pose.translation(base.position[0], base.position[1], 0.75)
    assert not world.checker.pose_free("box", on_the_mount, ["robot"])
    rng = random.Random(4)
    table = world.scene.place("table")
    poses = list(islice(sample_placements(world, "box", table, rng), 40))
    assert len(poses) == 40
    for pose in poses:
        assert world.checker.pose_free("box", pose, ["robot"])


def _stacking_scene():
    """panda_table's scene with a surface on the box and a cube to put there."""
    import json

    from scenes import panda_table

    scene = json.loads(panda_table())
    scene["movable"].append({"name": "cube", "box": [0.04, 0.04, 0.04], "pose": [0.3, -0.3, 0.72]})
    scene["movable"].append({"name": "slab", "box": [0.05, 0.05, 0.02], "pose": [0.3, 0.3, 0.71]})
    scene["surfaces"].append({"name": "box-top", "body": "box"})
    return json.dumps(scene)


@pytest.fixture(scope="module")
def stacking_world():
    from tampcli.geometry.scene_file import parse_scene
    from tampcli.geometry.world import World

    w = World(parse_scene(_stacking_scene(), "scene.json"))
    yield w
    w.close()


def test_a_surface_on_a_movable_object_moves_with_it(stacking_world):
    import math

    from tampcli.geometry.placements import surface_at, surfaces_at

    scene = stacking_world.scene
    top, cube = scene.place("box-top"), scene.body("cube")
    moved = Pose.from_rpy((0.4, -0.1, 0.75), (0.0, 0.0, 0.5))      # the box set down elsewhere, turned
    there = surface_at(scene, top, moved)
    assert there.pose.position == pytest.approx((0.4, -0.1, 0.8))
    assert surface_at(scene, top, scene.body("box").pose).pose.position == pytest.approx(top.pose.position)
    poses = [p for p, _ in zip(sample_placements(stacking_world, "cube", there, random.Random(3), square=True),
                               range(8))]
    assert len(poses) == 8
    for pose in poses:
        assert is_on(cube, pose, there) and not is_on(cube, pose, top)
        assert pose.position[2] == pytest.approx(0.82)
        turn = (there.pose.inverse() * pose).distance(Pose())[1]     # square to the box: a quarter turn
        assert min(abs(turn - k * math.pi / 2) for k in range(3)) < 1e-6
    # where the box is decides where its surface is; in the hand (not in the poses) it is nowhere
    assert [s.name for s in surfaces_at(scene, {"cup": scene.body("cup").pose})] == ["table", "counter", "corner"]
    found = {s.name: s for s in surfaces_at(scene, {"box": moved})}
    assert found["box-top"].pose.position == pytest.approx(there.pose.position)


def test_a_block_as_wide_as_the_top_stands_centred_on_it(stacking_world):
    top = stacking_world.scene.place("box-top")
    poses = [p for p, _ in zip(sample_placements(stacking_world, "slab", top, random.Random(0), square=True,
                                                 max_failures=5), range(4))]
    assert len(poses) == 4
    assert all(p.position[:2] == pytest.approx(top.pose.position[:2]) for p in poses)
    # at a random yaw a 5 cm square almost never fits on a 5 cm square
    assert list(sample_placements(stacking_world, "slab", top, random.Random(0), max_failures=5)) == []


def test_given_the_base_a_box_turns_with_the_arm_within_a_quarter_turn_and_a_cylinder_exactly(world):
    """The yaw a placement adds to the start pose's, past the turn of the bearing from the base:
    within a quarter turn either way for a box (a half turn stands alike), none for a cylinder."""
    from tampcli.geometry.placements import bearing
    from tampcli.geometry.poses import quat_yaw

    base = world.scene.robot.base.position
    table = world.scene.place("table")

    def turns(obj, **kw):
        start = world.scene.body(obj).pose
        out = []
        for pose, _ in zip(sample_placements(world, obj, table, random.Random(6), **kw), range(40)):
            extra = quat_yaw(pose.orientation) - quat_yaw(start.orientation) - (
                bearing(base, pose.position) - bearing(base, start.position))
            out.append(math.remainder(extra, 2 * math.pi))
        return out

    box = turns("box", base=base)
    assert len(box) == 40 and all(abs(t) <= math.pi / 2 + 1e-9 for t in box)
    assert max(box) - min(box) > 2.0           # still spread over the box's footprints
    cup = turns("cup", base=base)
    assert len(cup) == 40 and all(abs(t) < 1e-9 for t in cup)
    # without the base: any yaw, a box's beyond a quarter turn too
    assert any(abs(t) > math.pi / 2 for t in turns("box"))


def test_spread_out_keeps_the_farthest_candidate_and_remembers_it():
    poses = iter([Pose.translation(x, 0.0, 0.0) for x in (0.1, 0.9, 0.5, 0.2, 0.3, 0.6)])
    taken = [("a", (0.0, 0.0, 0.0)), ("b", (1.0, 0.0, 0.0)), ("c", (0.45, 0.0, 0.0))]
    out = spread_out("c", poses, taken, candidates=3)
    # c's own start is not in the way: of 0.1, 0.9, 0.5 the farthest from a and b is 0.5
    assert next(out).position[0] == pytest.approx(0.5)
    assert taken[-1] == ("c", (0.5, 0.0, 0.0))
    # c's earlier placement is not in the way either: of 0.2, 0.3, 0.6 the farthest from a and b
    assert next(out).position[0] == pytest.approx(0.6)
    assert list(out) == []


def test_spread_out_takes_the_first_candidate_with_room_enough():
    xs = (0.1, 0.4, 0.5, 0.2)
    taken = [("a", (0.0, 0.0, 0.0)), ("b", (1.0, 0.0, 0.0))]
    out = spread_out("c", iter([Pose.translation(x, 0.0, 0.0) for x in xs]), taken, 3, enough=0.3)
    # 0.4 has 0.4 m of room, enough: the better 0.5 after it is not drawn, and is the next one;
    # 0.2, short of room, is the best of what is left
    assert [p.position[0] for p in out] == pytest.approx([0.4, 0.5, 0.2])


def test_spread_out_of_one_candidate_is_the_samples_as_they_come():
    xs = (0.1, 0.9, 0.5)
    out = spread_out("c", iter([Pose.translation(x, 0.0, 0.0) for x in xs]), [("a", (0.0, 0.0, 0.0))], 1)
    assert [p.position[0] for p in out] == pytest.approx(list(xs))


def test_sample_pose_spreads_placements_of_several_objects(world):
    """Placements sampled for different objects in one place keep apart: the nearest two of eight
    stand farther apart than independent samples' nearest two."""
    from tampcli.geometry.streams import GeometricStreams, StreamSettings

    def nearest_pair(candidates: int) -> float:
        streams = GeometricStreams(world.scene, StreamSettings(placement_candidates=candidates))
        try:
            poses = [next(streams.sample_pose(obj, "table", random.Random(i))) for i in range(4)
                     for obj in ("box", "cup")]
        finally:
            streams.close()
        return min(math.dist(p.position, q.position) for i, p in enumerate(poses) for q in poses[i + 1:])

    assert nearest_pair(8) > 1.5 * nearest_pair(1)
