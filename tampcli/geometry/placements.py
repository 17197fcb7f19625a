"""Stable placements: an object standing upright on a surface or in a region, clear of what is there.

An object keeps its upright orientation (its z axis along the surface's normal) and gets a
random yaw (on another object's top, a quarter turn of it: blocks stack square); its footprint
at that yaw must lie inside the rectangle, and it must not overlap the fixed bodies or the other
movable objects where they stand now. A surface on a movable object moves with it (`surface_at`).

Given the robot's base, a box or a cylinder turns with the arm instead (`turned_yaw`): its yaw
is the start pose's plus the turn of the bearing from the base, plus a random offset within a
half turn for a box (a box turned half a turn stands as it did, so these are all its footprints)
and none for a cylinder (every yaw of it stands alike). Carried in one grasp, the hand then turns
about its own axis by at most a quarter turn from the pick to the place; at a random yaw it may
have to turn by up to a half, past the last joint's limits, into another posture of the arm.

`spread_out` picks each placement among a few candidates: the first with room enough around it,
else the one farthest from where the other objects stand or may be put (best-candidate
sampling). Placements of several objects sampled independently land next to each other as often
as chance says, and a hand placing one then collides with its neighbour: in a rearrangement,
most failed skeletons were such pairs. Where there is room, the first sample is taken, so that
placements are not all pushed out to the edges, where the arm reaches less.
"""
from __future__ import annotations

import math
import random
from itertools import islice
from collections.abc import Iterable, Iterator, Mapping, MutableSequence, Sequence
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


def bearing(origin: Sequence[float], point: Sequence[float]) -> float:
    """The horizontal direction from origin to point (rad, about the world's z)."""
    return math.atan2(point[1] - origin[1], point[0] - origin[0])


def turned_yaw(body: Body, base: Sequence[float], surface: Surface, x: float, y: float) -> float:
    """The yaw, in the surface's frame, of `body` at (x, y) on it turned with the arm from its
    start pose: the start's yaw plus the turn of the bearing from the robot's base."""
    start = body.pose
    turn = bearing(base, surface.pose.apply((x, y, 0.0))) - bearing(base, start.position)
    return quat_yaw(start.orientation) + turn - quat_yaw(surface.pose.orientation)


def sample_placements(world, name: str, surface: Surface, rng: random.Random,
                      obstacles: Iterable[str] | None = None, max_failures: int = MAX_FAILURES,
                      square: bool = False, base: Sequence[float] | None = None) -> Iterator[Pose]:
    """Collision-free stable poses of `name` on `surface`, until `max_failures` misses in a row.

    `obstacles` defaults to the robot's base, every fixed body and every other movable object
    (where they are now). `square`: the yaw is a quarter turn of the surface's frame, so a block
    as wide as the block under it still fits (centred). `base`: the robot base's position, for a
    box or a cylinder to turn with the arm (`turned_yaw`, the module's).
    """
    body = world.scene.body(name)
    if obstacles is None:
        obstacles = [world.scene.robot.name] + [b.name for b in world.scene.bodies if b.name != name]
    obstacles = list(obstacles)
    checker = world.checker
    failures = 0
    turns = base is not None and not square and isinstance(body.shape, (Box, Cylinder))
    while failures < max_failures:
        offset = rng.uniform(-math.pi / 2, math.pi / 2) if turns and isinstance(body.shape, Box) else 0.0
        if square:
            yaw = rng.randrange(4) * math.pi / 2
        elif turns:           # turned as at the surface's centre, to find room for the footprint
            yaw = turned_yaw(body, base, surface, 0.0, 0.0) + offset
        else:
            yaw = rng.uniform(-math.pi, math.pi)
        fx, fy = footprint(body, yaw)
        room_x, room_y = surface.size[0] / 2 - fx, surface.size[1] / 2 - fy
        if room_x < -1e-9 or room_y < -1e-9:      # a footprint exactly as wide (rounded) still fits
            failures += 1
            continue
        room_x, room_y = max(room_x, 0.0), max(room_y, 0.0)
        x, y = rng.uniform(-room_x, room_x), rng.uniform(-room_y, room_y)
        if turns:             # then as where it stands, if its footprint still fits there
            exact = turned_yaw(body, base, surface, x, y) + offset
            ex, ey = footprint(body, exact)
            if abs(x) + ex <= surface.size[0] / 2 + 1e-9 and abs(y) + ey <= surface.size[1] / 2 + 1e-9:
                yaw = exact
        pose = stable_pose(body, surface, x, y, yaw)
        if checker.pose_free(name, pose, obstacles):
            failures = 0
            yield pose
        else:
            failures += 1


def spread_out(name: str, poses: Iterator[Pose], taken: MutableSequence[tuple[str, Sequence[float]]],
               candidates: int, enough: float = math.inf) -> Iterator[Pose]:
    """`poses` of `name`, each the first of up to `candidates` whose centre is at least `enough`
    (m) from every other object's in `taken` ((object, position) pairs: where they stand, and
    placements handed out before), else the farthest of them; each pose yielded joins `taken`.
    With 1 candidate, `poses` as they come."""
    while True:
        best, best_room = None, -1.0
        for pose in islice(poses, candidates):
            room = min((math.dist(pose.position, position) for obj, position in taken if obj != name),
                       default=math.inf)
            if room > best_room:
                best, best_room = pose, room
            if room >= enough:
                break
        if best is None:
            return
        taken.append((name, best.position))
        yield best
