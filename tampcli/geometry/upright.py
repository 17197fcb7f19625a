"""Keeping carried objects upright: a movable object's `keep_upright` bound (docs/scene-format.md).

An object's tilt is the angle between its up axis and the world's vertical, its up axis being
the one that is vertical at its scene pose (its z axis when it stands upright, as every
placement leaves it). The motion planner's validity check refuses a configuration that tilts
the held object beyond its bound (`constrained`); the IK stream and `tamp validate` walk a
carrying motion at the samples `checks.first_collision` walks (`first_tilt`), so that what
planning kept validation keeps.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from . import paths
from .poses import Pose, Vec3, quat_conjugate, quat_rotate

UP: Vec3 = (0.0, 0.0, 1.0)


@dataclass(frozen=True, slots=True)
class Tilt:
    time: float                   # seconds from the trajectory's start
    angle: float                  # rad
    bound: float                  # rad: the object's keep_upright


def up_axis(scene_pose: Pose) -> Vec3:
    """The object's up axis in its own frame: the world's vertical at its scene pose."""
    return quat_rotate(quat_conjugate(scene_pose.orientation), UP)


def tilt_of(orientation, up: Vec3) -> float:
    """The angle (rad) between an object's up axis, turned by `orientation`, and the vertical."""
    return math.acos(max(-1.0, min(1.0, quat_rotate(orientation, up)[2])))


def bound_of(world, attachment) -> float | None:
    """The held object's keep_upright bound (rad), or None when it has none (or nothing is held)."""
    if attachment is None:
        return None
    return world.scene.body(attachment.body).keep_upright


def hanging_up(world, attachment) -> Vec3:
    """The held object's up axis in the end-effector link's frame."""
    up = up_axis(world.scene.body(attachment.body).pose)
    return quat_rotate(attachment.object_in_link.orientation, up)


def constrained(world, free: Callable[[Sequence[float]], bool]) -> Callable[[Sequence[float]], bool]:
    """`free` (a validity check of the world as it is now), also refusing a configuration that
    tilts the held object beyond its bound; `free` itself when no bound applies. The tilt is
    looked at first: it costs one forward kinematics, a collision query far more."""
    bound = bound_of(world, world.attachment)
    if bound is None:
        return free
    p, cid, rid, ee, joints = world.p, world.client, world.robot_id, world.ee_link, list(world.joint_indices)
    reset, link_state = p.resetJointStatesMultiDof, p.getLinkState
    up, least = hanging_up(world, world.attachment), math.cos(bound)

    def upright_free(q) -> bool:
        reset(rid, joints, [(v,) for v in q], physicsClientId=cid)
        orientation = link_state(rid, ee, computeForwardKinematics=1, physicsClientId=cid)[5]
        return quat_rotate(orientation, up)[2] >= least and free(q)
    return upright_free


def tilts(world, trajectory, resolution: float = paths.DEFAULT_RESOLUTION):
    """(time, tilt) of the carried object at each sample `checks.timed_samples` walks."""
    from .checks import timed_samples

    up = hanging_up(world, trajectory.attachment)
    with world.saved():
        for t, q in timed_samples(trajectory, resolution):
            world.set_conf(q)
            yield t, tilt_of(world.link_pose(world.ee_link).orientation, up)


def first_tilt(world, trajectory, resolution: float = paths.DEFAULT_RESOLUTION) -> Tilt | None:
    """The first sample at which the carried object tilts beyond its bound, or None (also when
    nothing is carried or the object has no bound)."""
    bound = bound_of(world, trajectory.attachment)
    if bound is None:
        return None
    for t, angle in tilts(world, trajectory, resolution):
        if angle > bound:
            return Tilt(t, angle, bound)
    return None
