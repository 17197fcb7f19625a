"""`tamp execute` end to end on the kitchen: the monitor sees what went wrong, the executor
replans from what it sees, and the run file holds the story."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="executing a robot plan needs pybullet: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="planning the kitchen needs OMPL's bindings (the robot extra)")

from tampcli.execute import executor as executor_module  # noqa: E402
from tampcli.execute.executor import ExecuteOptions, Executor  # noqa: E402
from tampcli.execute.monitor import MISSED, MOVED  # noqa: E402
from tampcli.execute.noise import NoiseModel  # noqa: E402

KITCHEN = Path(__file__).resolve().parents[2] / "examples" / "kitchen"
PLANNER = {"time_limit": 60}


@pytest.fixture(scope="module")
def task():
    from tampcli.streams import load_task

    return load_task(KITCHEN / "domain.pddl", KITCHEN / "problem.pddl")


@pytest.fixture
def first_grasp_slips(monkeypatch):
    calls = []

    def slips(noise, rng):
        calls.append(1)
        return len(calls) == 1
    monkeypatch.setattr(executor_module, "slips", slips)
    return calls


def test_a_slipped_grasp_is_detected_and_recovered(task, first_grasp_slips):
    trial = Executor(task, ExecuteOptions("replan-on-failure", planner=PLANNER)).trial(0)
    missed = [d for d in trial.divergences if d.kind == MISSED]
    assert len(missed) == 1 and missed[0].failure
    assert len(trial.replans) == 1 and trial.replans[0].status == "solved"
    assert trial.replans[0].step == missed[0].step          # replanned at once, from where it failed
    assert trial.success, trial.outcome


def test_open_loop_does_not_recover_the_same_slip(task, first_grasp_slips):
    trial = Executor(task, ExecuteOptions("open-loop", planner=PLANNER)).trial(0)
    assert any(d.kind == MISSED for d in trial.divergences)
    assert not trial.replans and not trial.success


@pytest.fixture(scope="module")
def disturbed(task):
    # trial 2 pushes the cup during the first step and the replan picks it where it went; trial 1's
    # push puts it in the way of the plate's transfer, which knocks it over or not as the contact goes
    return Executor(task, ExecuteOptions("replan-on-divergence", noise=NoiseModel(disturb=True),
                                         planner=PLANNER)).trial(2)


def test_a_disturbed_object_triggers_a_replan(disturbed):
    pushed = [o for o in disturbed.observations if o["event"] == "disturbance"]
    assert len(pushed) == 1
    name = pushed[0]["object"]
    moved = [d for d in disturbed.divergences if d.kind == MOVED and d.body == name]
    assert moved and disturbed.replans
    assert name in disturbed.replans[0].reason
    assert disturbed.success, disturbed.outcome


def test_a_replan_never_reuses_a_certified_fact_whose_inputs_moved(disturbed):
    replan = disturbed.replans[0]
    assert replan.retired                      # the pushed object's old pose, and what was made from it
    assert replan.reused                       # what still holds is handed on
    assert not [f for f in replan.reused if set(f[1:]) & set(replan.retired)]


def test_the_run_file_records_the_execution_and_validate_checks_its_trajectory(tmp_path, capsys):
    from tampcli.commands.group import click_main
    from tampcli.record import read_run

    out = tmp_path / "run.mcap"
    code = click_main(["execute", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"),
                       "--slip", "0.5", "--seed", "1", "--json", "-o", str(out)])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0 and doc["trials"] == 1 and doc["successes"] == 1
    assert doc["replans"][0] >= 1 and len(doc["seconds"]) == 1
    run = read_run(out)
    events = [m["event"] for m in run.channels["/execution"]]
    assert {"plan", "step", "observation", "divergence", "replan", "verdict"} <= set(events)
    assert "/sim/joint_states" in run.channels and "/joint_states" in run.channels
    assert len(run.plan.steps) == events.count("step")
    assert click_main(["validate", str(out)]) == 0
    assert "geometry:" in capsys.readouterr().out


def test_a_recorded_plan_is_executed_first_and_replanning_needs_the_named_stream_code(tmp_path, capsys):
    from tampcli.commands.group import click_main
    from tampcli.record import read_run

    planned, executed = tmp_path / "plan.mcap", tmp_path / "run.mcap"
    assert click_main(["plan", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"), "--seed", "3",
                       "-q", "-o", str(planned)]) == 0
    from tampcli.lang.errors import UsageError

    with pytest.raises(UsageError, match="--streams") as refused:     # a run file never decides what code runs
        click_main(["execute", str(planned)])
    assert refused.value.exit_code == 2
    assert click_main(["execute", str(planned), "--streams", str(KITCHEN / "streams.py"),
                       "-o", str(executed)]) == 0
    recorded = [s.label for s in read_run(planned).plan.steps]
    assert [s.label for s in read_run(executed).plan.steps] == recorded      # no noise: the plan as it was


@pytest.mark.parametrize("args, words", [
    (["--pose-noise", "0.01,0.1,3"], "one or two non-negative numbers"),
    (["--grasp-noise", "wide"], "give metres"),
    (["--slip", "1.5"], "1.5"),
    (["--look-noise", "close"], "give metres"),
])
def test_bad_noise_flags_are_a_usage_error(args, words, capsys):
    from tampcli.commands.group import click_main

    assert click_main(["execute", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"), *args]) == 2
    assert words in capsys.readouterr().err


def test_a_problem_without_geometry_is_refused():
    from tampcli.commands.group import click_main
    from tampcli.lang.errors import UsageError

    blocks = Path(__file__).resolve().parents[2] / "examples" / "continuous-blocks"
    with pytest.raises(UsageError, match="robot problems"):
        click_main(["execute", str(blocks / "domain.pddl"), str(blocks / "problem.pddl")])


def test_a_scene_of_several_robots_is_refused_not_run_with_the_first():
    from tampcli.commands.group import click_main
    from tampcli.lang.errors import UsageError

    pytest.importorskip("pybullet", reason="the scene's robots come with the robot extra")
    handover = Path(__file__).resolve().parents[2] / "examples" / "handover-direct"
    with pytest.raises(UsageError, match=r"runs plans of one robot; this scene has 2 \(left, right\)"):
        click_main(["execute", str(handover / "domain.pddl"), str(handover / "problem.pddl")])


def test_what_the_robot_sees_never_puts_two_objects_into_each_other():
    """examples/blocked's boxes stand 8 mm apart: 1 cm of pose noise would often overlap them."""
    import random

    from tampcli.execute.executor import Trial, _TrialRun
    from tampcli.replay.simulation import Session
    from tampcli.streams import load_task

    blocked = KITCHEN.parent / "blocked"
    task = load_task(blocked / "domain.pddl", blocked / "problem.pddl")
    executor = Executor(task, ExecuteOptions(noise=NoiseModel(pose_sigma=0.01)))
    trial_task, geometry = executor.planning_world(0)
    session = Session(executor.scene)
    try:
        run = _TrialRun(executor, trial_task, geometry, session, random.Random(0), 0, Trial(0, "open-loop"))
        sightings = [run._seen() for _ in range(30)]
    finally:
        session.close()
        geometry.close()
    check = executor.geometry.test_cfree_pose_pose
    assert all(check("target", s["target"], "obstacle", s["obstacle"]) for s in sightings)
    assert len({s["target"] for s in sightings}) == 30          # still noisy


