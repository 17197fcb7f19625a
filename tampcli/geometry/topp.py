"""Time-optimal timing along a path: TOPP-RA (Pham and Pham 2018, "A new approach to time-optimal
path parameterization based on reachability analysis").

The path is a clamped cubic spline q(s), s in [0, 1], through the waypoints (knots at their
cumulative joint-space length). Along it the motion is s(t); with x = s'^2 and u = s'' the joint
velocities are q'(s) sqrt(x) and the accelerations q'(s) u + q''(s) x, so on a grid s_0 .. s_N each
stage's limits are linear in (u, x):

    x <= (v_j / |q'_j(s_i)|)^2            -a_j <= q'_j(s_i) u + q''_j(s_i) x <= a_j

and a stage of constant u moves x_{i+1} = x_i + 2 (s_{i+1} - s_i) u. A stage's acceleration limits
hold at both of its ends (at s_{i+1} with x_{i+1}: the paper's interpolation scheme; limits at s_i
alone let a stage reach a speed the next must brake from at once). Backward from the end (x_N = 0,
at rest), the controllable set K_i is the interval of x from which some allowed u reaches K_{i+1};
forward from the start (x_0 = 0), each stage takes the largest u that stays controllable. Each set
is the projection onto x of a polygon in (u, x): every pair of a lower and an upper bound on u gives
one bound on x (`interval`). trajectory.best_timing checks the samples against the limits before it
keeps the timing.

The toppra library does the same with an LP solver per stage; importing it (scipy, matplotlib)
cost more than the timing of a whole plan's motions, so tamp has this one (docs/motion.md).
"""
from __future__ import annotations

import math

import numpy as np

EPS = 1e-12


class ClampedSpline:
    """The cubic spline through `points` at the knots, zero velocity at both ends: q(s), q'(s), q''(s)."""

    def __init__(self, knots, points):
        s, y = np.asarray(knots, float), np.asarray(points, float)
        h = np.diff(s)
        n = len(s)
        # the moments M (second derivatives at the knots): one tridiagonal system per joint
        system, rhs = np.zeros((n, n)), np.zeros_like(y)
        slope = np.diff(y, axis=0) / h[:, None]
        system[0, :2] = 2 * h[0], h[0]
        rhs[0] = 6 * slope[0]
        system[-1, -2:] = h[-1], 2 * h[-1]
        rhs[-1] = -6 * slope[-1]
        for k in range(1, n - 1):
            system[k, k - 1:k + 2] = h[k - 1], 2 * (h[k - 1] + h[k]), h[k]
            rhs[k] = 6 * (slope[k] - slope[k - 1])
        self.s, self.y, self.h, self.m = s, y, h, np.linalg.solve(system, rhs)

    def _segment(self, at):
        at = np.clip(np.asarray(at, float), self.s[0], self.s[-1])
        k = np.clip(np.searchsorted(self.s, at, side="right") - 1, 0, len(self.h) - 1)
        h = self.h[k][:, None]
        left, right = (self.s[k + 1][:, None] - at[:, None]), (at[:, None] - self.s[k][:, None])
        return k, h, left, right

    def __call__(self, at):
        k, h, left, right = self._segment(at)
        m0, m1, y0, y1 = self.m[k], self.m[k + 1], self.y[k], self.y[k + 1]
        return (m0 * left ** 3 + m1 * right ** 3) / (6 * h) + (y0 / h - m0 * h / 6) * left + (y1 / h - m1 * h / 6) * right

    def derivatives(self, at):
        """(q'(s), q''(s)) at each s."""
        k, h, left, right = self._segment(at)
        m0, m1, y0, y1 = self.m[k], self.m[k + 1], self.y[k], self.y[k + 1]
        first = (m1 * right ** 2 - m0 * left ** 2) / (2 * h) + (y1 - y0) / h - (m1 - m0) * h / 6
        return first, (m0 * left + m1 * right) / h


