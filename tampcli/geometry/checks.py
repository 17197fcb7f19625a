"""Geometric tests over whole motions: a trajectory against the world or one object, reachability.

These are the stream tests' bodies (cfree trajectory/pose) and what `tamp validate` needs to
re-check a recorded trajectory: the first configuration in collision, with its time and the
bodies in contact. Every check walks the motion at a resolution (paths.py) and leaves the
world as it found it.
"""
from __future__ import annotations

import math
import random
from collections.abc import Iterator, Sequence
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


@dataclass(slots=True)
class Walked:
    """The configurations a walk handed out: the trajectories' own samples, and those between."""
    samples: int = 0
    interpolated: int = 0


def timed_samples(trajectory: Trajectory, resolution: float = paths.DEFAULT_RESOLUTION,
                  walked: Walked | None = None) -> Iterator[tuple[float, tuple]]:
    """(time, configuration) along the trajectory, at most `resolution` apart in joint space;
    `walked` counts each as it is handed out, so a walk stopped early counts what it took."""
    walked = Walked() if walked is None else walked
    pos, times = trajectory.positions, trajectory.times
    walked.samples += 1
    yield times[0], tuple(pos[0])
    for k in range(1, len(pos)):
        a, b, t0, t1 = pos[k - 1], pos[k], times[k - 1], times[k]
        steps = max(1, math.ceil(math.dist(a, b) / resolution))
        for i in range(1, steps + 1):
            u = i / steps
            if i == steps:
                walked.samples += 1
            else:
                walked.interpolated += 1
            yield t0 + (t1 - t0) * u, (tuple(b) if i == steps else tuple(x + (y - x) * u for x, y in zip(a, b)))


def first_collision(world: World, trajectory: Trajectory, resolution: float = paths.DEFAULT_RESOLUTION,
                    against: str | None = None, walked: Walked | None = None,
                    grasp: tuple[str, Sequence[float]] | None = None) -> Collision | None:
    """The first sample of the trajectory (its attachment carried) that collides, or None: the
    one swept-motion check, of the motion streams, the cfree trajectory/pose test and `tamp
    validate` alike, so that what planning accepted validation accepts.

    The world's objects stay where the caller put them; with `against`, only that body's
    contacts count (`CollisionChecker.compile`); `walked` counts the configurations checked.
    `grasp` is (the object the hand closes on or opens from, the grasp configuration): there, and
    only there, the hand may touch it."""
    with world.placed(attachment=trajectory.attachment, poses={}):
        free = world.checker.compile(against)
        touching, at = grasp if grasp is not None else (None, None)
        gripping = world.checker.compile(against, touching) if grasp is not None else None
        for t, q in timed_samples(trajectory, resolution, walked):
            if not free(q):
                if gripping is not None and _same(q, at) and gripping(q):
                    continue
                return Collision(t, q, tuple(world.checker.contacts(q, touching if _same(q, at) else None)))
    return None


def _same(q: Sequence[float], conf: Sequence[float] | None) -> bool:
    return conf is not None and all(abs(a - b) <= 1e-9 for a, b in zip(q, conf))


def trajectory_pose_free(world: World, trajectory: Trajectory, name: str, pose: Pose,
                         resolution: float = paths.DEFAULT_RESOLUTION, clearance: float = 0.0) -> bool:
    """cfree trajectory/pose: the arm (and what it carries) never overlaps `name` at `pose`;
    what it carries keeps `clearance` from it (the motion planner's margin, `compile`'s).

    `first_collision`'s walk against `name`, at the walked configurations where some link's (or
    the carried object's) bounding box comes near the object's: at the others pybullet finds
    no contact with it anyway. The boxes of a motion are computed once (`Sweep`)."""
    if trajectory.attachment is not None and trajectory.attachment.body == name:
        return True                   # the object being carried is not an obstacle to itself
    sweep = Sweep.of(world, trajectory, resolution)
    near = sweep.near(*bounding_box(world, name, pose))
    if not near:
        return True
    with world.placed(poses={name: pose}, attachment=trajectory.attachment, park_others=True):
        free = world.checker.compile(against=name, clearance=clearance)
        return all(free(sweep.confs[i]) for i in near)


