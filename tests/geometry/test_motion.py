"""OMPL motions: planned around a wall, checked at every interpolated sample, blocked ones fail."""
import json
from itertools import pairwise

import pytest
from scenes import CAGED, LEFT, RIGHT

from tampcli.geometry import paths
from tampcli.lang.errors import UsageError

ompl = pytest.importorskip("ompl", reason="motion planning needs OMPL's bindings (the robot extra)")
from tampcli.geometry.motion import OPTIMISERS, MotionPlanner, MotionSettings, motion_planners

ABOVE_WALL = (0.0, -0.194, 0.0, -2.045, 0.0, 1.851, 0.785)    # fingertips 4 cm above the wall's top


def test_the_query_needs_planning(wall_world):
    free = wall_world.checker.compile()
    with wall_world.saved():
        assert free(LEFT) and free(RIGHT)
        assert not paths.segment_free(free, LEFT, RIGHT)


@pytest.mark.parametrize("planner", ["rrtconnect", "prm", "bitstar"])
def test_planned_path_is_free_at_every_sample(wall_world, planner):
    mp = MotionPlanner(wall_world, MotionSettings(planner=planner, time_limit=5.0))
    path = mp.plan(LEFT, RIGHT)
    assert path is not None, mp.queries
    assert path[0] == LEFT and path[-1] == RIGHT
    assert mp.queries[-1].planner == planner and mp.queries[-1].solved
    free = wall_world.checker.compile()
    with wall_world.saved():
        samples = list(paths.interpolate(path, paths.DEFAULT_RESOLUTION))
        assert all(free(q) for q in samples)
        assert all(paths.distance(a, b) <= paths.DEFAULT_RESOLUTION + 1e-12 for a, b in pairwise(samples))
    assert all(wall_world.within_limits(q) for q in path)
    assert wall_world.conf() == pytest.approx(wall_world.start_conf)


def test_a_free_straight_line_skips_the_planner(world):
    mp = MotionPlanner(world)
    goal = tuple(v + 0.1 for v in world.start_conf[:3]) + world.start_conf[3:]
    assert mp.plan(world.start_conf, goal) == (world.start_conf, goal)
    assert mp.queries[-1].planner == "direct"


def test_the_held_object_is_carried_through_the_check(wall_world):
    """A box hanging under the hand: what clears the wall empty-handed does not with the box."""
    from tampcli.geometry.poses import Pose
    hanging = Pose((0, 0, 0.06), (1, 0, 0, 0))      # the box 6 cm under the tool point
    attachment = wall_world.attachment_for("box", hanging)
    assert wall_world.checker.conf_free(ABOVE_WALL)
    mp = MotionPlanner(wall_world, MotionSettings(time_limit=5.0))
    with wall_world.placed(attachment=attachment, park_others=True):     # the cup out of the way
        assert not wall_world.checker.conf_free(ABOVE_WALL)
        assert {"box", "wall"} == {n for c in wall_world.checker.contacts(ABOVE_WALL) for n in (c.a, c.b)}
        path = mp.plan(LEFT, RIGHT)
        assert path is not None
        free = wall_world.checker.compile()
        assert all(free(q) for q in paths.interpolate(path))
    assert wall_world.attachment is None


def test_blocked_motion_fails(make_world):
    scene = json.loads(json.dumps(CAGED))
    scene["robot"]["start"] = {"panda_joint1": 0.0, "panda_joint2": 1.5, "panda_joint4": -0.3}
    w = make_world(json.dumps(scene))
    mp = MotionPlanner(w, MotionSettings(time_limit=0.2))
    assert mp.plan((0.0,), (2.9,)) is None
    assert not mp.queries[-1].solved and mp.queries[-1].planner == "rrtconnect"
    assert mp.plan((0.0,), (-1.0,)) == ((0.0,), (-1.0,))          # the free side still works
    assert mp.plan((0.0,), (1.6,)) is None and mp.queries[-1].status == "invalid goal"


