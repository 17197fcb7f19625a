"""Collision-free joint motions from OMPL (PyPI `ompl`, its 2.x nanobind bindings).

Every geometric planner the bindings expose can be chosen by its lower-case class name
(`rrtconnect`, `rrtstar`, `prm`, `bitstar`, ...; `motion_planners()` lists them). A query plans
in the world as the caller arranged it (obstacle poses, the held object attached): the
validity check is collision.py's compiled one, so the held object moves with the hand.

A query first tries the straight segment; most TAMP motions between nearby configurations need
nothing more. Otherwise the planner runs until its first exact solution (optimizing planners
too, unless `optimize`), the result is verified at our own resolution (paths.py, the one
`tamp validate` uses) and shortcut with segments checked the same way.

The trajectory optimisers (optimise/: `chomp`, `stomp`, `trajopt`) are motion planners too: as
the planner they start from the straight segment; as `smooth` they refine the sampling
planner's path, which is kept when the optimiser ends in collision. An optimiser that ends in
collision from the straight segment fails the query (the stream then yields nothing); a second
query between the same ends starts from the segment bent by smooth noise instead.

`planner` and `smooth` are planner expressions, `NAME` or `NAME(key=value, ...)`, over the
parameters each planner declares (`declared_parameters`, optimise/parameters.py).
"""
from __future__ import annotations

import math
import random
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from ..lang.errors import UsageError
from . import paths, upright
from .optimise import DESCRIPTIONS as OPTIMISERS
from .world import Conf, World

DESCRIPTIONS = {
    "rrtconnect": "bidirectional RRT (fast, not optimizing; the default)",
    "rrt": "rapidly-exploring random tree",
    "rrtstar": "asymptotically optimal RRT*",
    "informedrrtstar": "RRT* that samples the informed ellipsoid once a solution is known",
    "sorrtstar": "sorted informed RRT*",
    "prm": "probabilistic roadmap",
    "prmstar": "asymptotically optimal PRM*",
    "bitstar": "batch informed trees (asymptotically optimal)",
    "fmt": "fast marching tree (a fixed number of samples)",
    "bfmt": "bidirectional fast marching tree",
    "kpiece1": "kinematic planning by interior-exterior cell exploration",
    "bkpiece1": "bidirectional KPIECE",
    "lbkpiece1": "lazy bidirectional KPIECE",
    "aorrtc": "asymptotically optimal RRT-Connect",
}
# Planners the installed bindings expose but that cannot be used, with the reason.
BROKEN = {
    "aorrtc": "constructing it makes the interpreter crash at exit (ompl 2.0.1's bindings)",
}
DEFAULT_PLANNER = "rrtconnect"


def _ompl():
    try:
        from ompl import base, geometric, util
    except ImportError:
        from ..lang.errors import UnsupportedError
        raise UnsupportedError("motion planning needs OMPL's Python bindings: pip install 'tamp[robot]' "
                               "(or ompl>=2)") from None
    return base, geometric, util


def seed_ompl(seed: int) -> None:
    """OMPL's random seed, and its log quiet. OMPL's seed is the process's: it seeds the generator
    that hands each RNG made after it its own seed, and each planner's samplers are made at its
    first solve. So every planner set up seeds it again, and a run in a process that planned
    before (a test worker, a sweep's worker) draws what a fresh `tamp plan --seed` draws."""
    _, _, ou = _ompl()
    ou.setLogLevel(ou.LOG_NONE)     # seeding again logs "random number generation already started"
    ou.RNG.setSeed(seed % (2**32 - 1) + 1)   # OMPL ignores 0 (and keeps a seed from the clock)
    ou.setLogLevel(ou.LOG_ERROR)


def motion_planners() -> dict[str, str]:
    """Every geometric planner of the installed bindings and the optimisers: name -> one-line description."""
    ob, og, _ = _ompl()
    found = dict(OPTIMISERS)
    for attr in dir(og):
        cls = getattr(og, attr)
        name = attr.lower()
        if isinstance(cls, type) and issubclass(cls, ob.Planner) and cls is not ob.Planner and name not in BROKEN:
            found[name] = DESCRIPTIONS.get(name, f"OMPL's {attr}")
    return dict(sorted(found.items()))


