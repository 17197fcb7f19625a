"""STOMP (Kalakrishnan et al., 2011): stochastic trajectory optimisation, no gradients.

Each iteration draws `rollouts` noisy copies of the trajectory, the noise sampled from
N(0, A^-1) (smooth: A is the smoothness metric, so the samples bend the whole trajectory rather
than jitter single waypoints), scaled to `noise` rad at most and shrinking by `decay` per
iteration. Every rollout is scored per waypoint (its obstacle cost, its local squared velocity
and acceleration, its joint-limit excursion), all rollouts in one batched distance computation
(costs.py); at each waypoint the rollouts are weighted by exp(-h * normalised cost) and their
noise averaged with those weights. The update is that average smoothed by M (A^-1 with each
column scaled to peak at 1/N). The best trajectory seen is kept, and an update that does not
replace it is dropped: the next rollouts start from the best again (elitism), so a bad draw
costs one iteration instead of leading the search away from the best (docs/performance.md).

Smoothing a free path, the rollouts' cost differences are small and barely straighten it; the
control cost (the smoothness, a known quadratic) then adds its own exact step along A^-1 times
its gradient, towards its minimum, the straight line: `control` of the way, or half of it, a
quarter, an eighth, the largest that still gives a better trajectory (backtracking, all four
scored in one distance computation). A fixed fraction either stalled against the obstacles the
straight line crosses or barely smoothed (docs/performance.md, "Session 15").

The exact collision check judges each better update only until one is free; after that the
cost model steers, and when the search stops the checker is asked for the newest best (by
bisection back to the last free one if that collides). If the newest collided, the search goes
on from the free one with every better update checked (the check has meanwhile added the
self-collision pairs it found to the costs). The noise comes from a numpy generator seeded with
`seed`: one seed, one result.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .base import Optimiser

CONTROL_HALVINGS = 3               # the control step tries `control`, and half of it so often


@dataclass(frozen=True, slots=True)
class StompSettings:
    iterations: int = 80           # updates at most
    rollouts: int = 8              # noisy trajectories per update
    noise: float = 0.35            # rad: the largest standard deviation of a waypoint's noise
    decay: float = 0.96            # the noise shrinks by this factor per iteration
    sensitivity: float = 10.0      # h: how sharply low-cost rollouts win
    patience: int = 5              # iterations without a better trajectory before it stops (3x before the first)
    control: float = 0.8           # the largest fraction of the way to the smoothness optimum an update takes
    clearance_budget: float = 0.05  # how much more obstacle cost a free best may take for smoothness
    seed: int = 0
    distance: str = "spheres"      # obstacle distances: spheres (spheres.py) or exact (pybullet)


class STOMP(Optimiser):
    name = "stomp"
    Settings = StompSettings
    ranges = {"iterations": (1, 100000), "rollouts": (2, 1000), "noise": (0.0, math.pi, True),
              "decay": (0.0, 1.0, True), "sensitivity": (0.0, 1000.0, True), "patience": (1, 100000),
              "control": (0.0, 1.0), "clearance_budget": (0.0, math.inf), "seed": (0, 2 ** 32 - 1)}

    def _run(self, deadline: float):
        m, s = self.model, self.settings
        rng = np.random.default_rng(s.seed)
        covariance = m.A_inv
        chol = np.linalg.cholesky(covariance)
        scale = s.noise / np.sqrt(np.max(np.diag(covariance)))
        smoother = covariance / (np.max(covariance, axis=0, keepdims=True) * m.n)
        theta = self.initial.copy()
        cost, obstacle = (float(v[0]) for v in self._scored(theta[None]))
        best = (theta, cost, obstacle)     # a trajectory, its cost, its obstacle term
        free = best if m.collision_free(theta) else None   # the newest best the checker has passed
        unchecked = []                     # the bests since `free`, oldest first
        started_free, careful, start = free is not None, False, best
        self.history.append(cost)
        stale = 0

        def improves(cost, obstacle):
            # smoothing a free path, the best is replaced only by one hardly nearer the obstacles:
            # the control step must not buy smoothness with clearance
            return cost < best[1] and (not started_free or obstacle <= best[2] + s.clearance_budget)

        for iteration in range(1, s.iterations + 1):
            if time.perf_counter() > deadline:
                return self._newest_free(best, free, unchecked)[0], iteration - 1, "time limit"
            sigma = scale * s.decay ** iteration
            noise = chol @ rng.standard_normal((s.rollouts, *theta.shape)) * sigma             # (K, N, d)
            # smoothing a free path, the rollouts ask only the pairs near theta (costs.py)
            costs = self._per_waypoint(m.clip(theta + noise), not started_free)   # (K, N)
            low, high = costs.min(axis=0), costs.max(axis=0)
            weights = np.exp(-s.sensitivity * (costs - low) / np.maximum(high - low, 1e-12))
            weights /= weights.sum(axis=0)
            delta = np.einsum("kn,knd->nd", weights, noise)
            if started_free:
                # the control cost is a known quadratic: its share of the update is taken exactly,
                # along A^-1 times its gradient (towards its minimum), rather than estimated from
                # the rollouts, and as far as it still gives a better trajectory (backtracking from
                # `control` of the way); from a colliding start the rollouts alone free it
                pull = m.A_inv @ m.smoothness_gradient(theta)
                fractions = s.control * 0.5 ** np.arange(CONTROL_HALVINGS + 1)
                tried = m.clip(theta + smoother @ delta - fractions[:, None, None] * pull)
                totals, obstacles = self._scored(tried)
                pick = next((i for i in range(len(tried)) if improves(totals[i], obstacles[i])), len(tried) - 1)
                theta, cost, obstacle = tried[pick], float(totals[pick]), float(obstacles[pick])
            else:
                theta = m.clip(theta + smoother @ delta)
                cost, obstacle = (float(v[0]) for v in self._scored(theta[None]))
            self.history.append(cost)
            candidate = (theta, cost, obstacle)
            better = improves(cost, obstacle)
            if better and free is not None and not careful:
                # once a best is free the cost model steers and the checker is asked when the
                # search stops (most often the newest best passes it)
                unchecked.append(candidate)
            elif better:               # the checker judges it: a colliding one replaces only a colliding best
                if m.collision_free(theta):
                    free = candidate
                better = free is None or free is candidate
            if better:
                best, stale = candidate, 0
                continue
            stale += 1
            theta = best[0]            # the update did not improve: the next rollouts start from the best
            # while nothing has beaten the start (the early noise is the largest) it waits longer
            if free is not None and stale >= s.patience * (3 if best is start else 1):
                newest = self._newest_free(best, free, unchecked)
                if careful or newest is best:
                    return newest[0], iteration, "converged"
                # the newest best collides where the costs saw none (often a self-collision pair,
                # which the check has now added to them): go on from the newest free best, the
                # checker judging every better update
                best = free = newest
                theta, unchecked, careful, stale = newest[0], [], True, 0
        return self._newest_free(best, free, unchecked)[0], s.iterations, "iteration budget spent"

    def _newest_free(self, best, free, unchecked):
        """The newest best the checker passes: the newest unchecked one, else by bisection between
        `free` and it (each best descends from those before it, so past one that collides the later
        ones mostly do too); when none was free, the last best (solve() reports it in collision)."""
        if free is None:
            return best
        passed, failed = -1, len(unchecked)      # unchecked[passed] is free (-1: `free`), unchecked[failed] not
        while failed - passed > 1:
            middle = failed - 1 if failed == len(unchecked) else (passed + failed) // 2
            if self.model.collision_free(unchecked[middle][0]):
                passed = middle
            else:
                failed = middle
        return unchecked[passed] if passed >= 0 else free

    def _scored(self, xs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each trajectory's (F, N, d) total cost and obstacle term (F,), as the model's terms sum
        them, the distances measured together (every obstacle asked: the rollouts' near pairs)."""
        m = self.model
        obstacle = m.weights.obstacle * np.sum(m.obstacle_per_waypoint(xs), axis=-1)
        smoothness = np.array([m.smoothness(x) for x in xs])
        return smoothness + obstacle + np.array([m.limits(x)[0] for x in xs]), obstacle

    def _per_waypoint(self, rollouts: np.ndarray, refresh: bool) -> np.ndarray:
        """Each rollout's (K, N, d) cost per waypoint (K, N)."""
        m = self.model
        over = np.maximum(rollouts - m.upper, 0.0) + np.maximum(m.lower - rollouts, 0.0)
        return (m.weights.obstacle * m.obstacle_per_waypoint(rollouts, refresh)
                + m.smoothness_per_waypoint(rollouts)
                + m.weights.limits * np.sum(over * over, axis=-1))
