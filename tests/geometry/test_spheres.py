"""The sphere model of the arm (optimise/spheres.py): its kinematics are pybullet's, its distances
pybullet's closest points within the fit's tolerance, its gradients the distances' slopes, and a
smoother on it returns only paths the exact checker accepts."""
import json

import pytest

np = pytest.importorskip("numpy", reason="the optimisers need numpy (the robot extra)")
pytest.importorskip("pybullet", reason="robot worlds need pybullet (the robot extra)")

from tampcli.geometry import paths
from tampcli.geometry.optimise import optimiser_class
from tampcli.geometry.optimise.costs import CostModel
from tampcli.geometry.optimise.spheres import UNCOVERED
from tampcli.geometry.poses import Pose

# a box, a cylinder and a rotated box around a Panda, the hand holding a small box
SCENE = {"version": 1, "name": "spheres", "robot": {"urdf": "franka_panda/panda.urdf", "base": [0, 0, 0]},
         "fixed": [{"name": "table", "box": [0.5, 0.8, 0.3], "pose": [0.55, 0.0, 0.15]},
                   {"name": "post", "cylinder": {"radius": 0.05, "height": 0.8}, "pose": [0.0, 0.45, 0.4]},
                   {"name": "wall", "box": [0.05, 0.6, 0.6],
                    "pose": {"xyz": [-0.4, -0.3, 0.5], "rpy": [0.3, 0.0, 0.7]}}],
         "movable": [{"name": "brick", "box": [0.04, 0.04, 0.08], "mass": 0.1, "pose": [0.3, -0.4, 0.34]}]}
OUTSIDE = 0.06          # how far the spheres may stand out of a link (conservative side); UNCOVERED the other way


@pytest.fixture(scope="module")
def sphere_world():
    from tampcli.geometry.scene_file import parse_scene
    from tampcli.geometry.world import World
    w = World(parse_scene(json.dumps(SCENE), "scene.json"))
    yield w
    w.close()


def _model(world, held: bool):
    with world.saved():
        if held:
            world.attach(world.attachment_for("brick", Pose((0, 0, 0.0), (1, 0, 0, 0))))
        model = CostModel(world, world.checker.compile(), world.start_conf, world.start_conf)
        model.use_distance("spheres")
        return model


