"""Grasps of boxes and cylinders, computed from their dimensions and the gripper's.

Tool frame convention (robots.py): z is the approach axis, pointing out of the hand into the
object; the fingers close along y. A grasp is the tool's pose in the object's frame, plus the
pre-grasp (approach) pose the tool comes from along a straight line: backed off along the
approach axis, and for side grasps also raised, so that the same line, walked back with the
object in hand, lifts it off its support (the retreat).

Boxes have finitely many grasps (one per face and finger direction that fits); cylinders a
continuum, sampled by angle. A caller may rank them (`sample_grasps`' `rank`, lowest first): the
streams put first the grasps the arm takes with its hand turned least from its start posture.
"""
from __future__ import annotations

import math
import random
from collections.abc import Callable, Iterator
from dataclasses import dataclass

from .poses import Pose, quat_from_rpy, quat_multiply, quat_rotate
from .robots import GripperSpec
from .scene import Box, Cylinder, Shape

APPROACH_DISTANCE = 0.08     # metres between the pre-grasp and the grasp
HAND_CLEARANCE = 0.005       # m the hand's front stays from the face a deep grasp goes through
CYLINDER_BATCH = 8           # a cylinder's random grasps are ranked this many at a time
KINDS = ("top", "side")


@dataclass(frozen=True, slots=True)
class Grasp:
    object: str
    kind: str                    # "top" | "side"
    tool_in_object: Pose         # the tool frame in the object's frame when grasping
    approach_in_object: Pose     # the tool frame in the object's frame at the pre-grasp
    width: float                 # the object's extent between the fingers (m)

    def tool_pose(self, object_pose: Pose) -> Pose:
        return object_pose * self.tool_in_object

    def approach_pose(self, object_pose: Pose) -> Pose:
        return object_pose * self.approach_in_object

    def to_json(self) -> dict:
        return {"object": self.object, "kind": self.kind, "tool_in_object": self.tool_in_object.to_json(),
                "approach_in_object": self.approach_in_object.to_json(), "width": self.width}

    @staticmethod
    def from_json(data: dict) -> Grasp:
        return Grasp(data["object"], data["kind"], Pose.from_json(data["tool_in_object"]),
                     Pose.from_json(data["approach_in_object"]), data["width"])


def closing_width(shape: Shape, tool_in_object: Pose) -> float | None:
    """The object's extent between the fingers of a hand at `tool_in_object` (they close along
    the tool's y): a box's or a cylinder's along that axis; None for a URDF's shape."""
    ax, ay, az = (abs(c) for c in quat_rotate(tool_in_object.orientation, (0.0, 1.0, 0.0)))
    if isinstance(shape, Box):
        return ax * shape.size[0] + ay * shape.size[1] + az * shape.size[2]
    if isinstance(shape, Cylinder):
        return 2 * math.hypot(ax, ay) * shape.radius + az * shape.height
    return None


def _grasp(obj: str, kind: str, rotation, point, width: float, approach: float) -> Grasp:
    tool = Pose(point, rotation)
    back = tool * Pose.translation(0.0, 0.0, -approach)
    if kind == "side":
        back = Pose.translation(0.0, 0.0, approach) * back
    return Grasp(obj, kind, tool, back, width)


def deepest(gripper: GripperSpec) -> float:
    """How far past an object's face the tool point may go: as far as the hand's front allows
    (its `palm`, less HAND_CLEARANCE), at least the gripper's depth."""
    return max(gripper.depth, gripper.palm - HAND_CLEARANCE)


def _top(obj: str, height: float, yaw: float, width: float, gripper: GripperSpec, approach: float) -> Grasp:
    """Tool pointing down (-z of the object), fingers closing along the object's horizontal `yaw`.

    The gripper's depth past the top face, at most to the object's middle: deeper top grasps held
    no better in physics, and stacked blocks held at their middle turned in the hand when put
    down (docs/performance.md, session 15)."""
    depth = min(gripper.depth, height / 2)
    rotation = quat_multiply(quat_from_rpy(0.0, 0.0, yaw), quat_from_rpy(math.pi, 0.0, 0.0))
    return _grasp(obj, "top", rotation, (0.0, 0.0, height / 2 - depth), width, approach)


