"""Worlds shared by the geometry tests: built once per module, since a world costs ~0.2 s."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from scenes import panda_table


def _world(text: str):
    pytest.importorskip("pybullet", reason="robot worlds need pybullet (the robot extra)")
    from tampcli.geometry.scene_file import parse_scene
    from tampcli.geometry.world import World
    return World(parse_scene(text, "scene.json"))


@pytest.fixture(scope="module")
def world():
    w = _world(panda_table())
    yield w
    w.close()


@pytest.fixture(scope="module")
def wall_world():
    w = _world(panda_table(wall=True))
    yield w
    w.close()


@pytest.fixture
def make_world():
    made = []

    def make(text: str):
        made.append(_world(text))
        return made[-1]
    yield make
    for w in made:
        w.close()
