"""The incremental algorithm when its plan uses one motion placeholder in two states.

On examples/kitchen seed 15 the first plan over real values carries the cup from q46 to q34
twice, with the plate moved in between; the motion sampled for the first carry does not hold
in the second state. That step's motion is sampled again in its own state (here the motion
planner finds the same path, now certified in both states); before, the plan failed its check
and the complexity level went up (2.5x the stream calls).
"""
from __future__ import annotations

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from streams_helpers import example_files
from tampcli import streams
from tampcli.commands.stream_plan import configure_geometry
from tampcli.validate.geometry import validate_geometry


def test_incremental_samples_a_reused_motion_again_in_its_second_state():
    task = streams.load_task(*example_files("kitchen"))
    configure_geometry(task, {}, 15)
    geometry = task.code.module.GEOMETRY
    try:
        solution = streams.solve_task(task, algorithm="incremental", seed=15, time_limit=120)
        assert solution.solved, solution.status
        assert solution.statistics["complexity_limit"] == 3          # the first skeleton's level
        assert [r.outcome for r in solution.skeletons] == ["solved"]
        carries = [s.args[:3] for s in solution.plan.steps if s.action == "move-holding"]
        assert len(set(carries)) < len(carries), carries        # the same carry twice: the case at hand
        assert validate_geometry(geometry.scene, solution.plan).valid
    finally:
        geometry.close()