def declared_parameters(name: str) -> dict:
    """The parameters a planner (or smoother) expression may set: an optimiser's own, its
    margin and waypoints, and every planner's time limit (optimise/parameters.py)."""
    from .optimise.parameters import OPTIMISER_MOTION, TIME
    if name not in OPTIMISERS:
        return {TIME.name: TIME}
    from .optimise import optimiser_class
    return {**optimiser_class(name).parameters(), **{p.name: p for p in OPTIMISER_MOTION}, TIME.name: TIME}


def planner_options(name: str) -> str:
    """A planner's parameters, their types, ranges and defaults, for `tamp planners`."""
    return ", ".join(p.describe() for p in declared_parameters(name).values())


def parse_motion_planner(text: str, flag: str = "--motion-planner") -> tuple[str, dict]:
    """`name` or `name(key=value, ...)` -> (name, typed arguments); a UsageError for an unknown
    planner, key or value."""
    from .optimise.parameters import parse_expression, typed_arguments
    name, arguments = parse_expression(text, flag)
    if flag == "--smooth" and name not in OPTIMISERS:
        raise UsageError(f"no trajectory optimiser {name!r} to smooth with; choose one of: {', '.join(OPTIMISERS)}")
    if name not in OPTIMISERS:
        planner_class(name)
    return name, typed_arguments(declared_parameters(name), name, arguments, flag)


def check_planner(name: str, smooth: str | None = None) -> None:
    """A usage error now for an unknown planner or smoother or a bad parameter, not at the first motion."""
    planner, _ = parse_motion_planner(name)
    if smooth is not None:
        parse_motion_planner(smooth, "--smooth")
    if smooth is not None and planner in OPTIMISERS:
        raise UsageError(f"--smooth refines a sampling planner's path; {name!r} is an optimiser already")


def planner_class(name: str):
    ob, og, _ = _ompl()
    by_name = {attr.lower(): getattr(og, attr) for attr in dir(og)}
    cls = by_name.get(name.lower())
    if name.lower() in BROKEN:
        raise UsageError(f"the motion planner {name!r} cannot be used: {BROKEN[name.lower()]}")
    if not (isinstance(cls, type) and issubclass(cls, ob.Planner)):
        import difflib
        known = list(motion_planners())
        close = difflib.get_close_matches(name.lower(), known, n=1)
        raise UsageError(f"no motion planner {name!r}" + (f" (did you mean {close[0]!r}?)" if close else "")
                         + f"; choose one of: {', '.join(known)}")
    return cls


@dataclass(frozen=True, slots=True)
class MotionSettings:
    planner: str = DEFAULT_PLANNER
    resolution: float = paths.DEFAULT_RESOLUTION   # rad between checked configurations
    time_limit: float = 2.0                         # seconds per query
    simplify: bool = True                           # shortcut the solution (paths.shortcut, cut_corners)
    corner_cuts: int = 15                           # random shortcuts tried inside the segments
    optimize: bool = False                          # let optimizing planners use the whole time limit
    smooth: str | None = None                       # an optimiser (optimise/) refining the planner's path
    waypoints: int = 32                             # an optimised trajectory's free configurations
    margin: float = 0.03                            # m: the clearance the optimisers aim for
    # m a carried object keeps from standing ones (collision.compile's clearance): the physics
    # replay's arm lags the plan by up to a few mm, and a graze within validation's 1 mm knocks
    # a standing cup over
    held_clearance: float = 0.005


@dataclass(frozen=True, slots=True)
class MotionQuery:
    """What one query did, for `make bench` and the run's statistics."""
    planner: str                  # "direct" when the straight segment was free
    seconds: float
    checks: int
    solved: bool
    status: str
    waypoints: int = 0
    optimisation: dict | None = None   # the optimiser's report (costs.Result.to_json) and its status