SWEEP_MARGIN = 0.02           # m around every box: wider than any contact margin of pybullet's
SWEEPS_KEPT = 256             # motions whose boxes are kept (a cfree test asks about one motion many times)


class Sweep:
    """Where a motion passes: its walked configurations (`timed_samples`) and, at each, the
    bounding box of every robot link and of the carried object, `SWEEP_MARGIN` wider."""
    def __init__(self, world: World, trajectory: Trajectory, resolution: float):
        import numpy as np

        p, cid, rid = world.p, world.client, world.robot_id
        self.confs = [q for _, q in timed_samples(trajectory, resolution)]
        parts = [(rid, link) for link in sorted(world.link_names)]
        if trajectory.attachment is not None:
            held = world.body_ids[trajectory.attachment.body]
            parts += [(held, link) for link in range(-1, p.getNumJoints(held, physicsClientId=cid))]
        boxes = np.empty((len(self.confs), len(parts), 6), dtype=np.float32)    # 2 cm margins dwarf its rounding
        with world.placed(attachment=trajectory.attachment, poses={}):
            for i, q in enumerate(self.confs):
                world.set_conf(q)
                for k, (body, link) in enumerate(parts):
                    low, high = p.getAABB(body, link, physicsClientId=cid)
                    boxes[i, k] = (*low, *high)
        self.low, self.high = boxes[..., :3] - SWEEP_MARGIN, boxes[..., 3:] + SWEEP_MARGIN

    @classmethod
    def of(cls, world: World, trajectory: Trajectory, resolution: float) -> Sweep:
        """The motion's sweep, kept in the world: by value, since an approach makes its two ways anew."""
        kept, key = world.sweeps, (trajectory, resolution)
        found = kept.pop(key, None)
        if found is None:
            found = cls(world, trajectory, resolution)
            if len(kept) >= SWEEPS_KEPT:
                del kept[next(iter(kept))]        # the least recently asked about
        kept[key] = found
        return found

    def near(self, low, high) -> list[int]:
        """The walked configurations at which some box overlaps the box low..high, in order."""
        import numpy as np

        hit = np.all(self.low <= high, axis=-1) & np.all(self.high >= low, axis=-1)
        return np.flatnonzero(hit.any(axis=1)).tolist()


def bounding_box(world: World, name: str, pose: Pose) -> tuple[tuple, tuple]:
    """The bounding box of every link of `name` at `pose`."""
    p, cid, body = world.p, world.client, world.body_ids[name]
    was = world.pose(name)            # only this body moves: no snapshot of the whole world
    world.set_pose(name, pose)
    links = range(-1, p.getNumJoints(body, physicsClientId=cid))
    boxes = [p.getAABB(body, link, physicsClientId=cid) for link in links]
    world.set_pose(name, was)
    return (tuple(min(b[0][i] for b in boxes) for i in range(3)), tuple(max(b[1][i] for b in boxes) for i in range(3)))


def reachable(world: World, tool_pose: Pose, rng: random.Random | None = None, collision_free: bool = True,
              ik: InverseKinematics | None = None) -> bool:
    """Reachability: some verified IK solution puts the tool at the pose."""
    ik = ik or InverseKinematics(world)
    return ik.solve(tool_pose, rng or random.Random(0), collision_free=collision_free) is not None


def boxes_apart(a: tuple[tuple, tuple], b: tuple[tuple, tuple], margin: float = SWEEP_MARGIN) -> bool:
    """Whether two bounding boxes (low, high) are more than `margin` apart along some axis."""
    return any(a[0][i] > b[1][i] + margin or b[0][i] > a[1][i] + margin for i in range(3))
