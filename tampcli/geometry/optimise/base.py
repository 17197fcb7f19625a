"""What the three optimisers share: OMPL's planner shape (setup, solve(time), clear) over a cost model.

`setup(model, initial)` takes the query's cost model (costs.py) and the trajectory to start from
(the straight line when none is given, or a sampled path resampled to the model's waypoints);
`solve(time_limit)` runs until the method converges, its iteration budget is spent or the time
is up, and returns a `Result`: solved when the final path is free at the checker's resolution.
If that check finds the arm against itself, the method runs on (twice at most) from where it
stopped with that link pair measured. Every method's `distance` setting says how its obstacle
costs are measured (costs.CostModel.use_distance): on spheres fitted to the arm or exactly; a run
on the spheres that ends in collision runs on once on the exact distances.
Nothing is printed or written: a failure is a `Result` that says so.
"""
from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import fields

import numpy as np

from .costs import DISTANCES, CostModel, Result


REPAIR_STEPS = 8               # pushes out to the floor at most
REPAIR_SAMPLING = 0.02         # rad between the samples along a segment the floor is checked at
REPAIR_OVERSHOOT = 0.002       # m past the floor each push aims at: the linearised distance falls short
REPAIR_MAX_STEP = 0.1          # rad: no joint of any waypoint moves more in one push
REPAIR_HALVINGS = 3            # a push that collides is halved so often before the repair stops


class Optimiser:
    name = ""
    Settings = None            # each method's dataclass of parameters

    def __init__(self, settings=None):
        self.settings = settings if settings is not None else self.Settings()
        self.model: CostModel | None = None
        self.initial: np.ndarray | None = None
        self.history: list[float] = []        # the total cost after each iteration

    ranges: dict = {}          # parameter -> (low, high) or (low, high, low_open): each method's
    choices = {"distance": DISTANCES}    # a word parameter -> its values

    @classmethod
    def parameters(cls) -> dict:
        """Parameter name -> its declaration (type, range or choices, default), for `tamp planners`
        and the planner expressions (parameters.py)."""
        from .parameters import Parameter
        out = {}
        for f in fields(cls.Settings):
            if isinstance(f.default, str):
                out[f.name] = Parameter(f.name, str, f.default, choices=cls.choices[f.name])
                continue
            low, high, *rest = cls.ranges.get(f.name, (-math.inf, math.inf))
            out[f.name] = Parameter(f.name, type(f.default), f.default, low, high, bool(rest and rest[0]))
        return out

    def setup(self, model: CostModel, initial: Sequence[Sequence[float]] | np.ndarray | None = None):
        self.model = model
        self.initial = model.line() if initial is None else model.clip(np.array(initial, float))
        self.history = []
        self._measured = set(model.self_pairs)
        model.use_distance(getattr(self.settings, "distance", "exact"))

    def clear(self):
        self.model, self.initial, self.history = None, None, []

    def solve(self, time_limit: float) -> Result:
        if self.model is None:
            raise RuntimeError(f"{self.name}: solve() before setup()")
        begin, cpu = time.perf_counter(), time.process_time()
        deadline = begin + time_limit
        x, iterations, status = self._run(deadline)
        solved = x is not None and self.model.collision_free(x)
        for _ in range(2):         # the check found the arm against itself: go on with that pair measured
            if solved or x is None or not self.model.self_pairs - self._measured or time.perf_counter() > deadline:
                break
            self._measured = set(self.model.self_pairs)
            self.initial = x
            x, more, status = self._run(deadline)
            iterations += more
            solved = self.model.collision_free(x)
        if not solved and x is not None and self.model.distance == "spheres" and time.perf_counter() < deadline:
            # the spheres' costs ended in a collision they do not see as pybullet does: run on
            # from there on pybullet's distances
            self.model.use_distance("exact")
            self.initial = x
            x, more, status = self._run(deadline)
            iterations += more
            solved = self.model.collision_free(x)
        if solved:
            x = self._repair(x, deadline)
        else:
            status = f"still in collision after {iterations} iterations" + (f" ({status})" if status else "")
        return self.model.result(self.name, x, solved, status or "converged", iterations,
                                 time.perf_counter() - begin, time.process_time() - cpu)

    def total(self, x: np.ndarray) -> float:
        """The objective every method reports (the model's terms summed)."""
        return sum(self.model.terms(x).values())

    def _repair(self, x: np.ndarray, deadline: float) -> np.ndarray:
        """The free result pushed, where it falls below the model's floor (costs.floors), out to the
        floor: each shortfall's Newton step along its contact normal, shared by its segment's ends and
        spread over the neighbours by A^-1 (each column scaled to peak at 1), halved while the
        path it gives collides. The methods measure their costs at the waypoints (CHOMP, STOMP)
        or on spheres that stand out of the links, so a segment may cut nearer than any
        waypoint, most often where the hand leaves a grasp or a placement."""
        m = self.model
        spread = m.A_inv / np.max(m.A_inv, axis=0, keepdims=True)
        for _ in range(REPAIR_STEPS):
            short = m.shortfalls(x, REPAIR_SAMPLING)
            if not short or time.perf_counter() > deadline:
                break
            push = np.zeros_like(x)
            for i, u, below, contact in short:
                g = contact.gradient
                shares = [(k, w) for k, w in ((i - 1, 1.0 - u), (i, u)) if 0 <= k < m.n and w > 0]
                norm = sum(w * w for _, w in shares) * float(g @ g)
                for k, w in shares:
                    push[k] += w * (below + REPAIR_OVERSHOOT) * g / max(norm, 1e-12)
            step = spread @ push
            largest = float(np.max(np.abs(step)))
            if largest > REPAIR_MAX_STEP:
                step *= REPAIR_MAX_STEP / largest
            for _ in range(REPAIR_HALVINGS + 1):     # a push into another obstacle: half of it
                candidate = m.clip(x + step)
                if m.collision_free(candidate):
                    break
                step = step / 2
            else:
                break
            x = candidate
        return x

    def _run(self, deadline: float) -> tuple[np.ndarray | None, int, str]:
        raise NotImplementedError
