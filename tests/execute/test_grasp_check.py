"""The grasp check: a box the fingers closed on with a pad overhanging its face is not squeezed
(the squeeze would throw it out of the hand); the hand opens, backs off, looks, and replans."""
from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="executing a robot plan needs pybullet: pip install 'tamp[robot]'")

from tampcli.execute.executor import ExecuteOptions, Executor  # noqa: E402
from tampcli.execute.monitor import BAD_GRASP  # noqa: E402
from tampcli.execute.noise import NoiseModel  # noqa: E402

CLEAN_AND_COOK = Path(__file__).resolve().parents[2] / "examples" / "clean-and-cook"
PLANNER = {"time_limit": 60}
TARGET = NoiseModel(pose_sigma=0.01, angle_sigma=0.05, slip=0.1)    # the target level
CHECK = "checking the grasp of celery"


@pytest.fixture(scope="module")
def task():
    from tampcli.streams import load_task

    return load_task(CLEAN_AND_COOK / "domain.pddl", CLEAN_AND_COOK / "problem.pddl")


@pytest.fixture(scope="module")
def seed_57(task):
    """Seed 57 at the target level: the celery's first pick is centred on two sightings 1.3 cm off
    along the pads, and the fingers close with a pad over its edge."""
    return Executor(task, ExecuteOptions("replan-on-divergence", noise=TARGET, planner=PLANNER)).trial(57)


def test_a_grasp_with_a_pad_over_the_edge_is_opened_before_the_squeeze_throws_the_celery(seed_57):
    bad = [d for d in seed_57.divergences if d.kind == BAD_GRASP]
    assert bad and bad[0].body == "celery" and "opened and backed off" in bad[0].reason
    assert not [e for e in seed_57.events if e.kind in ("slipped", "fell", "tipped")], seed_57.events
    assert seed_57.success, seed_57.outcome


def test_after_a_bad_grasp_the_replan_picks_where_a_closer_look_saw_the_celery(seed_57):
    assert "closed on celery" in seed_57.replans[0].reason
    checks = [o for o in seed_57.observations if o.get("when") == CHECK]
    assert checks[0]["across"] > checks[0]["allowed"]
    looks = [o for o in seed_57.observations if o["event"] == "look" and o["object"] == "celery"]
    assert looks and looks[0]["time"] > checks[0]["time"]
    # the re-pick's grasp passed the check, and held
    assert checks[-1]["time"] > looks[0]["time"] and checks[-1]["across"] <= checks[-1]["allowed"]
    picks = [s for s in seed_57.executed if s.action == "pick" and s.args[0] == "celery"]
    assert picks, "the celery was never picked"


def test_open_loop_has_no_grasp_check(task):
    trial = Executor(task, ExecuteOptions("open-loop", noise=TARGET, planner=PLANNER)).trial(57)
    assert not [o for o in trial.observations if o.get("when") == CHECK]
    assert not [d for d in trial.divergences if d.kind == BAD_GRASP]
