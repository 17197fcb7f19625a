"""The monitor: after each step, what should hold against what the simulator shows.

What should hold is the belief the step's effects leave (belief.py): the hand holds what it
picked, a placed object stands where it was put, every other object stays where it was seen. The
robot sees poses through the pose noise, so an object counts as moved only beyond a gate of
three standard deviations of the difference of two noisy sightings (and never under
POSE_TOLERANCE); whether the hand holds something it feels exactly, and a fall or a tip shows in
height and tilt, which are seen exactly (noise.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..geometry.poses import Pose, quat_rotate
from ..replay.simulation import FALL_DROP, TIP_ANGLE    # the replay's own: a fall, a tip
from .fusion import yaw
from .noise import NoiseModel

POSE_TOLERANCE = 0.01            # m: the least distance that counts as moved
ANGLE_TOLERANCE = 0.2            # rad: the least turn about the vertical that counts as moved
LOOK_TOLERANCE = 0.005           # m: a closer look this far from the belief replaces it
GATE_SIGMAS = 3.0

MISSED, DROPPED, UNEXPECTED, FELL, TIPPED, MOVED, LOOKED, TOUCHED, BAD_GRASP, GOAL = (
    "missed", "dropped", "unexpected", "fell", "tipped", "moved", "looked", "touched", "bad-grasp", "goal")
# TOUCHED: the hand touched an object on its way down to a grasp, and backed off (executor.py)
# BAD_GRASP: the fingers closed where a pad overhangs the object's face; the hand opened before
# squeezing, and backed off (executor.py)
FAILURES = frozenset({MISSED, DROPPED, UNEXPECTED, FELL, TIPPED, TOUCHED, BAD_GRASP, GOAL})


@dataclass(frozen=True)
class Divergence:
    step: int                   # the executed step after which it was seen (1-based, over all plans)
    time: float                 # seconds on the execution's clock
    kind: str                   # MISSED ... GOAL
    body: str | None            # the object it concerns
    reason: str                 # in words

    @property
    def failure(self) -> bool:
        """A step did not do what it should (else: the world differs, nothing failed yet)."""
        return self.kind in FAILURES

    def to_json(self) -> dict:
        return {"step": self.step, "time": self.time, "kind": self.kind, "body": self.body,
                "reason": self.reason, "failure": self.failure}


def gate(noise: NoiseModel) -> tuple[float, float]:
    """(metres, radians) beyond which an object seen again has moved."""
    spread = GATE_SIGMAS * math.sqrt(2.0)
    return max(POSE_TOLERANCE, spread * noise.pose_sigma), max(ANGLE_TOLERANCE, spread * noise.angle_sigma)


def apart(scene, name: str, seen: Pose, believed: Pose, noise: NoiseModel) -> tuple[float, float, bool]:
    """(metres, radians, beyond the gate) between where an object is seen and where it should be."""
    metres, radians = gate(noise)
    d = math.dist(seen.position[:2], believed.position[:2])
    turn = 0.0 if round_body(scene, name) else yaw_between(seen, believed)
    return d, turn, d > metres or turn > radians


def yaw_between(a: Pose, b: Pose) -> float:
    """The turn about the vertical between two upright poses."""
    d = yaw(a) - yaw(b)
    return abs((d + math.pi) % (2 * math.pi) - math.pi)


def round_body(scene, name: str) -> bool:
    """A cylinder looks the same however it is turned about its axis."""
    from ..geometry.scene import Cylinder

    return isinstance(scene.body(name).shape, Cylinder)


def tilt(pose: Pose) -> float:
    return math.acos(max(-1.0, min(1.0, quat_rotate(pose.orientation, (0.0, 0.0, 1.0))[2])))


def check(belief, world, holding: str | None, seen: dict[str, Pose], noise: NoiseModel, step: int, time: float,
          picking: bool) -> list[Divergence]:
    """Every divergence between `belief` and the world after step `step`: `holding` is what the
    hand holds, `seen` what the robot sees of each object, `picking` whether the step closed the hand."""
    out = []
    metres, radians = gate(noise)    # for the words
    held = belief.held[0] if belief.held else None
    if held is not None and holding != held:
        kind = MISSED if picking else DROPPED
        words = "the grasp did not take" if picking else "it slipped out of the hand"
        out.append(Divergence(step, time, kind, held, f"{held} should be in the hand: {words}"))
    for name in sorted(world.movable):
        if name == held:
            continue
        if holding == name:
            out.append(Divergence(step, time, UNEXPECTED, name, f"the hand holds {name}, which it should not"))
            continue
        _, believed = belief.poses[name]
        true = world.pose(name)
        if believed.position[2] - true.position[2] > FALL_DROP:
            out.append(Divergence(step, time, FELL, name, f"{name} is {(believed.position[2] - true.position[2]) * 100:.1f}"
                                  " cm lower than it should be (it fell, or was never lifted)"))
            continue
        tipped = tilt(true)
        if tipped > TIP_ANGLE:
            out.append(Divergence(step, time, TIPPED, name, f"{name} tipped over {math.degrees(tipped):.0f} deg"))
            continue
        d, turn, beyond = apart(world.scene, name, seen[name], believed, noise)
        if beyond:
            out.append(Divergence(step, time, MOVED, name, f"{name} is seen {d * 100:.1f} cm and "
                                  f"{math.degrees(turn):.0f} deg from where it should be "
                                  f"(gate {metres * 100:.1f} cm, {math.degrees(radians):.0f} deg)"))
    return out
