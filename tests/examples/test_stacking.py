"""examples/stacking through the command line: planned, validated and replayed with physics.

Each seed must give a tower that stands: b2 on b1's top where b1 is, b3 on b2's top where b2
ended, and in the physics replay every block comes to rest where the plan put it.
"""
from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from cli_support import invoke_tamp as tamp

from tampcli import exitcodes
from tampcli.geometry.execution import execution
from tampcli.geometry.placements import half_height, surface_at
from tampcli.record import read_run
from tampcli.record.robot import scene_of_run
from tampcli.replay.simulation import simulate

STACKING = Path(__file__).resolve().parents[2] / "examples" / "stacking"


@pytest.mark.parametrize("seed", [0, 1])
def test_three_blocks_are_stacked_and_the_tower_stands(tmp_path, seed):
    run_path = tmp_path / "run.mcap"
    code, out = tamp("plan", STACKING / "domain.pddl", STACKING / "problem.pddl", "-q", "--seed", seed,
                     "--time-limit", "60", "-o", run_path)
    assert code == exitcodes.SUCCESS, out
    code, out = tamp("validate", run_path)
    assert code == exitcodes.SUCCESS and "geometry:" in out, out

    run = read_run(run_path)
    steps = run.plan.steps
    labels = [s.label for s in steps]
    assert "b1" not in [s.args[0] for s in steps if s.action == "pick"]
    first_b3 = next(i for i, s in enumerate(steps) if s.action == "pick" and s.args[0] == "b3")
    last_b2 = max(i for i, s in enumerate(steps) if s.action == "stack" and s.args[0] == "b2")
    last_b3 = max(i for i, s in enumerate(steps) if s.action == "stack" and s.args[0] == "b3")
    assert first_b3 < last_b2, labels                    # b3 comes off b1 before b2 goes on it
    # b3 goes onto b2's top where b2 then stands, the pose b2's stack gave it
    assert last_b2 < last_b3 and steps[last_b3].args[-3:] == ("b2-top", "b2", steps[last_b2].args[1]), labels

    code, out = tamp("replay", run_path)
    assert code == exitcodes.SUCCESS and "the plan works physically" in out, out

    # the same simulation, looked at closer: each block rests upright on the top of the block under
    # it, its centre over that top (held by friction, a block may shift a few mm in the hand)
    scene = scene_of_run(run)[0]
    sim = simulate(scene, execution(run.plan))
    assert not sim.failed, sim.summary()
    final = sim.final_poses
    for obj, top, support in (("b2", "b1-top", "b1"), ("b3", "b2-top", "b2")):
        surface = surface_at(scene, scene.place(top), final[support])
        lx, ly, lz = (surface.pose.inverse() * final[obj]).position
        assert abs(lx) < surface.size[0] / 2 and abs(ly) < surface.size[1] / 2, (obj, final[obj])
        assert abs(lz - half_height(scene.body(obj))) < 0.002, (obj, final[obj])
    assert all(o.offset < 0.01 and o.tilt < 0.02 for o in sim.objects), [(o.name, o.offset) for o in sim.objects]
