"""The toppra library's TOPP-RA on the clamped spline tamp's own (geometry/topp.py) times: the
reference that tests/geometry/test_topp.py checks against and benchmarks/bench_timing.py races.
toppra is a dev dependency, imported here only."""
import logging

import numpy as np


def toppra_trajectory(points, velocity, acceleration, grid: int):
    """toppra's time-optimal trajectory through `points` (waypoints by joint) under symmetric
    joint velocity and acceleration limits, on `grid` stages; None if it finds none."""
    import toppra

    logging.getLogger("toppra").setLevel(logging.ERROR)
    lengths = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
    spline = toppra.SplineInterpolator(lengths / lengths[-1], points, bc_type="clamped")
    v, a = np.asarray(velocity), np.asarray(acceleration)
    constraints = [toppra.constraint.JointVelocityConstraint(np.column_stack([-v, v])),
                   toppra.constraint.JointAccelerationConstraint(np.column_stack([-a, a]))]
    return toppra.algorithm.TOPPRA(constraints, spline, gridpoints=np.linspace(0, 1, grid),
                                   parametrizer="ParametrizeConstAccel").compute_trajectory(0.0, 0.0)
