"""The robot examples examples/blocked and examples/clean-and-cook, planned through the command line.

Both are planned as their READMEs say, `tamp plan DOMAIN PROBLEM` with the stream files found next
to the domain; a fixed seed makes the runs repeatable (the focused algorithm is deterministic for
a seed, and the default; the adaptive one also weighs sampling time against planning time, so a
busy machine may change its course).

For blocked, the tests also give the evidence that the task-level plan alone would fail: the
symbolic abstraction plans `pick target` at once, while with the geometry every approach to the
target, for every grasp the streams can make, runs the hand into the obstacle.
"""
from __future__ import annotations

import random
import re
from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from cli_support import invoke_tamp

from tampcli import exitcodes
from tampcli.planfile import parse_plan_text
from tampcli.record import read_run

ROOT = Path(__file__).resolve().parents[2]
BLOCKED = ROOT / "examples" / "blocked"
CLEAN_AND_COOK = ROOT / "examples" / "clean-and-cook"
TIME_LIMIT = "60"          # a safety net: every seed of both examples solves in well under 10 s


def plan_example(folder: Path, run: Path, *options) -> list:
    code, out = invoke_tamp("plan", folder / "domain.pddl", folder / "problem.pddl", "-q", "-o", run,
                            "--time-limit", TIME_LIMIT, *options)
    assert code == exitcodes.SUCCESS, out
    return list(read_run(run).plan.steps)


def assert_validates(run: Path):
    code, out = invoke_tamp("validate", run)
    assert code == exitcodes.SUCCESS, out
    assert "valid" in out and "geometry:" in out


def index(steps, action: str, *args) -> int:
    """The position of the first step of `action` whose arguments begin with `args`."""
    for k, step in enumerate(steps):
        if step.action == action and step.args[:len(args)] == args:
            return k
    raise AssertionError(f"no ({action} {' '.join(args)} ...) in the plan: {[s.label for s in steps]}")


# --------------------------------------------------------------------------- blocked

def test_blocked_symbolic_abstraction_picks_the_target_at_once():
    """(a) Without geometry, nothing says the obstacle is in the way: two steps."""
    symbolic = BLOCKED / "symbolic"
    code, out = invoke_tamp("plan", symbolic / "domain.pddl", symbolic / "problem.pddl", "-q")
    assert code == exitcodes.SUCCESS, out
    steps = [s.label for s in parse_plan_text(out).plan.steps]     # -q: the IPC plan
    assert steps == ["(pick target table)", "(place target counter)"]


@pytest.fixture(scope="module")
def geometry():
    from tampcli.geometry.streams import GeometricStreams

    streams = GeometricStreams.from_file(BLOCKED / "scene.json")
    yield streams
    streams.close()


def target_approaches(geometry, per_grasp: int = 6):
    """Every grasp the streams make for the target, each with the approaches IK finds for it
    at the target's start pose (up to `per_grasp`, or until the IK stream gives up)."""
    pose = geometry.values()["p0-target"]
    rng = random.Random(0)
    out = []
    for grasp in geometry.sample_grasp("target", rng=rng):        # a box's grasps: finitely many
        approaches = []
        for _, result in zip(range(4 * per_grasp), geometry.inverse_kinematics("target", pose, grasp, rng=rng)):
            if result is not None:
                approaches.append(result[1])
                if len(approaches) == per_grasp:
                    break
        out.append((grasp, approaches))
    return out


def test_blocked_every_grasp_of_the_target_runs_into_the_obstacle(geometry):
    """(b) The symbolic plan's pick has no collision-free approach while the obstacle stands there."""
    from tampcli.geometry.grasps import box_grasps
    from tampcli.geometry.poses import Pose

    values = geometry.values()
    target, obstacle = values["p0-target"], values["p0-obstacle"]
    found = target_approaches(geometry)
    target_body = geometry.scene.body("target")
    every = box_grasps("target", target_body.shape, geometry.scene.robot.gripper)
    assert len(found) == len(every) == 6                # 2 top and 4 side grasps ...
    assert sorted(g.kind for g, _ in found) == ["side"] * 4 + ["top"] * 2
    assert all(g.width == pytest.approx(0.05) for g, _ in found)   # ... all closing across the 5 cm
    approaches = [a for _, some in found for a in some]
    assert all(some for _, some in found)               # IK (against the fixed bodies only) reaches every grasp
    for approach in approaches:
        # the target itself lifts out freely; it is the hand that does not fit in
        assert geometry.test_cfree_approach_pose("target", target, approach.grasp, "obstacle", obstacle)
        assert not geometry.test_cfree_traj_pose(approach, "obstacle", obstacle)
    # the obstacle is the cause: set down at the table's far right corner, it leaves every one
    # of the same approaches clear
    elsewhere = Pose.translation(0.6, -0.4, 0.76)
    assert geometry.test_supported("obstacle", elsewhere, "table")
    assert all(geometry.test_cfree_traj_pose(a, "obstacle", elsewhere) for a in approaches)


