"""The grasp check: a box the fingers closed on with a pad overhanging its face is not squeezed
(the squeeze would throw it out of the hand); the hand opens, backs off, looks, and replans."""
from __future__ import annotations

import pytest

pytest.importorskip("pybullet", reason="executing a robot plan needs pybullet: pip install 'tamp[robot]'")

from tampcli.execute.monitor import BAD_GRASP  # noqa: E402
from target_level import example_task, target_trial  # noqa: E402

CHECK = "checking the grasp of celery"


@pytest.fixture(scope="module")
def task():
    return example_task("clean-and-cook")


@pytest.fixture(scope="module")
def seed_57(task):
    """Seed 57 at the target level: the celery's first pick is centred on two sightings 1.3 cm off
    along the pads, and the fingers close with a pad over its edge."""
    return target_trial(task, 57)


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
    trial = target_trial(task, 57, "open-loop")
    assert not [o for o in trial.observations if o.get("when") == CHECK]
    assert not [d for d in trial.divergences if d.kind == BAD_GRASP]