# ---------------------------------------------------------------------------- no first plan

@pytest.fixture
def planner_fails(monkeypatch):
    """The planner finds no plan for its first `calls[0]` calls (all of them by default)."""
    import tampcli.streams
    from types import SimpleNamespace

    real, calls = tampcli.streams.solve_task, [10 ** 6, 0]

    def solve_task(task, **options):
        calls[1] += 1
        if calls[1] <= calls[0]:
            return SimpleNamespace(plan=None, status="unsolvable")
        return real(task, **options)
    monkeypatch.setattr(tampcli.streams, "solve_task", solve_task)
    return calls


def test_open_loop_without_a_first_plan_fails_the_trial_without_replanning(task, planner_fails):
    trial = Executor(task, ExecuteOptions("open-loop", planner=PLANNER)).trial(0)
    assert not trial.success and "no first plan" in trial.outcome
    assert planner_fails[1] == 1 and not trial.replans and not trial.executed


def test_without_a_first_plan_a_replanning_strategy_looks_again_up_to_its_replans(task, planner_fails):
    trial = Executor(task, ExecuteOptions("replan-on-divergence", max_replans=2, planner=PLANNER)).trial(0)
    assert not trial.success and "no first plan" in trial.outcome
    assert planner_fails[1] == 3 and not trial.executed
    assert [r.status for r in trial.replans] == ["unsolvable", "unsolvable"]
    assert all("no first plan: looking again" in r.reason for r in trial.replans)