@dataclass
class MotionPlanner:
    world: World
    settings: MotionSettings = MotionSettings()
    seed: int = 0
    queries: list[MotionQuery] = field(default_factory=list)

    def __post_init__(self):
        from .optimise.parameters import MOTION_FIELDS
        self._optimiser = None
        self._failed_ends: set[tuple[Conf, Conf]] = set()
        check_planner(self.settings.planner, self.settings.smooth)
        name, arguments = parse_motion_planner(self.settings.planner)
        # the expression's query settings replace MotionSettings'; the rest are the method's own
        query = {MOTION_FIELDS[k]: arguments.pop(k) for k in list(arguments) if k in MOTION_FIELDS}
        self.settings = replace(self.settings, planner=name, **query)
        self._options = arguments
        self._smoother = None
        if self.settings.smooth is not None:
            smoother, smoothing = parse_motion_planner(self.settings.smooth, "--smooth")
            self._smoother = (smoother, {MOTION_FIELDS[k]: smoothing.pop(k) for k in list(smoothing)
                                         if k in MOTION_FIELDS}, smoothing)
        if name in OPTIMISERS:
            self._optimiser = name
            self._setup = None
            return
        self._ompl_setup()

    def _ompl_setup(self):
        ob, og, ou = _ompl()
        self._ob, self._og = ob, og
        seed_ompl(self.seed)
        # an optimiser's queries under a tilt bound fall back on the default sampling planner
        self._sampler = self.settings.planner.lower() if self._optimiser is None else DEFAULT_PLANNER
        self._cls = planner_class(self._sampler)
        n = len(self.world.joints)
        space = ob.RealVectorStateSpace(n)
        bounds = ob.RealVectorBounds(n)
        for i, j in enumerate(self.world.joints):
            bounds.setLow(i, j.lower)
            bounds.setHigh(i, j.upper)
        space.setBounds(bounds)
        self._space, self._bounds, self._n = space, bounds, n
        self._setup = og.SimpleSetup(space)
        si = self._setup.getSpaceInformation()
        si.setStateValidityCheckingResolution(self.settings.resolution / space.getMaximumExtent())
        self._si = si
        if not self.settings.optimize:
            objective = ob.PathLengthOptimizationObjective(si)
            objective.setCostThreshold(ob.Cost(math.inf))    # any solution is good enough: stop at the first
            self._setup.setOptimizationObjective(objective)
            self._objective = objective
        self._setup.setPlanner(self._cls(si))

    def _state(self, q: Sequence[float]):
        s = self._space.allocState()
        for i, v in enumerate(q):
            s[i] = v
        return s

    def plan(self, start: Sequence[float], goal: Sequence[float],
             resolution: float | None = None) -> tuple[Conf, ...] | None:
        """A collision-free path start -> goal in the world as it is now, or None; its segments
        checked at `resolution` (default: the settings'), the sampling planner's at the settings'.
        A held object with a keep_upright bound stays within it (upright.constrained).

        The world is left as it was. Start and goal must be within the joint limits."""
        w = self.world
        begin, checks0 = time.perf_counter(), w.checker.checks
        with w.saved():
            free = upright.constrained(w, w.checker.compile(clearance=self.settings.held_clearance))
            result = self._plan(free, tuple(start), tuple(goal), resolution or self.settings.resolution)
        path, planner, status, optimisation = result
        self.queries.append(MotionQuery(planner, time.perf_counter() - begin, w.checker.checks - checks0,
                                        path is not None, status, len(path) if path else 0, optimisation))
        return path

    def timed(self, path: Sequence[Conf], attachment=None, walk_kept: bool = False):
        """The path as a Trajectory, timed by the better of the trapezoid and toppra
        (trajectory.py), with the last query's planner and optimiser report (run files keep it);
        with `walk_kept`, None when the timed samples collide (`best_timing`)."""
        from .trajectory import best_timing
        w = self.world
        with w.saved():
            free = upright.constrained(w, w.checker.compile(clearance=self.settings.held_clearance))
            trajectory = best_timing(w, free, path, attachment, self.settings.resolution, walk_kept)
        if trajectory is None:
            return None
        last = self.queries[-1] if self.queries else None
        info = {"planner": last.planner if last else "given"}
        if last is not None and self._optimiser is not None and last.planner not in (self._optimiser, "direct"):
            info["instead_of"] = self._optimiser      # it failed under a keep_upright bound (_plan)
        if last is not None and last.optimisation is not None:
            info.update((k, v) for k, v in last.optimisation.items() if k != "status")
        info["timing"] = trajectory.motion["timing"]
        return replace(trajectory, motion=info)

    def _plan(self, free, start: Conf, goal: Conf, res: float):
        if not free(start):
            return None, "direct", "invalid start", None
        if not free(goal):
            return None, "direct", "invalid goal", None
        if paths.segment_free(free, start, goal, res):
            return ((start, goal) if start != goal else (start,)), "direct", "exact", None
        if self._optimiser is not None:
            result = self._optimise(self._optimiser, free, start, goal, None, {}, self._options)
            report = {**result.to_json(), "status": result.status}
            if not result.solved and upright.bound_of(self.world, self.world.attachment) is not None:
                # the optimisers' costs know nothing of a tilt bound: the sampling planner keeps it
                path, name, status = self._sample(free, start, goal, res)
                if path is not None:
                    return path, name, f"{status} ({self._optimiser} {result.status} under keep_upright)", None
            if not result.solved:
                self._failed_ends.add((start, goal))
                return None, self._optimiser, result.status, report
            return result.path, self._optimiser, "exact", report
        path, name, status = self._sample(free, start, goal, res)
        if path is None or self._smoother is None:
            return path, name, status, None
        smoother, query, options = self._smoother
        result = self._optimise(smoother, free, start, goal, path, query, options)
        if not result.solved:          # the sampled path stays: it is free
            return path, name, f"exact (not smoothed: {smoother} {result.status})", None
        return result.path, name, "exact", {**result.to_json(), "status": result.status}

    def _optimise(self, name: str, free, start: Conf, goal: Conf, initial, query: dict, options: dict):
        """One optimiser run from the straight segment (initial None) or from a path; `query`
        replaces MotionSettings' fields for it, `options` its own settings'."""
        import numpy as np

        from .optimise import make_optimiser
        from .optimise.costs import CostModel
        s = replace(self.settings, **query)
        model = CostModel(self.world, free, start, goal, s.waypoints, s.margin, resolution=s.resolution)
        attempt = len(self.queries)
        optimiser = make_optimiser(name, self.seed + attempt, **options)
        if initial is not None:
            initial = model.resample(initial)
        elif (start, goal) in self._failed_ends:   # the straight start failed before: bend it
            rng = np.random.default_rng(self.seed + attempt)
            chol = np.linalg.cholesky(model.A_inv)
            noise = chol @ rng.standard_normal((model.n, model.dof))
            initial = model.line() + 0.5 * noise / np.sqrt(np.max(np.diag(model.A_inv)))
        optimiser.setup(model, initial)
        try:
            return optimiser.solve(s.time_limit)
        finally:
            optimiser.clear()

    def _sample(self, free, start: Conf, goal: Conf, res: float):
        if self._setup is None:
            self._ompl_setup()
        n = self._n

        def valid(state) -> bool:
            return free([state[i] for i in range(n)])

        ss = self._setup
        ss.clear()
        ss.setStateValidityChecker(valid)
        ss.setStartAndGoalStates(self._state(start), self._state(goal))
        status = ss.solve(self.settings.time_limit)
        name = self._sampler
        kind = status.getStatus()
        if kind != self._ob.PlannerStatus.EXACT_SOLUTION:
            return None, name, status.asString().lower()
        solution = ss.getSolutionPath()
        path = [tuple(solution.getState(k)[i] for i in range(n)) for k in range(solution.getStateCount())]
        ss.setStateValidityChecker(_always_valid)      # the closure holds the world: do not keep it alive
        path[0], path[-1] = start, goal                # exactly the asked ends, not float copies
        if paths.first_collision(free, path, res) is not None:
            return None, name, "path failed verification"
        if self.settings.simplify:
            path = paths.shortcut(free, path, res)
            path = cut_corners(free, path, res, random.Random(self.seed + len(self.queries)),
                                self.settings.corner_cuts)
        return tuple(path), name, "exact"


