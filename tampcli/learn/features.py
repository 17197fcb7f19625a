"""What a learned sampler sees of a sample: a few numbers in the object's (or the surface's) frame,
and the nearest other object.

    sample-grasp(o) -> g   approach axis in o's frame (3); the fingers' closing axis there, x and
                           y (2: tells apart the top grasps, and a hand turned over); how much the hand comes from the side of
                           the nearest other movable object (the axis . the direction to it, in o's
                           frame); that object's distance
    sample-pose(o, r) -> p where on r, scaled to [-1, 1] along its sides (2); the yaw as cos 2y,
                           sin 2y (a box turned half a turn is the same box); the distance from p
                           to the nearest other movable object where the scene puts it

Frames make the numbers carry over to scenes whose objects stand elsewhere; the nearest object
is the "surroundings" a sample is conditioned on. A stream without a featurizer here is not
learned (its samples are still drawn, by its own code).
"""
from __future__ import annotations

import math

from ..geometry.grasps import Grasp
from ..geometry.poses import Pose, quat_rotate, quat_yaw

FAR = 0.5        # metres: an object farther than this counts as no neighbour at all
FEATURE_NAMES = {
    "sample-grasp": ("axis_x", "axis_y", "axis_z", "fingers_x", "fingers_y", "towards_neighbour",
                     "neighbour_distance"),
    "sample-pose": ("u", "v", "cos_2yaw", "sin_2yaw", "neighbour_distance"),
}


def featurizer(geometry, stream: str):
    """`features(inputs, value) -> list[float] | None` for a stream of the geometric streams, or None."""
    scene = getattr(geometry, "scene", None)
    if scene is None or stream not in FEATURE_NAMES:
        return None
    if stream == "sample-grasp":
        return lambda inputs, value: grasp_features(scene, str(inputs[0]), value)
    return lambda inputs, value: pose_features(scene, str(inputs[0]), str(inputs[1]), value)


def _neighbour(scene, name: str, point) -> tuple[float, tuple[float, float]]:
    """Distance (capped at FAR) and unit xy direction from `point` to the nearest other movable object."""
    best, direction = FAR, (0.0, 0.0)
    for body in scene.movable:
        if body.name == name:
            continue
        dx, dy = body.pose.position[0] - point[0], body.pose.position[1] - point[1]
        d = math.hypot(dx, dy)
        if d < best:
            best, direction = d, ((dx / d, dy / d) if d > 1e-9 else (0.0, 0.0))
    return best, direction


def grasp_features(scene, obj: str, grasp) -> list[float] | None:
    if not isinstance(grasp, Grasp):
        return None
    body = scene.body(obj)
    axis = quat_rotate(grasp.tool_in_object.orientation, (0.0, 0.0, 1.0))       # into the object
    fingers = quat_rotate(grasp.tool_in_object.orientation, (0.0, 1.0, 0.0))
    distance, (wx, wy) = _neighbour(scene, obj, body.pose.position)
    # the neighbour's direction in the object's frame: the grasp is in that frame
    lx, ly, _ = quat_rotate(body.pose.inverse().orientation, (wx, wy, 0.0))
    # the hand comes from -axis: positive when it comes from the neighbour's side
    towards = -(axis[0] * lx + axis[1] * ly)
    return [*axis, fingers[0], fingers[1], towards, distance]


def pose_features(scene, obj: str, place: str, pose) -> list[float] | None:
    if not isinstance(pose, Pose):
        return None
    surface = scene.place(place)
    local = surface.pose.inverse() * pose
    yaw = quat_yaw(local.orientation)
    distance, _ = _neighbour(scene, obj, pose.position)
    return [local.position[0] / (surface.size[0] / 2), local.position[1] / (surface.size[1] / 2),
            math.cos(2 * yaw), math.sin(2 * yaw), distance]
