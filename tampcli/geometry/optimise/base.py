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
        if not solved:
            status = f"still in collision after {iterations} iterations" + (f" ({status})" if status else "")
        return self.model.result(self.name, x, solved, status or "converged", iterations,
                                 time.perf_counter() - begin, time.process_time() - cpu)

    def total(self, x: np.ndarray) -> float:
        """The objective every method reports (the model's terms summed)."""
        return sum(self.model.terms(x).values())

    def _run(self, deadline: float) -> tuple[np.ndarray | None, int, str]:
        raise NotImplementedError
