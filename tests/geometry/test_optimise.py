"""The trajectory optimisers (tampcli/geometry/optimise): through a box, CHOMP's descent, STOMP's
seed, failures reported, the time-optimal timing, and the kitchen example planned with each."""
import json
import math
from pathlib import Path

import pytest
from scenes import CAGED

np = pytest.importorskip("numpy", reason="the optimisers need numpy (the robot extra)")
pytest.importorskip("pybullet", reason="robot worlds need pybullet (the robot extra)")
pytest.importorskip("osqp", reason="TrajOpt's QPs need OSQP (the optimise extra: pip install 'tamp[optimise]')")

from cli_support import invoke_tamp

from tampcli import exitcodes
from tampcli.geometry import paths
from tampcli.geometry.optimise import DESCRIPTIONS, optimiser_class
from tampcli.geometry.optimise.costs import CostModel, segment_samples, summed_squared_acceleration
from tampcli.geometry.optimise.stomp import StompSettings
from tampcli.record import read_run

# A Panda standing on the floor and a 16 cm box in front of it at hand height; the hand swings
# from one side of the box to the other, and the straight joint-space line goes through it.
BOX_SCENE = {"version": 1, "name": "box", "robot": {"urdf": "franka_panda/panda.urdf", "base": [0, 0, 0]},
             "fixed": [{"name": "box", "box": [0.16, 0.16, 0.16], "pose": [0.55, 0.0, 0.45]}]}
LEFT = (0.5, 0.3, 0.0, -1.9, 0.0, 2.2, 0.8)
RIGHT = (-0.5, 0.3, 0.0, -1.9, 0.0, 2.2, 0.8)
KITCHEN = Path(__file__).resolve().parents[2] / "examples" / "kitchen"


@pytest.fixture(scope="module")
def box_world():
    from tampcli.geometry.scene_file import parse_scene
    from tampcli.geometry.world import World
    w = World(parse_scene(json.dumps(BOX_SCENE), "scene.json"))
    yield w
    w.close()


def _model(world, start, goal, **options):
    return CostModel(world, world.checker.compile(), start, goal, **options)


def _solve(name, model, initial=None, settings=None):
    optimiser = optimiser_class(name)(settings)
    optimiser.setup(model, initial)
    return optimiser, optimiser.solve(10.0)


@pytest.mark.parametrize("distance", ["spheres", "exact"])
@pytest.mark.parametrize("name", sorted(DESCRIPTIONS))
def test_a_trajectory_through_a_box_comes_out_free_with_the_margin(box_world, name, distance):
    with box_world.saved():
        model = _model(box_world, LEFT, RIGHT)
        free = box_world.checker.compile()
        assert not paths.segment_free(free, LEFT, RIGHT)
        assert model.min_clearance([LEFT]) >= model.margin and model.min_clearance([RIGHT]) >= model.margin
        cls = optimiser_class(name)
        _, result = _solve(name, model, settings=cls.Settings(distance=distance))
        assert result.solved, result.status
        assert result.path[0] == LEFT and result.path[-1] == RIGHT
        assert paths.first_collision(free, result.path) is None
        # every method keeps the margin where it measures the obstacles, at the waypoints; TrajOpt
        # also along the segments between them (its continuous hinge terms), the others only nearly
        assert min(model.min_clearance([q]) for q in result.path) >= model.margin
        if name == "trajopt":
            assert result.min_clearance >= model.margin
        assert model.min_clearance(result.path) == pytest.approx(result.min_clearance)
        assert result.iterations > 0
        if distance == "exact":        # the spheres stand out of the links: their cost may stay above 0
            assert result.costs["obstacle"] == 0.0


def test_chomp_cost_falls_monotonically_on_a_convex_case(make_world):
    """No obstacle near: the objective is the smoothness alone, a convex quadratic; from a bent
    start every covariant step lowers it, down to the straight line's."""
    w = make_world(json.dumps({"version": 1, "robot": {"urdf": "franka_panda/panda.urdf"}}))
    start, goal = (0.5, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8), (-0.5, 0.2, 0.3, -1.6, 0.2, 2.0, 0.4)
    with w.saved():
        model = _model(w, start, goal)
        bent = model.line() + 0.3 * np.sin(np.linspace(0.0, np.pi, model.n))[:, None]
        assert model.terms(bent)["obstacle"] == 0.0 and model.limits(bent)[0] == 0.0
        chomp, result = _solve("chomp", model, bent)
        history = chomp.history
        assert len(history) > 3
        assert all(b < a for a, b in zip(history, history[1:]))
        assert history[-1] == pytest.approx(model.smoothness(model.line()), rel=1e-2)
        assert result.solved


