"""Stable placements: an object standing upright on a surface or in a region, clear of what is there.

An object keeps its upright orientation (its z axis along the surface's normal) and gets a
random yaw (on another object's top, a quarter turn of it: blocks stack square); its footprint
at that yaw must lie inside the rectangle, and it must not overlap the fixed bodies or the other
movable objects where they stand now. A surface on a movable object moves with it (`surface_at`).
"""
from __future__ import annotations

import math
import random
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import replace

from .poses import Pose, quat_from_rpy, quat_rotate, quat_yaw
from .scene import Body, Box, Cylinder, Scene, Surface

MAX_FAILURES = 50            # consecutive rejected samples before a placement stream gives up


def half_height(body: Body) -> float:
    shape = body.shape
    return shape.size[2] / 2 if isinstance(shape, Box) else shape.height / 2


def footprint(body: Body, yaw: float) -> tuple[float, float]:
    """Half extents, along the surface's x and y, of the object turned by yaw."""
    shape = body.shape
    if isinstance(shape, Cylinder):
        return shape.radius, shape.radius
    sx, sy = shape.size[0] / 2, shape.size[1] / 2
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    return c * sx + s * sy, s * sx + c * sy


def stable_pose(body: Body, surface: Surface, x: float, y: float, yaw: float) -> Pose:
    """The object resting on the surface at (x, y) in the surface's frame, turned by yaw."""
    return surface.pose * Pose((x, y, half_height(body)), quat_from_rpy(0.0, 0.0, yaw))


def surface_at(scene: Scene, surface: Surface, support_pose: Pose) -> Surface:
    """`surface` (or a region of it) where it lies when its body stands at `support_pose`: the
    scene gives a movable object's surfaces at the object's start pose."""
    body = scene.body(surface.body)
    return replace(surface, pose=support_pose * (body.pose.inverse() * surface.pose))


def surfaces_at(scene: Scene, poses: Mapping[str, Pose]) -> list[Surface]:
    """Every surface and region where it lies with the movable objects at `poses`; one on an
    object that `poses` leaves out (the one in the hand) is nowhere."""
    out = []
    for surface in scene.surfaces + scene.regions:
        if not scene.body(surface.body).movable:
            out.append(surface)
        elif surface.body in poses:
            out.append(surface_at(scene, surface, poses[surface.body]))
    return out


def is_on(body: Body, pose: Pose, surface: Surface, tolerance: float = 0.005) -> bool:
    """Whether an upright object at pose rests on the surface with its footprint inside it."""
    local = surface.pose.inverse() * pose
    lx, ly, lz = local.position
    upright = quat_rotate(local.orientation, (0.0, 0.0, 1.0))[2] >= math.cos(math.radians(2))
    if not upright or abs(lz - half_height(body)) > tolerance:
        return False
    fx, fy = footprint(body, quat_yaw(local.orientation))
    return abs(lx) + fx <= surface.size[0] / 2 + 1e-9 and abs(ly) + fy <= surface.size[1] / 2 + 1e-9


def sample_placements(world, name: str, surface: Surface, rng: random.Random,
                      obstacles: Iterable[str] | None = None, max_failures: int = MAX_FAILURES,
                      square: bool = False) -> Iterator[Pose]:
    """Collision-free stable poses of `name` on `surface`, until `max_failures` misses in a row.

    `obstacles` defaults to the robot's base, every fixed body and every other movable object
    (where they are now). `square`: the yaw is a quarter turn of the surface's frame, so a block
    as wide as the block under it still fits (centred).
    """
    body = world.scene.body(name)
    if obstacles is None:
        obstacles = [world.scene.robot.name] + [b.name for b in world.scene.bodies if b.name != name]
    obstacles = list(obstacles)
    checker = world.checker
    failures = 0
    while failures < max_failures:
        yaw = rng.randrange(4) * math.pi / 2 if square else rng.uniform(-math.pi, math.pi)
        fx, fy = footprint(body, yaw)
        room_x, room_y = surface.size[0] / 2 - fx, surface.size[1] / 2 - fy
        if room_x < -1e-9 or room_y < -1e-9:      # a footprint exactly as wide (rounded) still fits
            failures += 1
            continue
        room_x, room_y = max(room_x, 0.0), max(room_y, 0.0)
        pose = stable_pose(body, surface, rng.uniform(-room_x, room_x), rng.uniform(-room_y, room_y), yaw)
        if checker.pose_free(name, pose, obstacles):
            failures = 0
            yield pose
        else:
            failures += 1
