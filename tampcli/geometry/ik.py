"""Inverse kinematics: pybullet's damped least squares from several seeds, every answer verified.

pybullet's solver starts from the arm's current configuration and may stop short, leave the
joint limits or land in a collision, so a solution is only returned after it is clipped to the
limits, checked by forward kinematics (the tool within `POSITION_TOLERANCE` and
`ANGLE_TOLERANCE` of the target) and, unless asked otherwise, found collision-free.

The seeds after the given ones are drawn around a configuration to stay near (the given seed,
else the start), each wider than the one before, rather than anywhere within the limits: the
solver lands near its seed, and answers in one arm posture make motions between them short
where a random seed's elbow-flipped answer sends the hand around the arm. A caller asking for
another answer than the start's gets seeds from anywhere (answers near the start would be
near-copies of the first, failing as it did), the nearer of two first.
"""
from __future__ import annotations

import math
import random
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

from .poses import Pose
from .world import Conf, World

POSITION_TOLERANCE = 5e-4     # m
ANGLE_TOLERANCE = 5e-3        # rad


@dataclass(frozen=True, slots=True)
class IkSettings:
    seeds: int = 12               # starting configurations tried: the given one, the start, then random
    spread: float | None = 0.25   # rad: the first random seed's spread about the configuration to stay
                                  # near, growing by as much per seed; None: uniform within the limits
    candidates: int = 2           # answers found before the nearest to that configuration is given
    refinements: int = 4          # solver restarts from its own last answer, per seed
    iterations: int = 100         # pybullet's maxNumIterations per call
    residual: float = 1e-6        # pybullet's residualThreshold


class InverseKinematics:
    def __init__(self, world: World, settings: IkSettings = IkSettings()):
        self.world, self.settings = world, settings
        p = world.p
        # pybullet takes and returns one value per non-fixed joint, fingers included, in index order.
        dofs = [j for j in sorted(world.link_names) if j >= 0 and world.joint_info_raw(j)[2] != p.JOINT_FIXED]
        self._dof_of = [dofs.index(j.index) for j in world.joints]
        lower, upper = [], []
        for j in dofs:
            info = world.joint_info_raw(j)
            lo, hi = (info[8], info[9]) if info[8] <= info[9] else (-3.1416, 3.1416)
            lower.append(lo)
            upper.append(hi)
        for joint, k in zip(world.joints, self._dof_of):
            lower[k], upper[k] = joint.lower, joint.upper
        self._lower, self._upper = lower, upper
        self._ranges = [hi - lo for lo, hi in zip(lower, upper)]
        # The fingers' entries: where the world holds them (open); the arm's are set per seed.
        self._rest = [p.getJointState(world.robot_id, j, physicsClientId=world.client)[0] for j in dofs]
        self._link_of_tool = world.tool.inverse()

    def _attempt(self, link_target: Pose, seed: Sequence[float]) -> Conf | None:
        """One seed: solve, clip, verify by FK; None if the tool does not reach the target.

        The first call uses pybullet's null-space solver, which is pulled towards the seed and
        inside the limits but stops millimetres short; the refinements use the plain solver,
        which converges to micrometres from there.
        """
        w, p, s = self.world, self.world.p, self.settings
        rest = list(self._rest)
        for k, v in zip(self._dof_of, seed):
            rest[k] = v
        w.set_conf(seed)
        limits = {"lowerLimits": self._lower, "upperLimits": self._upper, "jointRanges": self._ranges,
                  "restPoses": rest}
        for attempt in range(s.refinements):
            solution = p.calculateInverseKinematics(
                w.robot_id, w.ee_link, link_target.position, link_target.orientation,
                maxNumIterations=s.iterations, residualThreshold=s.residual, physicsClientId=w.client,
                **(limits if attempt == 0 else {}))
            q = tuple(min(max(solution[k], j.lower), j.upper) for k, j in zip(self._dof_of, w.joints))
            w.set_conf(q)
            reached = w.link_pose(w.ee_link)
            dpos, dang = reached.distance(link_target)
            if dpos <= POSITION_TOLERANCE and dang <= ANGLE_TOLERANCE:
                return q
        return None

    def seeds(self, rng: random.Random, first: Sequence[float] | None = None,
              include_start: bool = True, prefer: Sequence[float] | None = None) -> Iterator[Conf]:
        w = self.world
        if prefer is not None:
            yield tuple(prefer)
        if first is not None:
            yield tuple(first)
        if include_start:
            yield w.start_conf
        spread, near = self.settings.spread, tuple(first) if first is not None else w.start_conf
        if first is None and not include_start:
            spread = None         # the caller wants another answer than the start's: look anywhere
        k = 0
        while True:
            k += 1
            if spread is None:
                yield tuple(rng.uniform(j.lower, j.upper) for j in w.joints)
            else:
                yield tuple(_near(rng, v, spread * k, j.lower, j.upper) for v, j in zip(near, w.joints))

    def solutions(self, tool_pose: Pose, rng: random.Random, seed: Sequence[float] | None = None,
                  collision_free: bool = True, limit: int | None = None,
                  include_start: bool = True, touching: str | None = None,
                  prefer: Sequence[float] | None = None) -> Iterator[Conf]:
        """Verified configurations placing the tool at `tool_pose`, one per successful seed;
        without a given seed, in batches of `candidates`, each nearest to the start first.
        `prefer`, a configuration to stay near: tried as the first seed, and the batches nearest
        to it first (the other seeds are drawn as without it: about a far configuration they
        would find less).

        The world's objects and held object are as the caller set them; the arm is put back after
        each solution. `limit` caps the seeds tried (default: the settings' `seeds`). The start
        configuration is the first seed unless `include_start` is false (a caller asking for
        another solution: from the start it would find the same one again). `touching` is the
        object the tool closes on there: the collision check lets the hand touch it.
        """
        w = self.world
        link_target = tool_pose * self._link_of_tool
        tries = limit if limit is not None else self.settings.seeds
        near = tuple(prefer) if prefer is not None else tuple(seed) if seed is not None else w.start_conf
        # from a given seed the first answer is near it already; otherwise the nearest of a few
        batch = 1 if seed is not None else self.settings.candidates
        free: Callable | None = None
        found: list[Conf] = []
        for _, start in zip(range(tries), self.seeds(rng, seed, include_start, prefer)):
            with w.saved():
                q = self._attempt(link_target, start)
                if q is not None and collision_free:
                    free = free or w.checker.compile(touching=touching)
                    q = q if free(q) else None
            if q is not None:
                found.append(q)
            if len(found) >= batch:
                found.sort(key=lambda c: math.dist(c, near))
                yield from found
                found = []
        yield from sorted(found, key=lambda c: math.dist(c, near))

    def solve(self, tool_pose: Pose, rng: random.Random, seed: Sequence[float] | None = None,
              collision_free: bool = True, limit: int | None = None, touching: str | None = None) -> Conf | None:
        """The first verified configuration, or None after every seed failed."""
        return next(self.solutions(tool_pose, rng, seed, collision_free, limit, touching=touching), None)


def _near(rng: random.Random, value: float, spread: float, lower: float, upper: float) -> float:
    """A joint value about `value`; a draw past the limits is redrawn anywhere within them (not
    clipped: seeds piled on a limit would find the same answers)."""
    x = rng.gauss(value, spread)
    return x if lower <= x <= upper else rng.uniform(lower, upper)
