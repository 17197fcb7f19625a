"""examples/handover-direct through the command line: the left hand passes the bar to the right
hand over the gap, both arms moving at once to meet (a team motion) and to part.

The plan is made with a fixed seed, validated (the team motions walked with both arms at each
instant, the handover's grasp checked where the other hand holds the bar) and replayed with
physics (both arms on one clock, the bar held by the two hands a moment, never dropped).
"""
from __future__ import annotations

from dataclasses import replace

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from cli_support import invoke_tamp as tamp, planned_example

from tampcli import exitcodes
from tampcli.geometry import paths
from tampcli.geometry.execution import execution, motion_value
from tampcli.geometry.handover import Handover
from tampcli.geometry.world import World
from tampcli.record import read_run
from tampcli.record.robot import frames_from_segments, scene_of_run
from tampcli.replay.simulation import END_OFFSET, simulate
from tampcli.validate.geometry import validate_geometry


@pytest.fixture(scope="module")
def run_path(tmp_path_factory):
    return planned_example(tmp_path_factory, "handover-direct", "--seed", 0, "--time-limit", "120")


def test_the_left_hand_gives_the_bar_to_the_right_hand_and_validate_passes_it(run_path):
    run = read_run(run_path)
    actions = [(s.action, s.args[0]) for s in run.plan.steps if s.action in ("pick", "hand-over", "place")]
    assert actions == [("pick", "left"), ("hand-over", "left"), ("place", "right")], [s.label for s in run.plan.steps]
    meet = next(i for i, s in enumerate(run.plan.steps) if s.action == "hand-over") - 1
    assert run.plan.steps[meet].action == "move-together"      # both arms come to the handover at once
    code, out = tamp("validate", run_path)
    assert code == exitcodes.SUCCESS and ": ok" in out, out


def test_the_run_file_records_the_team_motions_with_both_robots_joints(run_path):
    run = read_run(run_path)
    team = [m for m in run.channels["/trajectory"] if "robots" in m]
    assert team and all(m["robots"] == ["left", "right"] for m in team)
    names = team[0]["joint_names"]
    assert len(names) == 14 and names[0] == "left/panda_joint1" and names[7] == "right/panda_joint1"
    assert all(len(row) == 14 for row in team[0]["positions"])
    handover = [m["robot"] for m in run.channels["/trajectory"] if m["kind"] == "handover"]
    assert handover == ["left", "right", "right", "left", "right"]      # handover.py's five motions
    events = [(a["event"], a["link"]) for a in run.channels["/attachments"]]
    assert events == [("grasp", "left/panda_grasptarget"), ("grasp", "right/panda_grasptarget"),
                      ("release", "left/panda_grasptarget"), ("release", "right/panda_grasptarget")]


def _movers(frames, start: float, end: float) -> set[str]:
    """The robots whose planning joints move between frames strictly within start..end."""
    within = [f for f in frames if start < f.time < end]
    moved = set()
    for a, b in zip(within, within[1:]):
        moved |= {n.split("/")[0] for n, x in a.joints.items() if "finger" not in n and abs(b.joints[n] - x) > 1e-4}
    return moved


def test_both_arms_move_at_once_in_the_replay(run_path):
    code, out = tamp("replay", run_path)
    assert code == exitcodes.SUCCESS and "the plan works physically" in out, out
    run = read_run(run_path)
    scene = scene_of_run(run)[0]
    segments = execution(run.plan)
    sim = simulate(scene, segments)
    assert not sim.failed, [str(e) for e in sim.events]
    bar = next(o for o in sim.objects if o.name == "bar")
    assert bar.offset < END_OFFSET
    team = next(s for s in segments if s.team is not None        # one where both arms go somewhere
                and all(paths.distance(t.start, t.end) > 0.1 for t in s.team.parts))
    assert _movers(sim.frames, team.start_time, team.end_time) == {"left", "right"}
    # and the run file's own frames (kinematic playback) too
    assert _movers(frames_from_segments(World(scene), segments), team.start_time, team.end_time) == {"left", "right"}


def test_validate_refuses_a_handover_whose_taker_closes_away_from_the_bar(run_path):
    run = read_run(run_path)
    steps = list(run.plan.steps)
    k = next(i for i, s in enumerate(steps) if s.action == "hand-over")
    arg = steps[k].args[-1]
    handover = motion_value(steps[k].values[arg]["value"])
    assert isinstance(handover, Handover)
    taker = handover.taker
    # the taker's grasp offset by 3 cm along the bar: its hand closes where the bar is not held
    wrong = replace(taker, attachment=replace(taker.attachment, object_in_link=taker.attachment.object_in_link
                                               * _shift(0.03)))
    values = {**steps[k].values, arg: {**steps[k].values[arg], "value": replace(handover, taker=wrong).to_json()}}
    steps[k] = replace(steps[k], values=values)
    report = validate_geometry(scene_of_run(run)[0], replace(run.plan, steps=tuple(steps)))
    grasps = [f for f in report.failures if f.kind == "grasp"]
    assert grasps and grasps[0].step == k + 1 and "closes" in grasps[0].detail, report.render()


def _shift(dx: float):
    from tampcli.geometry.poses import Pose
    return Pose.translation(dx, 0.0, 0.0)
