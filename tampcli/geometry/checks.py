"""Geometric tests over whole motions: a trajectory against the world or one object, reachability.

These are the stream tests' bodies (cfree trajectory/pose) and what `tamp validate` needs to
re-check a recorded trajectory: the first configuration in collision, with its time and the
bodies in contact. Every check walks the motion at a resolution (paths.py) and leaves the
world as it found it.
"""
from __future__ import annotations

import math
import random
from collections.abc import Iterator
from dataclasses import dataclass

from . import paths
from .collision import Contact
from .ik import InverseKinematics
from .poses import Pose
from .trajectory import Trajectory
from .world import World


@dataclass(frozen=True, slots=True)
class Collision:
    time: float                   # seconds from the trajectory's start
    conf: tuple[float, ...]
    contacts: tuple[Contact, ...]

    def __str__(self) -> str:
        what = "; ".join(str(c) for c in self.contacts) or "in collision"
        return f"at t = {self.time:.3f} s: {what}"


def timed_samples(trajectory: Trajectory, resolution: float = paths.DEFAULT_RESOLUTION) -> Iterator[tuple[float, tuple]]:
    """(time, configuration) along the trajectory, at most `resolution` apart in joint space."""
    pos, times = trajectory.positions, trajectory.times
    yield times[0], tuple(pos[0])
    for k in range(1, len(pos)):
        a, b, t0, t1 = pos[k - 1], pos[k], times[k - 1], times[k]
        steps = max(1, math.ceil(math.dist(a, b) / resolution))
        for i in range(1, steps + 1):
            u = i / steps
            yield t0 + (t1 - t0) * u, (tuple(b) if i == steps else tuple(x + (y - x) * u for x, y in zip(a, b)))


def first_collision(world: World, trajectory: Trajectory,
                    resolution: float = paths.DEFAULT_RESOLUTION) -> Collision | None:
    """The first sample of the trajectory (its attachment carried) that collides, or None.

    The world's objects stay where the caller put them."""
    with world.placed(attachment=trajectory.attachment, poses={}):
        free = world.checker.compile()
        for t, q in timed_samples(trajectory, resolution):
            if not free(q):
                return Collision(t, q, tuple(world.checker.contacts(q)))
    return None


def trajectory_pose_free(world: World, trajectory: Trajectory, name: str, pose: Pose,
                         resolution: float = paths.DEFAULT_RESOLUTION) -> bool:
    """cfree trajectory/pose: the arm (and what it carries) never overlaps `name` at `pose`."""
    if trajectory.attachment is not None and trajectory.attachment.body == name:
        return True                   # the object being carried is not an obstacle to itself
    p, w = world.p, world
    tolerance = world.checker.tolerance
    with world.placed(poses={name: pose}, attachment=trajectory.attachment):
        other, cid, rid = w.body_ids[name], w.client, w.robot_id
        held = w.body_ids[trajectory.attachment.body] if trajectory.attachment else None
        closest = p.getClosestPoints
        for _, q in timed_samples(trajectory, resolution):
            w.set_conf(q)
            if any(c[8] < -tolerance for c in closest(rid, other, 0.0, physicsClientId=cid)):
                return False
            if held is not None and any(c[8] < -tolerance for c in closest(held, other, 0.0, physicsClientId=cid)):
                return False
    return True


def reachable(world: World, tool_pose: Pose, rng: random.Random | None = None, collision_free: bool = True,
              ik: InverseKinematics | None = None) -> bool:
    """Reachability: some verified IK solution puts the tool at the pose."""
    ik = ik or InverseKinematics(world)
    return ik.solve(tool_pose, rng or random.Random(0), collision_free=collision_free) is not None
