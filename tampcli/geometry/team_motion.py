"""Motion planning for several arms at once, in their product joint space (team.py's TeamSpace).

    planner = TeamMotionPlanner(space, settings, seed)
    planner.setup(free, start, goal)     # free: TeamChecker(space).compile(), the world arranged
    status = planner.solve(time_limit)   # "exact" (path found), or OMPL's status in words
    path = planner.path                  # team configurations, start to goal
    planner.clear()

As for one arm (motion.py): the straight segment first, else OMPL's sampling planner chosen by
name (an optimiser's name falls back on the default, rrtconnect) in a real vector space of every
arm's joints, the solution verified at the resolution and shortcut. The arms are checked
against each other at every configuration, so paths where each arm alone is free but the two
meet are not returned. No I/O.
"""
from __future__ import annotations

import math
import random
from collections.abc import Callable, Sequence

from . import paths
from . import motion
from .motion import (
    DEFAULT_PLANNER,
    OPTIMISERS,
    MotionSettings,
    cut_corners,
    parse_motion_planner,
    planner_class,
    seed_ompl,
)
from .team import TeamSpace
from .world import Conf


class TeamMotionPlanner:
    def __init__(self, space: TeamSpace, settings: MotionSettings = MotionSettings(), seed: int = 0):
        self.space, self.settings, self.seed = space, settings, seed
        self.path: tuple[Conf, ...] | None = None
        self.planner = "direct"             # what found the last path
        self.queries = 0
        self._free = self._start = self._goal = None
        ob, og, _ = motion._ompl()      # through the module: a test may stand in for the bindings
        seed_ompl(seed)
        name, _ = parse_motion_planner(settings.planner)
        self._planner_name = DEFAULT_PLANNER if name in OPTIMISERS else name
        n = space.dimension
        vector = ob.RealVectorStateSpace(n)
        bounds = ob.RealVectorBounds(n)
        for i, (lo, hi) in enumerate(zip(space.lower, space.upper)):
            bounds.setLow(i, lo)
            bounds.setHigh(i, hi)
        vector.setBounds(bounds)
        self._ob, self._vector, self._bounds = ob, vector, bounds
        self._setup = og.SimpleSetup(vector)
        si = self._setup.getSpaceInformation()
        si.setStateValidityCheckingResolution(settings.resolution / vector.getMaximumExtent())
        objective = ob.PathLengthOptimizationObjective(si)
        objective.setCostThreshold(ob.Cost(math.inf))      # the first solution is good enough
        self._setup.setOptimizationObjective(objective)
        self._objective = objective
        self._setup.setPlanner(planner_class(self._planner_name)(si))

    def setup(self, free: Callable[[Sequence[float]], bool], start: Sequence[float], goal: Sequence[float]) -> None:
        """The query: team configurations start and goal, in the world `free` checks."""
        self.clear()
        self._free, self._start, self._goal = free, tuple(start), tuple(goal)

    def solve(self, time_limit: float) -> str:
        """Plan for at most `time_limit` seconds; "exact" when `path` holds a free path."""
        free, start, goal, res = self._free, self._start, self._goal, self.settings.resolution
        self.queries += 1
        if free is None:
            raise ValueError("setup() first")
        for end, what in ((start, "start"), (goal, "goal")):
            if not self.space.within_limits(end):
                return f"the {what} is outside the joint limits"
            if not free(end):
                return f"invalid {what}"
        if paths.segment_free(free, start, goal, res):
            self.path, self.planner = ((start, goal) if start != goal else (start,)), "direct"
            return "exact"
        n = self.space.dimension

        def valid(state) -> bool:
            return free([state[i] for i in range(n)])

        ss = self._setup
        ss.setStateValidityChecker(valid)
        ss.setStartAndGoalStates(self._state(start), self._state(goal))
        try:
            status = ss.solve(time_limit)
            if status.getStatus() != self._ob.PlannerStatus.EXACT_SOLUTION:
                return status.asString().lower()
            solution = ss.getSolutionPath()
            found = [tuple(solution.getState(k)[i] for i in range(n)) for k in range(solution.getStateCount())]
        finally:
            ss.setStateValidityChecker(_always_valid)     # the closure holds the world
        found[0], found[-1] = start, goal
        if paths.first_collision(free, found, res) is not None:
            return "path failed verification"
        if self.settings.simplify:
            found = paths.shortcut(free, found, res)
            found = cut_corners(free, found, res, random.Random(self.seed + self.queries), self.settings.corner_cuts)
        self.path, self.planner = tuple(found), self._planner_name
        return "exact"

    def clear(self) -> None:
        self._setup.clear()
        self.path, self.planner = None, "direct"
        self._free = None

    def _state(self, q: Sequence[float]):
        s = self._vector.allocState()
        for i, v in enumerate(q):
            s[i] = v
        return s


def _always_valid(state) -> bool:
    return True
