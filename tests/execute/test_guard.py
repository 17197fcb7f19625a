"""The guarded approach (a touch on the way down to a grasp stops the hand, backs it off and is
looked at), and a tipped-over object that no grasp takes ending the trial at once."""
from __future__ import annotations

import math

import pytest

pytest.importorskip("pybullet", reason="executing a robot plan needs pybullet: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="planning the kitchen needs OMPL's bindings (the robot extra)")

from tampcli.execute import executor as executor_module  # noqa: E402
from tampcli.execute.executor import ExecuteOptions, Executor  # noqa: E402
from tampcli.execute.monitor import TOUCHED  # noqa: E402
from tampcli.execute.noise import NoiseModel  # noqa: E402
from target_level import PLANNER, example_task, target_trial  # noqa: E402
from tampcli.geometry.poses import Pose  # noqa: E402



@pytest.fixture(scope="module")
def task():
    return example_task("kitchen")


@pytest.fixture(scope="module")
def seed_3(task):
    """Seed 3 at the target level: the plate is seen 1 cm off at its first pick, and a finger
    comes down on its rim."""
    return target_trial(task, 3)


def _first_touch(trial):
    touches = [d for d in trial.divergences if d.kind == TOUCHED]
    assert touches, trial.divergences
    return touches[0]


def test_a_touch_on_the_way_down_stops_the_hand_before_it_tips_the_object(seed_3):
    touch = _first_touch(seed_3)
    assert touch.body == "plate" and "backed off" in touch.reason
    assert not [e for e in seed_3.events if e.kind in ("tipped", "fell", "missed")], seed_3.events
    assert seed_3.success, seed_3.outcome


def test_after_a_touch_the_replan_picks_where_a_closer_look_saw_the_object(seed_3):
    touch = _first_touch(seed_3)
    assert f"touched {touch.body}" in seed_3.replans[0].reason
    looks = [o for o in seed_3.observations if o["event"] == "look" and o["object"] == touch.body]
    assert looks and looks[0]["time"] > touch.time
    # the stopped pick is no executed step; the hand went back up to where its approach began
    picks = [s for s in seed_3.executed if s.action == "pick" and s.args[0] == touch.body]
    assert len(picks) == 1
    back = seed_3.segments[[k for k, s in enumerate(seed_3.segments) if s.step == touch.step][-1]]
    assert back.kind == "move" and back.holding is None


def test_open_loop_has_no_guard(task):
    trial = target_trial(task, 3, "open-loop")
    assert not [d for d in trial.divergences if d.kind == TOUCHED]


def test_a_tipped_over_object_that_no_grasp_takes_ends_the_trial_without_replanning(task, monkeypatch):
    def lay_the_cup_down(run, index):       # someone lays the cup on its side where it stands
        x, y, z = run.session.world.pose("cup").position
        run.session.move("cup", Pose((x, y, z - 0.02), (math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4))))
    monkeypatch.setattr(executor_module._TrialRun, "_disturb", lay_the_cup_down)
    trial = Executor(task, ExecuteOptions("replan-on-divergence", noise=NoiseModel(disturb=True),
                                          planner={"time_limit": 5})).trial(0)
    assert any(d.kind in ("tipped", "fell") and d.body == "cup" for d in trial.divergences)
    assert not trial.success and "cup tipped over" in trial.outcome
    assert not trial.replans