def _random(world, count, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(np.array(world.lower), np.array(world.upper), (count, len(world.lower)))


def test_the_kinematics_are_pybullets(sphere_world):
    w = sphere_world
    spheres = _model(w, False)._spheres
    q = _random(w, 8)
    _, origins = spheres.frames(q)
    with w.saved():
        for row, conf in enumerate(q):
            w.set_conf(conf)
            for i, link in enumerate(spheres._order):
                assert origins[row, i] == pytest.approx(w.link_pose(link).position, abs=1e-6)


@pytest.mark.parametrize("held", [False, True], ids=["empty-hand", "holding"])
def test_sphere_distances_agree_with_pybullets_closest_points(sphere_world, held):
    w = sphere_world
    with w.saved():
        if held:
            w.attach(w.attachment_for("brick", Pose((0, 0, 0.0), (1, 0, 0, 0))))
        model = CostModel(w, w.checker.compile(), w.start_conf, w.start_conf)
        model.use_distance("spheres")
        spheres = model._spheres
        keys = spheres.pairs()
        q = _random(w, 60, seed=int(held))
        measured = spheres.distances(q)
        compared = set()
        for row, conf in enumerate(q):
            exact = {c.pair: c.distance for c in model.contacts(conf, False, 0.3)}
            for col, key in enumerate(keys):
                if key in exact and 0.0 <= exact[key] < 0.15:
                    assert exact[key] - OUTSIDE <= measured[row, col] <= exact[key] + UNCOVERED, key
                    compared.add(key[1])
                elif key in exact and exact[key] < 0.0:     # overlapping: the depths differ, not the sign
                    assert measured[row, col] < UNCOVERED, key
                elif key not in exact:        # pybullet sees nothing within 0.3 m: nor may the spheres
                    assert measured[row, col] > 0.3 - OUTSIDE, key
        assert compared == {w.body_ids[n] for n in ("table", "post", "wall")} | ({w.body_ids["brick"]} - (
            {w.body_ids["brick"]} if held else set()))
        if held:
            assert any(k[0] == -2 for k in keys)


def test_sphere_gradients_are_the_distances_slopes(sphere_world):
    w = sphere_world
    spheres = _model(w, True)._spheres
    q = _random(w, 20, seed=3)
    d, g = spheres.distances(q, gradients=True, reach=0.2)
    step = 1e-6
    checked = 0
    for j in range(q.shape[1]):
        dq = np.zeros_like(q)
        dq[:, j] = step
        slope = (spheres.distances(q + dq) - spheres.distances(q - dq)) / (2 * step)
        near = np.isfinite(d) & (d < 0.2) & np.isfinite(slope)
        # a pair whose nearest sphere or face changes within the step has no slope to compare
        agree = np.abs(slope[near] - g[..., j][near]) < 1e-4
        assert agree.mean() > 0.97
        checked += near.sum()
    assert checked > 100


def test_a_batch_of_rollouts_is_measured_as_each_configuration_and_the_broad_phase_drops_nothing_within_reach(
        sphere_world):
    """STOMP's (rollouts, waypoints) batch gives each configuration's own distances, and a finite
    reach (the broad phase's bounding boxes, here of a rotated box and a cylinder too) loses no
    pair within it."""
    w = sphere_world
    spheres = _model(w, True)._spheres
    links = sorted(spheres._link_spheres)
    self_pairs = {(links[2], links[5]), (links[4], links[7])}
    q = _random(w, 24, seed=7).reshape(3, 8, -1)
    everything, slopes = spheres.distances(q, self_pairs, gradients=True)
    assert everything.shape == (3, 8, len(spheres.pairs(self_pairs)))
    one_by_one = np.array([[spheres.distances(conf, self_pairs) for conf in row] for row in q])
    assert np.allclose(one_by_one, everything, rtol=0, atol=1e-12)
    for reach in (0.02, 0.1):
        near, near_slopes = spheres.distances(q, self_pairs, gradients=True, reach=reach)
        within = everything < reach
        assert within.sum() > 20
        assert np.allclose(near[within], everything[within], rtol=0, atol=1e-12)
        assert np.all(np.isinf(near[~within]))
        assert np.allclose(near_slopes[within], slopes[within], rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", ["chomp", "stomp", "trajopt"])
def test_a_smoother_on_shrunken_spheres_still_returns_only_free_paths(sphere_world, name):
    """Spheres far too small steer the optimiser into the box; the exact check still has the
    last word: the result is either free or reported unsolved."""
    pytest.importorskip("osqp", reason="TrajOpt's QPs need OSQP (the optimise extra)")
    w = sphere_world
    start, goal = (0.6, 0.5, 0.0, -1.6, 0.0, 2.0, 0.8), (-0.6, 0.5, 0.0, -1.6, 0.0, 2.0, 0.8)
    with w.saved():
        free = w.checker.compile()
        model = CostModel(w, free, start, goal)
        model.use_distance("spheres")
        model._spheres.radii = model._spheres.radii * 0.0
        cls = optimiser_class(name)
        optimiser = cls(cls.Settings(distance="spheres"))
        optimiser.setup(model, model.line())
        model._spheres.radii = model._spheres.radii * 0.0     # setup kept the model's spheres
        result = optimiser.solve(5.0)
        assert result.solved == (result.path is not None and paths.first_collision(free, result.path) is None)
        if result.solved:
            assert paths.first_collision(free, result.path) is None


def test_the_kinematics_follow_a_prismatic_planning_joint(make_world):
    fingers = {"version": 1, "robot": {"urdf": "franka_panda/panda.urdf",
                                       "joints": [f"panda_joint{i}" for i in range(1, 8)] + ["panda_finger_joint1"],
                                       "gripper": {"joints": ["panda_finger_joint2"], "open": [0.04]}}}
    w = make_world(json.dumps(fingers))
    with w.saved():
        model = CostModel(w, w.checker.compile(), w.start_conf, w.start_conf)
        model.use_distance("spheres")
        spheres = model._spheres
        q = _random(w, 6, seed=5)
        _, origins = spheres.frames(q)
        finger = w.joint_indices[-1]
        for row, conf in enumerate(q):
            w.set_conf(conf)
            assert origins[row, spheres._order.index(finger)] == pytest.approx(w.link_pose(finger).position, abs=1e-6)
