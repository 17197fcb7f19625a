"""Scene texts the geometry tests (and benchmarks/bench_geometry.py) build worlds from.

A Panda on a table, a box and a cylinder in front of it, a counter to its left, and a thin wall
between the two objects, so that going from one to the other needs a planned motion.
"""
from __future__ import annotations

import json

PANDA_TABLE = {
    "version": 1,
    "name": "panda-table",
    "robot": {"urdf": "franka_panda/panda.urdf", "base": [0, 0, 0.7]},
    "fixed": [
        {"name": "table", "box": [1.2, 1.4, 0.7], "pose": [0.3, 0, 0.35]},
        {"name": "counter", "box": [0.4, 0.4, 0.8], "pose": [-0.1, 0.75, 0.4]},
    ],
    "movable": [
        {"name": "box", "box": [0.05, 0.05, 0.1], "mass": 0.2, "pose": [0.5, 0.2, 0.75]},
        {"name": "cup", "cylinder": {"radius": 0.03, "height": 0.1}, "pose": [0.5, -0.2, 0.75]},
    ],
    "surfaces": [{"name": "table"}, {"name": "counter"}],
    "regions": [{"name": "corner", "surface": "table", "center": [0.35, -0.45], "size": [0.3, 0.3]}],
}

WALL = {"name": "wall", "box": [0.3, 0.02, 0.35], "pose": [0.5, 0, 0.875]}
# Hand down on either side of the wall: the straight joint-space line sweeps through it.
LEFT = (0.3, 0.35, 0.0, -2.1, 0.0, 2.45, 0.8)
RIGHT = (-0.3, 0.35, 0.0, -2.1, 0.0, 2.45, 0.8)


def panda_table(wall: bool = False, **robot) -> str:
    scene = json.loads(json.dumps(PANDA_TABLE))
    scene["robot"].update(robot)
    if wall:
        scene["fixed"].append(WALL)
    return json.dumps(scene, indent=2)


# Only joint 1 plans, between two walls standing left and right of the arm: the start faces
# forward, the goal faces backward, and turning either way the hand meets a wall.
CAGED = {
    "robot": {"urdf": "franka_panda/panda.urdf", "joints": ["panda_joint1"], "start": [0.0],
              "self_collision": False},
    "fixed": [
        {"name": "left", "box": [0.1, 0.05, 1.5], "pose": [0, 0.6, 0.75]},
        {"name": "right", "box": [0.1, 0.05, 1.5], "pose": [0, -0.6, 0.75]},
    ],
}