def _always_valid(state) -> bool:
    return True


def cut_corners(free, path: list[Conf], res: float, rng: random.Random, tries: int) -> list[Conf]:
    """The path with random shortcuts between points inside its segments: the waypoint
    shortcut (paths.shortcut) keeps every corner of a sampling planner's zigzag, which the
    hand follows around the arm; a straight free segment from inside one segment to inside a
    later one removes the corners between."""
    for _ in range(tries):
        if len(path) < 3:
            break
        i, j = sorted(rng.sample(range(len(path) - 1), 2))
        u, v = rng.random(), rng.random()
        a = tuple(x + (y - x) * u for x, y in zip(path[i], path[i + 1]))
        b = tuple(x + (y - x) * v for x, y in zip(path[j], path[j + 1]))
        around = paths.path_length([a, *path[i + 1:j + 1], b])
        # a cut passes closer to the obstacles than the planner's segments (it is chosen for being
        # short): it is checked twice as finely, so the timed motion's samples do not graze them;
        # and the new piece as the path is walked at the resolution (the parts of the two segments
        # it leaves from and joins are sampled anew, at other points than before)
        if (math.dist(a, b) < around - 1e-6 and paths.segment_free(free, a, b, res / 2)
                and paths.first_collision(free, [path[i], a, b, path[j + 1]], res) is None):
            path = [*path[:i + 1], a, b, *path[j + 1:]]
    return path