def test_blocked_without_moving_the_obstacle_there_is_no_plan(tmp_path):
    """(b, planned) With the obstacle not graspable, the robot problem has no plan: the planner
    keeps sampling approaches to the target, and each one fails against the obstacle."""
    problem = (BLOCKED / "problem.pddl").read_text()
    assert "(graspable obstacle)" in problem
    fixed = tmp_path / "fixed-obstacle.pddl"
    fixed.write_text(problem.replace("(graspable obstacle)", ""))
    # a sample budget, not a clock: the same skeletons on any machine (focused, seed 0: eight of them)
    code, out = invoke_tamp("plan", BLOCKED / "domain.pddl", fixed, "--algorithm", "focused", "--seed", "0",
                            "--max-samples", "30", "--time-limit", TIME_LIMIT)
    assert code == exitcodes.UNSOLVED_INCOMPLETE, out
    assert "the sample limit (30) ended the run" in out
    # the skeletons shown failed on an approach running into the obstacle, or on a grasp no arm
    # configuration reaches; none got as far as a motion
    failures = re.findall(r"-> failed: (\S+?)\(", out)
    assert "test-cfree-traj-pose" in failures and set(failures) <= {"test-cfree-traj-pose", "inverse-kinematics"}
    assert ", obstacle, p0-obstacle) certified nothing" in out
    assert "stream 'plan-free-motion' was never called" in out


def test_blocked_plan_moves_the_obstacle_first_and_validates(tmp_path):
    """(c) The planner finds the way round: the obstacle is picked and set down, then the target."""
    run = tmp_path / "blocked.mcap"
    steps = plan_example(BLOCKED, run, "--algorithm", "focused", "--seed", "1")
    pick_obstacle = index(steps, "pick", "obstacle")
    place_obstacle = index(steps[pick_obstacle:], "place", "obstacle") + pick_obstacle
    pick_target = index(steps, "pick", "target")
    assert pick_obstacle < place_obstacle < pick_target
    assert steps[-1].action == "place" and steps[-1].args[0] == "target"
    assert_validates(run)


def test_blocked_binding_turns_to_moving_the_obstacle(tmp_path):
    """(c, binding) The binding algorithm gets there too: a skeleton it finds again is sampled
    anew, so the next search, without those instances, has to turn to moving the obstacle (it
    used to find the same skeleton again and again until the time limit)."""
    run = tmp_path / "blocked-binding.mcap"
    steps = plan_example(BLOCKED, run, "--algorithm", "binding", "--seed", "2", "--max-samples", "150")
    assert index(steps, "pick", "obstacle") < index(steps, "pick", "target")
    assert_validates(run)


# --------------------------------------------------------------------------- clean and cook

def test_clean_and_cook_plan_cleans_then_cooks_then_goes_home(tmp_path):
    run = tmp_path / "clean-and-cook.mcap"
    steps = plan_example(CLEAN_AND_COOK, run, "--seed", "0")      # the default algorithm
    clean, cook = index(steps, "clean", "celery", "sink"), index(steps, "cook", "celery", "stove")
    assert clean < cook
    # both happen right after the celery is set down on the fixture, with the hand free
    assert steps[clean - 1].action == "place" and steps[clean - 1].args[0] == "celery"
    assert steps[cook - 1].action == "place" and steps[cook - 1].args[0] == "celery"
    last = steps[-1]
    assert last.action == "move-free" and last.args[-1] == "q0"
    assert_validates(run)
