"""The adaptive algorithm's balance between sampling and planning on a robot task whose closure
grows with the product of the values sampled (examples/handover-direct: every pair of arm
configurations is a motion instance).

When the closure's growth counted as planning time, each search entitled the next round to
as much sampling as it had taken, which grew the closure further: seed 0 sampled past 150
values in three searches and ran out of time. Counted as sampling's (the values cause it),
the run plans again after a few samples and solves with a few dozen.
"""
from __future__ import annotations

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from streams_helpers import example_files
from tampcli import streams
from tampcli.commands.stream_plan import configure_geometry
from tampcli.validate.geometry import validate_geometry


def test_adaptive_solves_handover_direct_without_sampling_ahead_of_its_searches():
    task = streams.load_task(*example_files("handover-direct"))
    configure_geometry(task, {}, 0)
    geometry = task.code.module.GEOMETRY
    try:
        # the cap on samples, not the clock, is what the old balance ran into
        solution = streams.solve_task(task, algorithm="adaptive", seed=0, max_samples=80, time_limit=120)
        assert solution.solved, solution.status
        assert validate_geometry(geometry.scene, solution.plan).valid
    finally:
        geometry.close()
