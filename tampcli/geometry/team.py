"""Several arms moving at once: their product state space, its validity check, their motion value.

A `TeamSpace` is the joint space of a team of arms (Worlds over one pybullet client): one
configuration is every arm's planning joints one after the other, in the team's order, so that a
sampling planner plans in it as in one arm's (a concatenated real vector space; OMPL measures
distance in it as in any other, so a path checked at a resolution has each arm within it too).

`TeamChecker` is its validity check: every arm set, what each holds carried along, one
collision detection, and the contacts judged by collision.py's rule for every arm at once: an
arm against the scene, against the other arms and what they hold, and against itself. Neither
arm may touch an object that stands free at any depth; the objects the arms hold are not
standing. (collision.py's one-arm check already sees the other arms as obstacles where they
stand; here they move too.)

A `TeamTrajectory` is the motion: one Trajectory per arm, on the same times, each with its robot
and what it carries. Run files keep it as `{"type": "team-motion", "trajectories": [...]}`.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

from . import paths
from .checks import Collision, Walked, timed_samples
from .collision import Contact, _rejected
from .trajectory import Trajectory, check_limits, time_optimal, time_parameterize
from .world import Conf, World

TEAM_MOTION = "team-motion"


@dataclass(frozen=True, slots=True)
class TeamTrajectory:
    parts: tuple[Trajectory, ...]        # one per robot, each with its `robot` and attachment, same times
    motion: dict | None = field(default=None, compare=False)    # how it was made (planner, timing)

    def __post_init__(self):
        if len(self.parts) < 2:
            raise ValueError("a team motion moves at least two robots")
        robots = [t.robot for t in self.parts]
        if None in robots or len(set(robots)) != len(robots):
            raise ValueError(f"a team motion names each robot it moves once, not {robots}")
        if any(t.times != self.parts[0].times for t in self.parts):
            raise ValueError("the robots of a team motion move on the same times")

    @property
    def robots(self) -> tuple[str, ...]:
        return tuple(t.robot for t in self.parts)

    @property
    def duration(self) -> float:
        return self.parts[0].duration

    def part(self, robot: str) -> Trajectory:
        return next(t for t in self.parts if t.robot == robot)

    def combined(self) -> Trajectory:
        """One Trajectory over every robot's joints (`<robot>/<joint>`), for walking the team's space."""
        names = tuple(f"{t.robot}/{n}" for t in self.parts for n in t.joint_names)
        rows = tuple(tuple(v for t in self.parts for v in t.positions[k]) for k in range(len(self.parts[0].times)))
        return Trajectory(names, rows, self.parts[0].times)

    def to_json(self) -> dict:
        out = {"type": TEAM_MOTION, "trajectories": [t.to_json() for t in self.parts]}
        if self.motion is not None:
            out["motion"] = self.motion
        return out

    @staticmethod
    def from_json(data: dict) -> TeamTrajectory:
        parts = data.get("trajectories")
        if not isinstance(parts, list):
            raise ValueError("a team motion's 'trajectories' is not a list")
        motion = data.get("motion")
        return TeamTrajectory(tuple(Trajectory.from_json(t) for t in parts), motion if isinstance(motion, dict) else None)


class TeamSpace:
    """The product of the arms' joint spaces: bounds, and a configuration split into each arm's."""

    def __init__(self, arms: Sequence[World]):
        if len({a.client for a in arms}) != 1 or len(arms) < 2:
            raise ValueError("a team is two or more arms of one world")
        self.arms = tuple(arms)
        self.sizes = tuple(len(a.joints) for a in arms)
        self.lower = tuple(v for a in arms for v in a.lower)
        self.upper = tuple(v for a in arms for v in a.upper)
        self.max_velocity = tuple(j.max_velocity for a in arms for j in a.joints)
        self.max_acceleration = tuple(j.max_acceleration for a in arms for j in a.joints)

    @property
    def dimension(self) -> int:
        return sum(self.sizes)

    @property
    def robots(self) -> tuple[str, ...]:
        return tuple(a.robot.name for a in self.arms)

    def join(self, confs: Sequence[Sequence[float]]) -> Conf:
        return tuple(float(v) for q in confs for v in q)

    def split(self, q: Sequence[float]) -> tuple[Conf, ...]:
        out, k = [], 0
        for n in self.sizes:
            out.append(tuple(q[k:k + n]))
            k += n
        return tuple(out)

    def within_limits(self, q: Sequence[float], tolerance: float = 1e-9) -> bool:
        return all(lo - tolerance <= v <= hi + tolerance for lo, v, hi in zip(self.lower, q, self.upper))

    def set_conf(self, q: Sequence[float]) -> None:
        for arm, part in zip(self.arms, self.split(q)):
            arm.set_conf(part)

    def timed(self, path: Sequence[Sequence[float]], free: Callable[[Sequence[float]], bool] | None = None,
              resolution: float = paths.DEFAULT_RESOLUTION) -> TeamTrajectory:
        """The path, timed as one arm's is (trajectory.py: every joint of every arm within its
        limits), as each arm's part: the trapezoid (every joint starts and stops together at each
        waypoint), or, given the team's check `free`, TOPP-RA's spline when it is shorter, within
        the limits and its samples free at `resolution` (as `best_timing`)."""
        names = [f"j{k}" for k in range(self.dimension)]
        whole = time_parameterize(path, names, self.max_velocity, self.max_acceleration)
        timing = "trapezoid"
        if free is not None and len(path) > 2:
            optimal = time_optimal(path, names, self.max_velocity, self.max_acceleration,
                                   shorter_than=whole.duration)
            if (optimal is not None and check_limits(optimal, self.max_velocity, self.max_acceleration) is None
                    and all(self.within_limits(q) for q in optimal.positions)
                    and paths.first_collision(free, optimal.positions, resolution) is None):
                whole, timing = optimal, "topp-ra"
        parts = []
        for k, arm in enumerate(self.arms):
            lo = sum(self.sizes[:k])
            rows = tuple(row[lo:lo + self.sizes[k]] for row in whole.positions)
            parts.append(Trajectory(arm.joint_names, rows, whole.times, arm.attachment, robot=arm.robot.name))
        return TeamTrajectory(tuple(parts), {"timing": timing})


class TeamChecker:
    """The validity check of a TeamSpace, for the world as it is now (what each arm holds, where
    the objects stand); see the module."""

    def __init__(self, space: TeamSpace):
        self.space = space
        self.checks = 0

    def _setting(self):
        arms = self.space.arms
        w = arms[0]
        robots = frozenset(a.robot_id for a in arms)
        held = {w.body_ids[a.attachment.body] for a in arms if a.attachment is not None}
        loose = frozenset(w.body_ids[n] for n in w.movable) - held
        return w, robots, loose

    def compile(self) -> Callable[[Sequence[float]], bool]:
        """conf -> free: every arm set (and its load carried), one detection, every contact judged."""
        w, robots, loose = self._setting()
        p, cid = w.p, w.client
        detect, contacts = p.performCollisionDetection, p.getContactPoints
        limit = -w.checker.tolerance
        set_conf, counter = self.space.set_conf, self

        def team_free(q) -> bool:
            counter.checks += 1
            set_conf(q)
            detect(physicsClientId=cid)
            for c in contacts(physicsClientId=cid):
                if any(_rejected(c, limit, rid, loose) for rid in robots):
                    return False
            return True
        return team_free

    def contacts(self, q: Sequence[float]) -> list[Contact]:
        """The contacts `compile` rejects at q, named ("left/panda_hand", "box"), deepest first."""
        w, robots, loose = self._setting()
        p, cid = w.p, w.client
        found = {}
        with w.saved():
            self.space.set_conf(q)
            p.performCollisionDetection(physicsClientId=cid)
            for c in p.getContactPoints(physicsClientId=cid):
                if any(_rejected(c, -w.checker.tolerance, rid, loose) for rid in robots):
                    key = (w.checker.name_of(c[1], c[3]), w.checker.name_of(c[2], c[4]))
                    if key not in found or -c[8] > found[key].depth:
                        found[key] = Contact(key[0], key[1], -c[8], tuple(c[5]))
        return sorted(found.values(), key=lambda c: -c.depth)


def team_of(world: World, robots: Sequence[str]) -> TeamSpace:
    return TeamSpace([world.arm(name) for name in robots])


def first_team_collision(world: World, motion: TeamTrajectory, resolution: float = paths.DEFAULT_RESOLUTION,
                         walked: Walked | None = None) -> Collision | None:
    """The first instant of the team motion, walked in the team's joint space at `resolution` (so
    every arm is within it between checked instants), at which the arms, carrying what their parts
    say, collide with anything or each other; None when free. The other robots stand where they
    are; the world is left as it was."""
    space = team_of(world, motion.robots)
    with world.saved():
        for arm in space.arms:
            arm.detach()
        for arm, part in zip(space.arms, motion.parts):
            if part.attachment is not None:
                arm.attach(part.attachment)
        checker = TeamChecker(space)
        free = checker.compile()
        for t, q in timed_samples(motion.combined(), resolution, walked):
            if not free(q):
                return Collision(t, q, tuple(checker.contacts(q)))
    return None


def with_loads(motion: TeamTrajectory, loads: dict) -> TeamTrajectory:
    """The motion with each robot carrying what `loads` (robot -> Attachment or None) says."""
    return replace(motion, parts=tuple(replace(t, attachment=loads.get(t.robot)) for t in motion.parts))
