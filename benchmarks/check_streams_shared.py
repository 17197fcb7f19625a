"""The shared PDDLStream domain and stream files, planned with stream code written here.

The files are upstream's (GPL, read in place, not copied); the code is ours, from the
instance descriptions in their READMEs. A benchmark check, not a test (it needs ../shared):

    .venv/bin/python -m pytest benchmarks/check_streams_shared.py
"""
from __future__ import annotations


import pytest

from shared_folder import shared_benchmarks
from tampcli import streams

SHARED = shared_benchmarks("pddlstream")

MOTION = '''
import math
from tampcli.streams import StreamProblem
OBSTACLE = (0.4, 0.4, 0.6, 0.6)
VALUES = {"env": (0.0, 0.0, 1.0, 1.0), "green": (0.6, 0.6, 1.0, 1.0), "q0": (0.0, 0.0)}
def problem():
    return StreamProblem(init=[("conf", "q0"), ("atconf", "q0"), ("region", "env"), ("region", "green")],
                         goal="(in green)", values=VALUES)
def sample_region(region, rng):
    while True:
        yield (round(rng.uniform(region[0], region[2]), 3), round(rng.uniform(region[1], region[3]), 3))
def connect(q1, q2):
    points = [(q1[0] + i / 50 * (q2[0] - q1[0]), q1[1] + i / 50 * (q2[1] - q1[1])) for i in range(51)]
    hits = any(OBSTACLE[0] <= x <= OBSTACLE[2] and OBSTACLE[1] <= y <= OBSTACLE[3] for x, y in points)
    return q1 != q2 and math.dist(q1, q2) <= 0.5 and not hits
def distance(q1, q2):
    return math.dist(q1, q2)
'''

DISCRETE = '''
from tampcli.streams import StreamProblem
VALUES = {"q100": (100, 100), "q0": (0, -1), "p0": (0, 0), "p1": (1, 0)}
def problem():
    return StreamProblem(init=[("canmove",), ("conf", "q100"), ("conf", "q0"), ("atconf", "q0"), ("handempty",),
                               ("block", "b0"), ("atpose", "b0", "p0"), ("block", "b1"), ("atpose", "b1", "p1"),
                               ("pose", "p0"), ("pose", "p1")], goal="(atpose b0 p1)", values=VALUES)
def sample_pose():
    for x in range(2, 9):
        yield (x, 0)
def inverse_kinematics(p):
    return p
def test_cfree(p1, p2):
    return p1 != p2
def distance(q1, q2):
    return abs(q1[0] - q2[0]) + abs(q1[1] - q2[1])
'''

FLUENT = '''
from tampcli.streams import StreamProblem
def problem():
    return StreamProblem(init=[("block", "b1"), ("block", "b2"), ("ontable", "b1"), ("ontable", "b2")],
                         goal="(and (clean b1) (cooked b1))")
def sample_pickable(block, fluents):
    return None if block != "b2" and ("ontable", "b2") in fluents else (0, 1)
def test_cleanable(block, fluents):
    return True
'''


@pytest.mark.parametrize("example, code", [("motion", MOTION), ("discrete-tamp", DISCRETE), ("fluent", FLUENT)])
@pytest.mark.parametrize("algorithm", ["focused", "adaptive"])
def test_shared_files_plan_with_our_code(tmp_path, example, code, algorithm):
    module = tmp_path / f"{example.replace('-', '_')}_streams.py"
    module.write_text(code)
    folder = SHARED / example
    task = streams.load_task(folder / "domain.pddl", None, folder / "stream.pddl", str(module))
    solution = streams.solve_task(task, algorithm=algorithm, seed=0, time_limit=30)
    assert solution.solved, solution.report()
    assert streams.validation.validate_plan(task, solution.plan).valid
    if example == "fluent":
        assert [s.label for s in solution.plan.steps][:2] == ["(pick b2 t1)", "(pick b1 t1)"]