def _side(obj: str, reach: float, heading: float, flip: bool, width: float, depth: float,
          approach: float) -> Grasp:
    """Tool pointing horizontally along `heading` into the object, fingers closing horizontally.

    `reach` is the distance from the object's axis to the face the tool comes through, `depth`
    how far past that face the tool point goes; `flip` turns the hand half a turn about its
    approach axis (a different arm posture).
    """
    # Pitching by +90 degrees sends tool z to +x (fingers stay horizontal), the yaw turns it to
    # the heading; the flip is a half turn about the tool's own z, so it comes first.
    rotation = quat_multiply(quat_multiply(quat_from_rpy(0.0, 0.0, heading), quat_from_rpy(0.0, math.pi / 2, 0.0)),
                             quat_from_rpy(0.0, 0.0, math.pi if flip else 0.0))
    back = reach - depth
    point = (-math.cos(heading) * back, -math.sin(heading) * back, 0.0)
    return _grasp(obj, "side", rotation, point, width, approach)


def box_grasps(obj: str, box: Box, gripper: GripperSpec, kinds=KINDS,
               approach: float = APPROACH_DISTANCE) -> list[Grasp]:
    """Every grasp of a box that fits the gripper, in a fixed order."""
    sx, sy, sz = box.size
    out = []
    if "top" in kinds:
        for k in range(4):
            yaw = k * math.pi / 2
            width = sy if k % 2 == 0 else sx       # yaw 0: fingers close along the object's y
            if width <= gripper.max_opening:
                out.append(_top(obj, sz, yaw, width, gripper, approach))
    if "side" in kinds and sz / 2 >= gripper.side_clearance:
        for k in range(4):
            heading = k * math.pi / 2
            reach, width = (sx / 2, sy) if k % 2 == 0 else (sy / 2, sx)
            if width <= gripper.max_opening:
                # as deep as the hand allows, up to the middle: pads that stop the gripper's depth
                # past a deep box's face close near its edge and beside its centre of mass, and a
                # box seen a centimetre short of where it stands is squeezed out past that edge
                out.extend(_side(obj, reach, heading, flip, width, min(deepest(gripper), reach), approach)
                           for flip in (False, True))
    return out


def cylinder_grasp(obj: str, cylinder: Cylinder, gripper: GripperSpec, kind: str, angle: float,
                   approach: float = APPROACH_DISTANCE) -> Grasp | None:
    width = 2 * cylinder.radius
    if width > gripper.max_opening:
        return None
    if kind == "top":
        return _top(obj, cylinder.height, angle, width, gripper, approach)
    if math.isinf(gripper.max_opening):     # a suction cup cannot hold a curved side
        return None
    if cylinder.height / 2 < gripper.side_clearance:
        return None
    # Across the axis, whatever the gripper's depth: a flat pad meets a cylinder on the one line
    # through its axis, where it is as wide as the fingers close (closing_width). Stopping short,
    # the pads' front edges press on a chord, a wedge that pushes the cylinder out of the hand
    # and lets it turn about the line between the fingers.
    return _side(obj, cylinder.radius, angle, False, width, cylinder.radius, approach)


def sample_grasps(obj: str, shape: Shape, gripper: GripperSpec, rng: random.Random, kinds=KINDS,
                  approach: float = APPROACH_DISTANCE, rank: Callable[[Grasp], float] | None = None) -> Iterator[Grasp]:
    """Grasps of an object: a box's in random order (then it is exhausted), a cylinder's forever.
    With `rank`, a box's in its order (ties in random order), a cylinder's random ones in batches
    of `CYLINDER_BATCH`, each in its order."""
    if isinstance(shape, Box):
        grasps = box_grasps(obj, shape, gripper, kinds, approach)
        rng.shuffle(grasps)
        yield from sorted(grasps, key=rank) if rank else grasps
        return
    if not isinstance(shape, Cylinder):
        return
    usable = [k for k in kinds if cylinder_grasp(obj, shape, gripper, k, 0.0, approach) is not None]
    while usable:
        batch = [cylinder_grasp(obj, shape, gripper, usable[rng.randrange(len(usable))],
                                rng.uniform(-math.pi, math.pi), approach) for _ in range(CYLINDER_BATCH if rank else 1)]
        yield from sorted(batch, key=rank) if rank else batch
