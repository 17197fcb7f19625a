"""The generated rearrangement family (examples/rearrange), planned as its README says.

Plain `tamp plan DOMAIN PROBLEM` (a robot task of three objects or more gets seq-sat-ff unasked), then `tamp
validate` on the run file: a returned plan is one the geometric validator accepts (issue 26's
soundness target), for several scenes and seeds.
"""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from cli_support import invoke_tamp

from tampcli import exitcodes

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "rearrange"))
import generate  # noqa: E402

TIME_LIMIT = "120"          # a safety net: these scenes solve in seconds


@pytest.mark.parametrize("n, seed", [(3, 0), (3, 1), (4, 2)])
def test_a_plain_plan_of_a_generated_scene_validates(tmp_path, n, seed):
    folder = generate.write(tmp_path / "scene", *generate.rearrange(n, 3, seed))
    run = tmp_path / "run.mcap"
    code, out = invoke_tamp("plan", folder / "domain.pddl", folder / "problem.pddl", "-o", run, "--seed", seed,
                            "--time-limit", TIME_LIMIT)
    assert code == exitcodes.SUCCESS, out
    assert "planner seq-sat-ff" in out
    code, out = invoke_tamp("validate", run)
    assert code == exitcodes.SUCCESS, out
    assert "geometry:" in out and ": ok" in out


def test_a_box_that_starts_in_its_goal_region_is_left_where_it_stands(tmp_path):
    # the problem does not say where a box stands: the region test (test-supported) finds that
    # b1's goal holds from the start
    scene, problem = generate.rearrange(3, 3, 1, stay=1)
    assert scene == generate.rearrange(3, 3, 1)[0] and "(supported" not in problem
    folder = generate.write(tmp_path / "scene", scene, problem)
    run = tmp_path / "run.mcap"
    code, out = invoke_tamp("plan", folder / "domain.pddl", folder / "problem.pddl", "-o", run, "--seed", 1,
                            "--time-limit", TIME_LIMIT, "-q")
    assert code == exitcodes.SUCCESS, out
    steps = [line for line in out.splitlines() if line.startswith("(")]
    assert steps and not any(" b1 " in line for line in steps)
    code, out = invoke_tamp("validate", run)
    assert code == exitcodes.SUCCESS, out


def test_when_every_box_starts_in_its_goal_region_the_plan_is_empty(tmp_path):
    folder = generate.write(tmp_path / "scene", *generate.rearrange(3, 3, 0, stay=3))
    code, out = invoke_tamp("plan", folder / "domain.pddl", folder / "problem.pddl", "--time-limit", TIME_LIMIT,
                            "--json")
    assert code == exitcodes.SUCCESS, out
    assert '"length": 0' in out


def test_a_walk_checks_each_configuration_alike_whichever_way_it_runs():
    # The approach of a place found in (n = 4, seed 14): b3 carried down passes 0.1 mm from b2
    # (within the 1 mm tolerance). pybullet carries contact points over from one detection to the
    # next, and walked downwards a stale point read as 4.6 mm deep: validate rejected the plan
    # that planning, walking the same path upwards, had accepted. The verdicts must not depend on
    # what was checked before.
    import json

    from tampcli.geometry.checks import first_collision, timed_samples
    from tampcli.geometry.scene_file import parse_scene
    from tampcli.geometry.streams import GeometricStreams

    scene, _ = generate.rearrange(4, 3, 14)
    geo = GeometricStreams(parse_scene(json.dumps(scene), "scene.json"))
    try:
        data = json.loads((Path(__file__).parent / "data" / "place-approach-n4-s14.json").read_text())
        approach, w, obstacle = geo.from_json(data["approach"]), geo.world, data["obstacle"]
        pose = w.pose(obstacle)
        carried_down, _ = approach.executed(holding=True)
        confs = [q for _, q in timed_samples(carried_down, 0.02)]
        with w.placed(poses={obstacle: pose}, attachment=carried_down.attachment, park_others=True):
            free = w.checker.compile(against=obstacle)
            downwards = [free(q) for q in confs]
            upwards = [free(q) for q in reversed(confs)][::-1]
            alone = []
            for q in confs:
                free(confs[0])
                alone.append(free(q))
        assert downwards == upwards == alone == [True] * len(confs)
        with w.placed(poses={obstacle: pose}, park_others=True):
            assert first_collision(w, carried_down, 0.02, grasp=approach.touching) is None
        assert geo.test_cfree_traj_pose(approach, obstacle, pose)
    finally:
        geo.close()