def test_a_first_plan_found_on_looking_again_is_executed(task, planner_fails):
    planner_fails[0] = 1
    trial = Executor(task, ExecuteOptions("replan-on-divergence", planner=PLANNER)).trial(0)
    assert [r.status for r in trial.replans] == ["solved"]
    assert trial.success, trial.outcome


def test_no_first_plan_exits_1_and_the_json_says_why(planner_fails, capsys):
    from tampcli.commands.group import click_main

    code = click_main(["execute", str(KITCHEN / "domain.pddl"), str(KITCHEN / "problem.pddl"), "--max-replans", "1",
                       "--trials", "2", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 1
    assert doc["trials"] == 2 and doc["successes"] == 0 and doc["replans"] == [1, 1] and len(doc["seconds"]) == 2
    assert all("no first plan" in r["outcome"] and r["steps"] == 0 and not r["success"] for r in doc["results"])


# ---------------------------------------------------------------------------- the trial's own world

def test_a_trial_plans_in_a_world_of_its_own_and_leaves_the_stream_module_as_it_was(task, monkeypatch):
    import tampcli.streams

    shared = task.code.module.GEOMETRY
    scene, settings = shared.scene, shared.settings
    real, seen = tampcli.streams.solve_task, []

    def solve_task(planned, **options):
        own = planned.code.streams["sample-pose"].target.__self__
        seen.append((shared.scene, own.scene, own.settings.seed))
        return real(planned, **options)
    monkeypatch.setattr(tampcli.streams, "solve_task", solve_task)
    trial = Executor(task, ExecuteOptions(noise=NoiseModel(pose_sigma=0.01), planner=PLANNER)).trial(7)
    assert seen and trial.plans
    for shared_scene, own_scene, seed in seen:
        assert shared_scene is scene and seed == 7
        assert all(o.size[0] < s.size[0] for o, s in zip(own_scene.surfaces, scene.surfaces))   # the margin
    assert shared.scene is scene and shared.settings == settings


def test_the_planning_scene_leaves_a_block_top_room_for_the_block_on_it():
    """Surfaces shrink by the noise's margin, but never below the widest movable object: with 5 mm
    of pose noise, stacking's 6 cm tops would shrink to 4 cm, narrower than its 5 cm blocks."""
    from tampcli.streams import load_task

    stacking = KITCHEN.parent / "stacking"
    task = load_task(stacking / "domain.pddl", stacking / "problem.pddl")
    executor = Executor(task, ExecuteOptions(noise=NoiseModel(pose_sigma=0.005)))
    planning = {s.name: s for s in executor._planning_scene().surfaces}
    widest = max(max(b.shape.size[:2]) for b in executor.scene.bodies if b.movable)
    assert min(planning["b1-top"].size) >= widest
    table = next(s for s in executor.scene.surfaces if s.name not in ("b1-top", "b2-top", "b3-top"))
    assert min(planning[table.name].size) < min(table.size)       # a wide surface still shrinks


def test_an_object_fallen_below_every_surface_ends_the_trial_without_replanning(task, monkeypatch):
    from tampcli.geometry.poses import Pose

    # someone knocks the cup off the table: no plan can put it back on a surface
    monkeypatch.setattr(executor_module, "disturbed_pose",
                        lambda scene, name, poses, rng: Pose((0.45, -0.25, 0.2), (0.0, 0.0, 0.0, 1.0)))
    trial = Executor(task, ExecuteOptions("replan-on-divergence", noise=NoiseModel(disturb=True),
                                          planner=PLANNER)).trial(2)
    assert any(d.kind == "fell" and d.body == "cup" for d in trial.divergences)
    assert not trial.success and not trial.replans
