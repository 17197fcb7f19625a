"""CHOMP (Ratliff et al., 2009): covariant gradient descent on smoothness plus obstacle cost.

Each iteration takes the gradient of the whole objective (the smoothness term's A x + b, the
obstacle term's hinge slopes through the link Jacobians, the joint-limit term) and steps along
A^-1 times it: the metric A spreads a push at one waypoint smoothly over its neighbours, so the
update keeps the trajectory smooth instead of denting it. The step is the gradient's times
`rate`, scaled down as a whole when a joint would move more than `max_step`, then clipped to
the joint limits. It stops when no waypoint is within the margin and the objective has stopped
falling, or after `iterations`. Every `refresh` steps (and before it stops) the distances are
asked of every obstacle, in between only of the pairs that were near then (costs.py); by
default every step (docs/motion.md says what asking less often gains and costs).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .base import Optimiser


@dataclass(frozen=True, slots=True)
class ChompSettings:
    iterations: int = 200          # gradient steps at most
    rate: float = 0.5              # the fraction of the preconditioned gradient taken per step
    max_step: float = 0.1          # rad: no joint of any waypoint moves more in one step
    tolerance: float = 1e-4        # relative fall of the objective that counts as converged
    refresh: int = 1               # steps between full distance queries (in between, the near pairs)
    distance: str = "spheres"      # obstacle distances: spheres (spheres.py) or exact (pybullet)


STALL_CHECKS = 25                  # iterations between the checker's verdicts at stalls (spheres)


class CHOMP(Optimiser):
    name = "chomp"
    Settings = ChompSettings
    ranges = {"iterations": (1, 100000), "rate": (0.0, 1.0, True), "max_step": (0.0, math.pi, True),
              "tolerance": (0.0, 1.0), "refresh": (1, 1000)}

    def _run(self, deadline: float):
        m, s = self.model, self.settings
        x = self.initial.copy()
        previous = None
        asked = 0                          # the iteration the checker was last asked at a stall
        for iteration in range(1, s.iterations + 1):
            refreshed = (iteration - 1) % s.refresh == 0
            obstacle, obstacle_gradient = m.obstacle(x, refreshed)
            limits, limits_gradient = m.limits(x)
            total = m.smoothness(x) + obstacle + limits
            stalled = previous is not None and previous - total <= s.tolerance * max(total, 1e-9)
            if stalled and obstacle == 0.0:
                if not refreshed:          # converged on the near pairs: ask every obstacle before stopping
                    obstacle, obstacle_gradient = m.obstacle(x, True)
                    total = m.smoothness(x) + obstacle + limits
                if obstacle == 0.0:
                    self.history.append(total)
                    return x, iteration - 1, "converged"
            elif stalled and m.distance == "spheres" and iteration >= asked + STALL_CHECKS:
                # the spheres stand out of the links, so near the fixed ends their cost may never
                # reach 0: at a stall pybullet says whether the waypoints keep the margin and the
                # checker whether the path is free
                asked = iteration
                if m.margin_clear(x) and m.collision_free(x):
                    self.history.append(total)
                    return x, iteration - 1, "converged"
            self.history.append(total)
            previous = total
            if time.perf_counter() > deadline:
                return x, iteration - 1, "time limit"
            gradient = m.smoothness_gradient(x) + obstacle_gradient + limits_gradient
            step = s.rate * (m.A_inv @ gradient)
            largest = float(np.max(np.abs(step)))
            if largest > s.max_step:
                step *= s.max_step / largest
            x = m.clip(x - step)
        return x, s.iterations, "iteration budget spent"