def test_every_exposed_planner_solves_a_query(make_world):
    """One free 1-joint query needing a detour, for each planner the bindings expose (the
    optimisers are local: from the straight segment they need not find the detour)."""
    scene = json.loads(json.dumps(CAGED))
    scene["robot"]["joints"] = ["panda_joint1", "panda_joint2"]
    scene["robot"]["start"] = {"panda_joint1": 0.0, "panda_joint2": 1.5, "panda_joint4": -0.3}
    w = make_world(json.dumps(scene))
    names = motion_planners()
    assert {"rrtconnect", "rrt", "rrtstar", "prm", "prmstar", "bitstar"} <= set(names)
    for name in (n for n in names if n not in OPTIMISERS):
        # each stops at its first solution; the limit only bounds a loaded machine (FMT*'s batch of
        # samples took over 2 s of wall time at load 15)
        mp = MotionPlanner(w, MotionSettings(planner=name, time_limit=20.0))
        path = mp.plan((0.0, 1.5), (2.5, 1.5))       # joint 2 must raise the arm to pass between the walls
        assert path is not None, (name, mp.queries)
        assert mp.queries[-1].planner == name


def test_unknown_planner_is_a_usage_error(world):
    with pytest.raises(UsageError, match="did you mean 'rrtconnect'"):
        MotionPlanner(world, MotionSettings(planner="rrtconect"))


def test_corner_cuts_shorten_the_sampled_path_and_keep_it_free(wall_world):
    """Around the wall, the waypoint shortcut alone leaves the planner's zigzag corners; the
    random shortcuts inside its segments make the paths shorter, still free at every sample."""
    free = wall_world.checker.compile()
    lengths = {}
    for cuts in (0, 40):
        mp = MotionPlanner(wall_world, MotionSettings(corner_cuts=cuts, time_limit=5.0), seed=1)
        found = [mp.plan(LEFT, RIGHT) for _ in range(4)]
        assert all(p is not None and p[0] == LEFT and p[-1] == RIGHT for p in found)
        with wall_world.saved():
            assert all(paths.first_collision(free, p) is None for p in found)
        lengths[cuts] = sum(paths.path_length(p) for p in found)
    assert lengths[40] < 0.8 * lengths[0], lengths


@pytest.mark.parametrize("seed", [0, 5])
def test_a_seed_gives_the_same_path_in_a_process_that_planned_before(wall_world, seed):
    """OMPL's seed is the process's and reaches only the samplers made after it: a planner set up
    after others had drawn must still draw what a fresh `tamp plan --seed` draws (a test worker, a
    sweep's worker). Seed 0 too: OMPL ignores a seed of 0 and seeds itself from the clock."""
    settings = MotionSettings(simplify=False, time_limit=5.0)
    first = MotionPlanner(wall_world, settings, seed=seed).plan(LEFT, RIGHT)
    other = MotionPlanner(wall_world, settings, seed=seed + 1)
    drawn = [other.plan(LEFT, RIGHT) for _ in range(2)]
    again = MotionPlanner(wall_world, settings, seed=seed).plan(LEFT, RIGHT)
    assert first is not None and len(first) > 2          # sampled, not the straight segment
    assert again == first
    assert drawn[0] != first                              # a seed of its own draws another path


def test_a_corner_cut_leaves_a_path_free_as_it_is_walked_at_the_resolution():
    """The parts of the two segments a cut leaves from and joins are sampled at other points than
    the segments were: a speck the old samples stepped over must not be hit by the new ones."""
    import random

    from tampcli.geometry import paths
    from tampcli.geometry.motion import cut_corners

    def free(q):      # a speck on the first segment, between the samples it was checked at
        return not (abs(q[1]) < 0.02 and abs(q[0] - 0.625) < 0.07)

    path = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    res = 0.3
    assert paths.first_collision(free, path, res) is None
    for seed in range(200):
        cut = cut_corners(free, list(path), res, random.Random(seed), 1)
        assert paths.first_collision(free, cut, res) is None, (seed, cut)