def test_trajopt_learns_the_self_collision_the_check_finds(make_world):
    """No obstacle: the straight line folds the hand into the arm's base, which the cost model
    does not measure until the final check names the pair; then TrajOpt pushes it apart."""
    w = make_world(json.dumps({"version": 1, "robot": {"urdf": "franka_panda/panda.urdf"}}))
    start, goal = (1.29, -1.82, 1.92, -1.48, -2.39, 0.38, 0.89), (2.22, -0.81, 2.84, -2.83, 2.1, 1.46, -2.48)
    with w.saved():
        model = _model(w, start, goal)
        assert not paths.segment_free(w.checker.compile(), start, goal)
        _, result = _solve("trajopt", model)
        assert result.solved, result.status
        assert model.self_pairs
        assert paths.first_collision(w.checker.compile(), result.path) is None


def test_stomp_is_reproducible_for_a_seed_and_not_across_seeds(box_world):
    with box_world.saved():
        model = _model(box_world, LEFT, RIGHT)
        runs = [_solve("stomp", model, settings=StompSettings(seed=seed))[1] for seed in (3, 3, 4)]
    assert runs[0].solved and runs[0].path == runs[1].path and runs[0].costs == runs[1].costs
    assert runs[2].path != runs[0].path


@pytest.mark.parametrize("first_colliding, expected", [(None, 9), (4, 3), (0, -1)],
                         ids=["newest-free", "bisected", "none-free"])
def test_stomp_asks_the_checker_for_the_newest_free_best_by_bisection(first_colliding, expected):
    """STOMP's bests since the last checked free one: the newest if the checker passes it, else
    the one before the first that collides, found in a few checks; the checked one if none passes."""
    from tampcli.geometry.optimise.stomp import STOMP

    class Checker:
        asked = []

        def collision_free(self, x):
            self.asked.append(int(x[0]))
            return first_colliding is None or x[0] < first_colliding

    stomp = STOMP()
    stomp.model = Checker()
    free = (np.array([-1.0]), 10.0, 0.0)
    unchecked = [(np.array([float(i)]), 9.0 - i, 0.0) for i in range(10)]
    found = stomp._newest_free(unchecked[-1], free, unchecked)
    assert found is (free if expected < 0 else unchecked[expected])
    assert Checker.asked[0] == 9 and len(Checker.asked) <= 5


def test_stomp_smoothing_a_free_path_takes_the_control_step(make_world):
    """A free, bent path: the rollouts alone barely straighten it (no cost differences to follow);
    the exact control step does, and with `control=0` it is gone."""
    w = make_world(json.dumps({"version": 1, "robot": {"urdf": "franka_panda/panda.urdf"}}))
    start, goal = (0.5, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8), (-0.5, 0.2, 0.3, -1.6, 0.2, 2.0, 0.4)
    with w.saved():
        model = _model(w, start, goal)
        bent = model.line() + 0.3 * np.sin(np.linspace(0.0, np.pi, model.n))[:, None]
        _, stepped = _solve("stomp", model, bent)
        _, rollouts_only = _solve("stomp", model, bent, StompSettings(control=0.0))
    assert stepped.solved and rollouts_only.solved
    assert stepped.costs["smoothness"] < 0.5 * rollouts_only.costs["smoothness"]
    assert stepped.costs["smoothness"] < 0.5 * model.smoothness(bent)


def test_stomp_backtracks_the_control_step_where_the_full_one_meets_the_obstacle(box_world, monkeypatch):
    """A free path bent over the box: `control` (0.8) of the way to the straight line, which goes
    through the box, is refused every time, so with that step alone (no halvings) the path stays
    as bent; the halved steps are taken, and the result keeps the floor."""
    from tampcli.geometry.optimise import stomp
    via = (0.2, -0.3, -0.5, -1.2, 0.1, 2.6, 0.5)
    with box_world.saved():
        model = _model(box_world, LEFT, RIGHT)
        free = box_world.checker.compile()
        assert paths.segment_free(free, LEFT, via) and paths.segment_free(free, via, RIGHT)
        bent = model.resample([LEFT, via, RIGHT])
        _, backtracked = _solve("stomp", model, bent)
        monkeypatch.setattr(stomp, "CONTROL_HALVINGS", 0)
        _, full_only = _solve("stomp", model, bent)
    assert backtracked.solved and backtracked.min_clearance >= model.floor
    assert full_only.costs["smoothness"] > 0.95 * model.smoothness(bent)
    assert backtracked.costs["smoothness"] < 0.85 * model.smoothness(bent)


