"""Regressions of the stream algorithms on robot examples, one fixed seed each.

* adaptive on examples/handover-direct: its balance between sampling and planning, on a task
  whose closure grows with the product of the values sampled (every pair of arm
  configurations is a motion instance). When the closure's growth counted as planning time,
  each search entitled the next round to as much sampling as it had taken, which grew the
  closure further: seed 0 sampled past 150 values in three searches and ran out of time.
  Counted as sampling's (the values cause it), the run plans again after a few samples.
* incremental on examples/kitchen seed 15: the first plan over real values carries the cup
  from q46 to q34 twice, with the plate moved in between, so the motion sampled for the first
  carry does not hold in the second state. That step's motion is sampled again in its own
  state (here the motion planner finds the same path, now certified in both states); before,
  the plan failed its check and the complexity level went up (2.5x the stream calls).
"""
from __future__ import annotations

import contextlib

import pytest

pytest.importorskip("pybullet", reason="robot examples need the robot extra: pip install 'tamp[robot]'")
pytest.importorskip("ompl", reason="robot examples need the robot extra: pip install 'tamp[robot]'")

from streams_helpers import example_files
from tampcli import streams
from tampcli.commands.stream_plan import configure_geometry
from tampcli.validate.geometry import validate_geometry


@contextlib.contextmanager
def robot_task(name: str, seed: int):
    """(task, its geometric streams), seeded as `tamp plan --seed` seeds them; closed afterwards."""
    task = streams.load_task(*example_files(name))
    configure_geometry(task, {}, seed)
    geometry = task.code.module.GEOMETRY
    try:
        yield task, geometry
    finally:
        geometry.close()


def test_adaptive_solves_handover_direct_without_sampling_ahead_of_its_searches():
    with robot_task("handover-direct", 0) as (task, geometry):
        # the cap on samples, not the clock, is what the old balance ran into (past 150); it
        # solves with 23-31 (the balance weighs measured CPU times: the machine moves them a little)
        solution = streams.solve_task(task, algorithm="adaptive", seed=0, max_samples=120, time_limit=120)
        assert solution.solved, solution.status
        assert validate_geometry(geometry.scene, solution.plan).valid


def test_adaptive_weighs_the_searches_work_not_the_time_the_machine_held_them_up(monkeypatch):
    # a loaded machine (CI's workers) holds a search up: weighed in wall time, the wait bought
    # as much sampling, which grew the closure, which made the next search longer (250-300
    # samples with such pauses, against 24); a pause of 0.4 s before every search stands in for it
    import time

    from tampcli.streams import engine

    find = engine.Run._find_skeleton

    def held_up(self, *args, **kwargs):
        time.sleep(0.4)
        return find(self, *args, **kwargs)

    monkeypatch.setattr(engine.Run, "_find_skeleton", held_up)
    with robot_task("handover-direct", 0) as (task, geometry):
        solution = streams.solve_task(task, algorithm="adaptive", seed=0, max_samples=60, time_limit=120)
        assert solution.solved, solution.status
        assert validate_geometry(geometry.scene, solution.plan).valid


def test_adaptive_pays_for_a_samples_closure_before_it_buys_the_next(monkeypatch):
    # one search that took 1 s more CPU time (a collection of a large heap, another thread)
    # bought 38 samples before the next search, whose closure then took 7 s; that search bought
    # as much again, and the run ran out of time with 172-215 samples (24 without it). Each
    # sample's closure growth is now counted as it is made
    import time

    from tampcli.streams import engine

    find, searches = engine.Run._find_skeleton, []

    def busy_once(self, *args, **kwargs):
        searches.append(1)
        if len(searches) == 1:
            start = time.process_time()
            while time.process_time() - start < 1.0:
                pass
        return find(self, *args, **kwargs)

    monkeypatch.setattr(engine.Run, "_find_skeleton", busy_once)
    with robot_task("handover-direct", 0) as (task, geometry):
        solution = streams.solve_task(task, algorithm="adaptive", seed=0, max_samples=60, time_limit=120)
        assert solution.solved, solution.status
        assert validate_geometry(geometry.scene, solution.plan).valid


def test_incremental_solves_kitchen_seed_15_with_its_first_skeleton():
    # its first plan used to carry the cup from q46 to q34 twice, the plate moved in between, and
    # fail its check (the motion was made for the first state only); test_streams_algorithms's
    # two-trips test is the case itself, a motion needed in two states
    with robot_task("kitchen", 15) as (task, geometry):
        solution = streams.solve_task(task, algorithm="incremental", seed=15, time_limit=120)
        assert solution.solved, solution.status
        assert solution.statistics["complexity_limit"] == 3          # the first skeleton's level
        assert [r.outcome for r in solution.skeletons] == ["solved"]
        assert validate_geometry(geometry.scene, solution.plan).valid
