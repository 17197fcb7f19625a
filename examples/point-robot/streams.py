"""The streams of point-robot: a 10 x 10 room, a wall in the middle, straight-line motion.

A region is a box (x0, y0, x1, y1). The wall is the box (4.5, 0, 5.5, 6): the robot starts
at (1, 1), left of it, and must reach the goal box (8, 0, 10, 2), right of it, so every
plan goes over the wall's top through at least one sampled configuration.
"""
from __future__ import annotations

import math

OBSTACLES = ((4.5, 0.0, 5.5, 6.0),)

VALUES = {
    "q0": (1.0, 1.0),
    "room": (0.0, 0.0, 10.0, 10.0),
    "goal": (8.0, 0.0, 10.0, 2.0),
}


def _inside(point, box) -> bool:
    return box[0] <= point[0] <= box[2] and box[1] <= point[1] <= box[3]


def sample_conf(region, rng):
    """Configurations drawn uniformly in the region; one inside an obstacle is a failed attempt."""
    x0, y0, x1, y1 = region
    while True:
        q = (round(rng.uniform(x0, x1), 3), round(rng.uniform(y0, y1), 3))
        yield None if any(_inside(q, box) for box in OBSTACLES) else q


def test_free_path(q1, q2):
    return q1 != q2 and not any(_segment_hits_box(q1, q2, box) for box in OBSTACLES)


# A clipping test costs microseconds, a planner call that proposes one blocked segment tens of
# milliseconds: test every pair of configurations once they are real, so that the planner only
# ever sees the free segments among them (adaptive seed 0: 179 skeletons, 7.5 s -> 23, 0.7 s).
test_free_path.eager = True


def _segment_hits_box(p, q, box) -> bool:
    """Liang-Barsky clipping: does the segment p-q meet the box?"""
    t0, t1 = 0.0, 1.0
    dx, dy = q[0] - p[0], q[1] - p[1]
    for edge_p, edge_q in ((-dx, p[0] - box[0]), (dx, box[2] - p[0]), (-dy, p[1] - box[1]), (dy, box[3] - p[1])):
        if edge_p == 0:
            if edge_q < 0:
                return False
            continue
        t = edge_q / edge_p
        if edge_p < 0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 > t1:
            return False
    return True


def path_length(q1, q2):
    return math.dist(q1, q2)