@pytest.mark.parametrize("name", sorted(DESCRIPTIONS))
def test_a_query_left_in_collision_is_reported_not_returned(make_world, name):
    """One joint between two walls: turning either way the hand meets one, so no optimiser frees it."""
    from tampcli.geometry.motion import MotionPlanner, MotionSettings
    scene = json.loads(json.dumps(CAGED))
    scene["robot"]["start"] = {"panda_joint1": 0.0, "panda_joint2": 1.5, "panda_joint4": -0.3}
    w = make_world(json.dumps(scene))
    mp = MotionPlanner(w, MotionSettings(planner=name, time_limit=5.0))
    for _ in range(2):          # the second query starts from a bent line: still nothing
        assert mp.plan((0.0,), (2.9,)) is None
        query = mp.queries[-1]
        assert query.planner == name and not query.solved
        assert query.status.startswith("still in collision after")
        assert query.optimisation["optimiser"] == name and query.optimisation["min_clearance"] < 0
    assert w.conf() == pytest.approx(w.start_conf)


def test_an_unknown_smoother_is_a_usage_error():
    from tampcli.geometry.motion import check_planner
    from tampcli.lang.errors import UsageError
    with pytest.raises(UsageError, match="no trajectory optimiser 'rrt'"):
        check_planner("rrtconnect", "rrt")
    with pytest.raises(UsageError, match="optimiser already"):
        check_planner("chomp", "trajopt")


@pytest.mark.parametrize("options, words", [
    (("--smooth", "rrt"), "no trajectory optimiser 'rrt'"),
    (("--motion-planner", "stomp", "--smooth", "chomp"), "optimiser already"),
    (("--motion-planner", "trajopt(iterations=50,bogus=1)"), "'trajopt' takes no 'bogus'"),
    (("--motion-planner", "trajopt(iterations=5.5)"), "'iterations' takes an integer"),
    (("--motion-planner", "chomp(margin=wide)"), "'margin' takes a number"),
    (("--smooth", "chomp(rate=0)"), "'rate' must be in (0, 1]"),
    (("--motion-planner", "stomp(rollouts=1)"), "'rollouts' must be in [2, 1000]"),
    (("--motion-planner", "rrtconnect(iterations=3)"), "'rrtconnect' takes no 'iterations'"),
    (("--motion-planner", "trajopt(iterations)"), "arguments are key=value"),
    (("--motion-planner", "nosuch(time=1)"), "no motion planner 'nosuch'"),
    (("--smooth", "stomp(distance=near)"), "'distance' is one of spheres, exact, not 'near'"),
], ids=["smooth-unknown", "smooth-an-optimiser", "unknown-key", "int-typed", "float-typed", "range-open",
        "range-closed", "ompl-key", "no-value", "unknown-planner", "choice"])