def interval(a, b, c):
    """[lo, hi] of x over the polygon {(u, x): a u + b x <= c}, or None if it is empty."""
    lo, hi = 0.0, math.inf
    only_x = np.abs(a) < EPS
    for bk, ck in zip(b[only_x], c[only_x]):
        if bk > EPS:
            hi = min(hi, ck / bk)
        elif bk < -EPS:
            lo = max(lo, ck / bk)
        elif ck < -1e-9:
            return None
    up, down = a > EPS, a < -EPS
    # u <= p + r x from each upper row, u >= p + r x from each lower row: every lower below every upper
    p_up, r_up = c[up] / a[up], -b[up] / a[up]
    p_down, r_down = c[down] / a[down], -b[down] / a[down]
    slope = r_down[:, None] - r_up[None, :]          # slope x <= room, for each (lower, upper) pair
    room = p_up[None, :] - p_down[:, None]
    rising, falling, flat = slope > EPS, slope < -EPS, np.abs(slope) <= EPS
    if np.any(room[flat] < -1e-9):
        return None
    if rising.any():
        hi = min(hi, float((room[rising] / slope[rising]).min()))
    if falling.any():
        lo = max(lo, float((room[falling] / slope[falling]).max()))
    return (lo, hi) if lo <= hi + 1e-9 else None


def stage_rows(first, second, step, a, x_max):
    """(a, b, c) rows of stage i's limits on (u, x): acceleration both ways at s_i, and at s_{i+1} with
    x + 2 step u there; speed; x >= 0. `first`, `second`: q' and q'' at s_i and s_{i+1}."""
    (f0, f1), (g0, g1) = first, second
    rows_a = np.concatenate([f0, -f0, f1 + 2 * step * g1, -(f1 + 2 * step * g1), [0.0, 0.0]])
    rows_b = np.concatenate([g0, -g0, g1, -g1, [1.0, -1.0]])
    rows_c = np.concatenate([a, a, a, a, [x_max, 0.0]])
    return rows_a, rows_b, rows_c


def parameterize(points, max_velocity, max_acceleration, grid_points: int):
    """(spline, grid s, x = s'^2 at the grid, duration) of the fastest motion along the spline through
    `points` from rest to rest within the limits at the grid points; None if there is none."""
    points = np.asarray(points, float)
    lengths = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
    spline = ClampedSpline(lengths / lengths[-1], points)
    s = np.linspace(0.0, 1.0, grid_points)
    first, second = spline.derivatives(s)
    v, a = np.asarray(max_velocity, float), np.asarray(max_acceleration, float)
    with np.errstate(divide="ignore"):
        x_max = np.min(np.where(np.abs(first) > EPS, (v / np.maximum(np.abs(first), EPS)) ** 2, np.inf), axis=1)
    x_max = np.minimum(x_max, 1e12)
    step = np.diff(s)
    rows = [stage_rows(first[i:i + 2], second[i:i + 2], step[i], a, x_max[i]) for i in range(grid_points - 1)]
    controllable = [None] * grid_points
    controllable[-1] = (0.0, 0.0)
    for i in range(grid_points - 2, -1, -1):          # backward: the sets
        lo, hi = controllable[i + 1]
        ra, rb, rc = rows[i]
        # lo <= x + 2 step u <= hi
        found = interval(np.r_[ra, 2 * step[i], -2 * step[i]], np.r_[rb, 1.0, -1.0], np.r_[rc, hi, -lo])
        if found is None:
            return None
        controllable[i] = found
    if controllable[0][0] > 1e-9:
        return None
    x = np.zeros(grid_points)
    for i in range(grid_points - 1):                  # forward: the largest u that stays controllable
        lo, hi = controllable[i + 1]
        ra, rb, rc = rows[i]
        ra, rc = np.r_[ra, 2 * step[i], -2 * step[i]], np.r_[rc - rb * x[i], hi - x[i], x[i] - lo]
        up, down = ra > EPS, ra < -EPS
        u = float((rc[up] / ra[up]).min())
        if down.any():
            u = max(u, float((rc[down] / ra[down]).max()))     # numerical slack: stay inside the set
        x[i + 1] = min(max(x[i] + 2 * step[i] * u, lo, 0.0), hi)
    speeds = np.sqrt(x)
    pace = speeds[:-1] + speeds[1:]
    if np.any(pace <= EPS):
        return None
    duration = float(np.sum(2 * step / pace))
    return spline, s, x, duration


def sample(spline, s, x, times):
    """The positions at `times` (from 0), constant u within each stage (s quadratic in t)."""
    step = np.diff(s)
    speeds = np.sqrt(x)
    stage_times = np.r_[0.0, np.cumsum(2 * step / (speeds[:-1] + speeds[1:]))]
    times = np.clip(np.asarray(times, float), 0.0, stage_times[-1])
    k = np.clip(np.searchsorted(stage_times, times, side="right") - 1, 0, len(step) - 1)
    tau = times - stage_times[k]
    u = (x[k + 1] - x[k]) / (2 * step[k])
    at = np.minimum(s[k] + speeds[k] * tau + 0.5 * u * tau ** 2, s[k + 1])
    return spline(at)
