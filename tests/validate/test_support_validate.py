"""`tamp validate`'s support check on stacked places: a surface on a movable object is where
that object stands at the moment of the place, and an object is not taken from under another.

examples/stacking is planned once; the wrong plans are made by planning it with a broken
`sample-pose-on` (the supporting block's start pose instead of its pose in the state) and by
cutting steps out of the good plan.
"""
from __future__ import annotations

import re
import shutil
from dataclasses import replace
from pathlib import Path

import pytest
from click.testing import CliRunner

pytest.importorskip("pybullet", reason="robot runs need pybullet (the robot extra)")
pytest.importorskip("ompl", reason="planning the stacking example needs OMPL's bindings (the robot extra)")

from tampcli import exitcodes
from tampcli.cli import cli
from tampcli.record import read_run
from tampcli.record.robot import scene_of_run
from tampcli.validate.geometry import validate_geometry

STACKING = Path(__file__).resolve().parents[2] / "examples" / "stacking"
# sample-pose-on as it would be if it read the supporting block's pose from the scene
START_POSE_STREAMS = '''
from tampcli.geometry.streams import GeometricStreams

GEOMETRY = GeometricStreams.next_to(__file__)
STREAMS = GEOMETRY.streams()
STREAMS["sample-pose-on"] = lambda o, r, b, pb, rng=None: GEOMETRY.sample_pose_on(
    o, r, b, GEOMETRY.scene.body(b).pose, rng=rng)
values = GEOMETRY.values
from_json = GEOMETRY.from_json
'''


def plan(folder: Path, run: Path):
    code = CliRunner().invoke(cli, ["plan", str(folder / "domain.pddl"), str(folder / "problem.pddl"), "-q",
                                    "--seed", "0", "--time-limit", "60", "-o", str(run)],
                              catch_exceptions=False, standalone_mode=False)
    assert code.return_value == exitcodes.SUCCESS, code.output
    return read_run(run)


@pytest.fixture(scope="module")
def stacked(tmp_path_factory):
    return plan(STACKING, tmp_path_factory.mktemp("stacking") / "run.mcap")


def stack_steps(run, obj: str, support: str):
    """The 1-based numbers of the steps stacking obj on support, with the support's pose argument."""
    return [(i, s.args[-1]) for i, s in enumerate(run.plan.steps, 1)
            if s.action == "stack" and s.args[0] == obj and s.args[-2] == support]


def test_a_stacked_plan_is_valid(stacked, tmp_path):
    report = validate_geometry(scene_of_run(stacked)[0], stacked.plan)
    assert report.valid, report.render()
    # b2 ends on b1 and b3 on b2 where b2 then stands (not where it started)
    assert stack_steps(stacked, "b2", "b1") and any(pose != "p0-b2" for _, pose in stack_steps(stacked, "b3", "b2"))
    shutil.copy(stacked.path, tmp_path / "run.mcap")
    result = CliRunner().invoke(cli, ["validate", str(tmp_path / "run.mcap")], catch_exceptions=False,
                                standalone_mode=False)
    assert result.return_value == exitcodes.SUCCESS, result.output


def test_a_place_on_the_top_of_a_block_moved_away_is_refused(tmp_path):
    folder = tmp_path / "stacking"
    shutil.copytree(STACKING, folder, ignore=shutil.ignore_patterns("README.md", "__pycache__"))
    (folder / "streams.py").write_text(START_POSE_STREAMS)
    run = plan(folder, tmp_path / "run.mcap")
    late = [i for i, pose in stack_steps(run, "b3", "b2") if pose != "p0-b2"]
    assert late, [s.label for s in run.plan.steps]      # b3 set on b2 after b2 has moved onto b1
    report = validate_geometry(scene_of_run(run)[0], run.plan)
    support = [f for f in report.failures if f.kind == "support"]
    assert [f.step for f in support] == late, report.render()
    # over b2's start (0.4, -0.2), at its top's height there (0.75) plus half of b3's 5 cm
    assert re.fullmatch(r"b3 is placed at \(0\.(39|40)\d, -0\.(19|20)\d, 0\.775\), on no surface or region "
                        r"of the scene where it is now", support[0].detail), support[0].detail


def test_taking_a_block_from_under_another_is_refused(stacked):
    """The plan with b3's move off b2 cut out: b2 is then picked with b3 still on it."""
    steps = list(stacked.plan.steps)
    first = stack_steps(stacked, "b3", "b2")[0][0]      # b3 set on b2 where b2 starts ...
    assert steps[first - 1].args[-1] == "p0-b2", [s.label for s in steps]
    pick_b2 = next(i for i, s in enumerate(steps, 1) if i > first and s.action == "pick" and s.args[0] == "b2")
    assert pick_b2 > first + 4                           # ... and moved off it before b2 is picked
    cut = steps[:first] + steps[pick_b2 - 2:]            # from the motion to b2's grasp on
    report = validate_geometry(scene_of_run(stacked)[0], replace(stacked.plan, steps=tuple(cut)))
    support = [f for f in report.failures if f.kind == "support"]
    assert support and support[0].step == first + 2, report.render()
    assert support[0].detail == "b3 stands on b2-top of b2, which the pick takes away"