def test_motion_options_that_cannot_work_are_usage_errors(capsys, options, words):
    from tampcli.cli import main
    with pytest.raises(SystemExit) as exit_info:
        main(["plan", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"), *options])
    assert exit_info.value.code == exitcodes.USAGE_ERROR
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err


def test_the_time_optimal_timing_of_an_optimised_path_is_faster_within_the_limits(box_world):
    from tampcli.geometry.trajectory import best_timing, check_limits, timed
    with box_world.saved():
        model = _model(box_world, LEFT, RIGHT)
        _, result = _solve("trajopt", model)
        free = box_world.checker.compile()
        chosen = best_timing(box_world, free, result.path)
        straight = best_timing(box_world, free, [LEFT, (0.5, 0.3, 0.0, -1.9, 0.0, 2.2, 0.5)])
    trapezoid = timed(box_world, result.path)
    assert chosen.motion == {"timing": "topp-ra"} and chosen.duration < trapezoid.duration / 2
    v, a = [j.max_velocity for j in box_world.joints], [j.max_acceleration for j in box_world.joints]
    assert check_limits(chosen, v, a) is None
    assert chosen.start == LEFT and chosen.end == RIGHT
    assert straight.motion == {"timing": "trapezoid"}


def test_the_smoothness_figure_is_zero_on_a_line_and_grows_with_a_corner():
    line = [(0.0, 0.0), (0.5, 0.5), (1.0, 1.0)]
    assert summed_squared_acceleration(line) == pytest.approx(0.0, abs=1e-9)
    assert summed_squared_acceleration([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]) > 1.0


@pytest.mark.parametrize("options", [("--motion-planner", "chomp"), ("--motion-planner", "stomp"),
                                     ("--motion-planner", "trajopt"),
                                     ("--motion-planner", "rrtconnect", "--smooth", "trajopt")],
                         ids=["chomp", "stomp", "trajopt", "smooth-trajopt"])
def test_the_kitchen_plans_with_each_and_the_run_validates(tmp_path, options):
    pytest.importorskip("ompl", reason="the kitchen's motion streams need OMPL (the robot extra)")
    run = tmp_path / "run.mcap"
    # seed 16: a seed whose plan has a free motion the straight line cannot make (most seeds' IK
    # answers in one posture of the arm are joined by straight lines only)
    code, out = invoke_tamp("plan", KITCHEN / "domain.pddl", KITCHEN / "problem.pddl", "-q", "-o", run,
                            "--time-limit", "120", "--seed", "16", *options)
    assert code == exitcodes.SUCCESS, out
    code, out = invoke_tamp("validate", run)
    assert code == exitcodes.SUCCESS and "geometry:" in out, out
    moves = [m for m in read_run(run).channels["/trajectory"] if m.get("planner")]
    optimised = [m for m in moves if m.get("optimiser")]
    # that plan needs one motion planned; carrying the cup or the plate upright, an optimiser
    # that fails hands the query to rrtconnect (motion.py)
    from tampcli.geometry.execution import execution
    asked = optimised + [s for s in execution(read_run(run).plan)
                         if (s.trajectory.motion or {}).get("instead_of") == options[-1]]
    assert asked, [m["planner"] for m in moves]
    assert all(m["optimiser"] == options[-1] and m["iterations"] > 0 and m["min_clearance"] >= 0
               and set(m["costs"]) == {"smoothness", "obstacle", "limits"} for m in optimised)


@pytest.mark.parametrize("name", sorted(DESCRIPTIONS))
def test_a_path_from_an_end_near_a_box_keeps_that_ends_clearance_and_the_floor_in_the_middle(box_world, name):
    """The start 4 mm from the box (the box slid towards the hand): the smoothed path never goes
    nearer than the start stands, and keeps the floor (1 cm) away from the ends (costs.floors)."""
    from tampcli.geometry.poses import Pose
    original = box_world.pose("box")
    with box_world.saved():
        low, high = 0.0, 0.3                  # the box's shift along y: the start's clearance falls with it
        for _ in range(30):
            middle = (low + high) / 2
            box_world.set_pose("box", Pose((0.55, middle, 0.45), original.orientation))
            low, high = (middle, high) if _model(box_world, LEFT, RIGHT).min_clearance([LEFT]) > 0.004 else (low, middle)
        box_world.set_pose("box", Pose((0.55, low, 0.45), original.orientation))
        model = _model(box_world, LEFT, RIGHT)
        start_clearance = model.min_clearance([LEFT])
        assert 0.0035 < start_clearance < 0.0045
        _, result = _solve(name, model)
        assert result.solved, result.status
        assert result.min_clearance >= start_clearance - 2e-4
        _assert_floor_kept(model, result.path, start_clearance)
        # the result bent back towards the straight line (through the box) until it passes 4 mm
        # from the box: the repair takes it back out to the floor
        optimiser = optimiser_class(name)()
        optimiser.setup(model, None)
        x = np.array(result.path[1:-1])
        low, high = 0.0, 1.0
        for _ in range(20):
            a = (low + high) / 2
            dipped = x + a * (model.line() - x)
            low, high = (a, high) if model.min_clearance(model.as_path(dipped)) > 0.004 else (low, a)
        dipped = x + low * (model.line() - x)
        assert model.min_clearance(model.as_path(dipped)) < model.floor - 0.004
        _assert_floor_kept(model, model.as_path(optimiser._repair(dipped, math.inf)), start_clearance)
        box_world.set_pose("box", original)


def _assert_floor_kept(model, path, start_clearance):
    """Never nearer than the start stands, and the floor (1 cm) reached in the middle."""
    assert model.min_clearance(path) >= start_clearance - 2e-4
    segment, along, configurations = segment_samples(np.array(path), 0.02)
    t = (segment + along) / (len(path) - 1)
    clearance = np.array([model.min_clearance([q]) for q in configurations])
    assert np.all(clearance >= model.floors(t) - 1e-4)
    assert np.min(clearance[np.abs(t - 0.5) < 0.05]) >= model.floor - 1e-4
