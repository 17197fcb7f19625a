"""Motion planner expressions (`trajopt(iterations=50, margin=0.02)`) and the cost model's near
pairs: parameters reach the method, bad keys and values are usage errors (test_optimise.py has
the command line's exit 2 for them), and asking only the near pairs gives a full query's distances."""
import json

import pytest

np = pytest.importorskip("numpy", reason="the optimisers need numpy (the robot extra)")
pytest.importorskip("pybullet", reason="robot worlds need pybullet (the robot extra)")

from tampcli.geometry.optimise.parameters import parse_expression
from tampcli.lang.errors import UsageError

BOX_SCENE = {"version": 1, "name": "box", "robot": {"urdf": "franka_panda/panda.urdf", "base": [0, 0, 0]},
             "fixed": [{"name": "box", "box": [0.16, 0.16, 0.16], "pose": [0.55, 0.0, 0.45]}]}
LEFT = (0.5, 0.3, 0.0, -1.9, 0.0, 2.2, 0.8)
RIGHT = (-0.5, 0.3, 0.0, -1.9, 0.0, 2.2, 0.8)


@pytest.fixture(scope="module")
def box_world():
    from tampcli.geometry.scene_file import parse_scene
    from tampcli.geometry.world import World
    w = World(parse_scene(json.dumps(BOX_SCENE), "scene.json"))
    yield w
    w.close()


def test_an_expression_is_a_name_and_its_written_arguments():
    assert parse_expression("TrajOpt( iterations = 50 , margin=0.02 )") == ("trajopt", {"iterations": "50",
                                                                                       "margin": "0.02"})
    assert parse_expression("rrtconnect") == ("rrtconnect", {})
    for bad in ("trajopt(iterations)", "trajopt(iterations=)", "trajopt(1=2)", "trajopt(a=1", "(a=1)",
                "chomp(rate=0.1, rate=0.2)"):
        with pytest.raises(UsageError):
            parse_expression(bad)


def test_the_declared_parameters_carry_types_ranges_and_defaults():
    from tampcli.geometry.motion import declared_parameters, planner_options
    chomp = declared_parameters("chomp")
    assert chomp["iterations"].kind is int and chomp["iterations"].default == 200 and chomp["iterations"].low == 1
    assert chomp["rate"].kind is float and chomp["rate"].low_open
    assert {"margin", "waypoints", "time"} <= set(chomp)
    assert set(declared_parameters("rrtconnect")) == {"time"}
    assert "iterations=200 int [1, 100000]" in planner_options("chomp")
    assert chomp["iterations"].parse("7", "x") == 7
    for written in ("0", "7.5", "many"):
        with pytest.raises(UsageError):
            chomp["iterations"].parse(written, "x")


def test_an_expression_sets_the_optimisers_own_and_the_querys_parameters(box_world):
    pytest.importorskip("osqp", reason="TrajOpt's QPs need OSQP (the optimise extra)")
    from tampcli.geometry.motion import MotionPlanner, MotionSettings
    wide = MotionPlanner(box_world, MotionSettings(planner="trajopt(waypoints=12, margin=0.06)"))
    assert wide.settings.planner == "trajopt" and wide.settings.waypoints == 12 and wide.settings.margin == 0.06
    path = wide.plan(LEFT, RIGHT)
    assert path is not None and len(path) == 14           # 12 waypoints and the ends
    narrow = MotionPlanner(box_world, MotionSettings(planner="trajopt(margin=0.01)"))
    assert narrow.plan(LEFT, RIGHT) is not None
    assert wide.queries[-1].optimisation["min_clearance"] > narrow.queries[-1].optimisation["min_clearance"] + 0.01
    # on exact distances: a run on the spheres that ends in collision runs on once (base.py)
    one = MotionPlanner(box_world, MotionSettings(planner="chomp(iterations=1, distance=exact)"))
    one.plan(LEFT, RIGHT)
    assert one.queries[-1].optimisation["iterations"] <= 1


def test_a_smoother_expression_sets_the_smoothers_parameters(box_world):
    pytest.importorskip("ompl", reason="the sampled path comes from OMPL (the robot extra)")
    pytest.importorskip("osqp", reason="TrajOpt's QPs need OSQP (the optimise extra)")
    from tampcli.geometry.motion import MotionPlanner, MotionSettings
    mp = MotionPlanner(box_world, MotionSettings(planner="rrtconnect(time=5)", smooth="trajopt(waypoints=6)"))
    assert mp.settings.time_limit == 5.0
    path = mp.plan(LEFT, RIGHT)
    assert path is not None and len(path) == 8 and mp.queries[-1].optimisation["optimiser"] == "trajopt"


def test_asking_only_the_near_pairs_gives_the_full_querys_distances(box_world):
    from tampcli.geometry.optimise.costs import CostModel
    with box_world.saved():
        model = CostModel(box_world, box_world.checker.compile(), LEFT, RIGHT)
        middle = tuple(0.2 * a + 0.8 * b for a, b in zip(LEFT, RIGHT))
        nudged = tuple(v + 0.01 for v in middle)
        full = model.contacts(middle, True, None, slot=0, refresh=True)
        assert full                                       # the hand is near the box there
        near = model.contacts(nudged, True, None, slot=0, refresh=False)
        again = model.contacts(nudged, True, None)        # every obstacle asked
        assert {c.pair: round(c.distance, 6) for c in near} == {c.pair: round(c.distance, 6) for c in again}
        assert all(np.allclose(a.gradient, b.gradient) for a, b in zip(sorted(near, key=lambda c: c.pair),
                                                                         sorted(again, key=lambda c: c.pair)))
        far = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)   # the arm folded up, away from the box
        assert model.contacts(far, True, None, slot=1, refresh=True) == []
        asked = model.queries
        assert model.contacts(middle, True, None, slot=1, refresh=False) == []   # nothing near slot 1: no query
        assert model.queries == asked
