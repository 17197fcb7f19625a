"""What goes wrong between the plan and the world: the noise models of `tamp execute`.

* pose noise: what the robot sees of an object's pose is off by Gaussian errors, sigma metres
  along x and y and sigma_angle radians about the vertical. An object at rest is seen on what it
  rests on, so height and tilt are exact (an error there would make it float or sink).
* grasp noise: as the hand closes, the object settles in it shifted (x, y) and turned (yaw).
* slip: a grasp fails with probability P (the hand closes and lifts without the object).
* disturbance: once, at a random step, someone else moves a free object across its surface.
* look noise: a closer look (the resense strategy's, or a look the domain declares, looks.py)
  sees with sigma look_sigma and look_angle_sigma; by default LOOK_FACTOR of the pose noise.

Each trial draws from one `random.Random`, so a seed fixes everything that happens in it.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass

from ..geometry.poses import Pose, quat_from_axis_angle, quat_multiply

DISTURB_DISTANCE = (0.05, 0.12)     # m: how far a disturbed object is pushed
DISTURB_TRIES = 30                  # pushes tried before the disturbance gives up (no free spot)
DISTURB_CLEARANCE = 0.01            # m between a pushed object and the others
LOOK_FACTOR = 0.2                   # a look sees with this fraction of the pose noise, unless told its own


@dataclass(frozen=True)
class NoiseModel:
    pose_sigma: float = 0.0         # m, x and y of every observed pose
    angle_sigma: float = 0.0        # rad, yaw of every observed pose
    grasp_sigma: float = 0.0        # m, where the object settles in the hand
    grasp_angle_sigma: float = 0.0  # rad, how it turns there
    slip: float = 0.0               # probability that a grasp fails
    disturb: bool = False           # someone moves an object once per trial
    look_sigma: float | None = None         # m, of a closer look (None: LOOK_FACTOR of pose_sigma)
    look_angle_sigma: float | None = None   # rad, of a closer look (None: LOOK_FACTOR of angle_sigma)

    def to_json(self) -> dict:
        look = self.looking()
        return {"pose_sigma": self.pose_sigma, "angle_sigma": self.angle_sigma, "grasp_sigma": self.grasp_sigma,
                "grasp_angle_sigma": self.grasp_angle_sigma, "slip": self.slip, "disturb": self.disturb,
                "look_sigma": look.pose_sigma, "look_angle_sigma": look.angle_sigma}

    def looking(self) -> NoiseModel:
        """The noise of a closer look."""
        return NoiseModel(self.pose_sigma * LOOK_FACTOR if self.look_sigma is None else self.look_sigma,
                          self.angle_sigma * LOOK_FACTOR if self.look_angle_sigma is None else self.look_angle_sigma)


def turned(pose: Pose, dx: float, dy: float, yaw: float) -> Pose:
    """`pose` shifted by (dx, dy) in the world and turned by yaw about the vertical through it."""
    x, y, z = pose.position
    spin = quat_from_axis_angle((0.0, 0.0, 1.0), yaw) if yaw else (0.0, 0.0, 0.0, 1.0)
    return Pose.of((x + dx, y + dy, z), quat_multiply(spin, pose.orientation))


def observe(pose: Pose, noise: NoiseModel, rng: random.Random) -> Pose:
    """What the robot sees of an object at `pose`."""
    if not noise.pose_sigma and not noise.angle_sigma:
        return pose
    return turned(pose, rng.gauss(0.0, noise.pose_sigma), rng.gauss(0.0, noise.pose_sigma),
                  rng.gauss(0.0, noise.angle_sigma))


def grasp_offset(pose: Pose, noise: NoiseModel, rng: random.Random) -> Pose:
    """Where an object at `pose` ends up as the hand closes on it."""
    if not noise.grasp_sigma and not noise.grasp_angle_sigma:
        return pose
    return turned(pose, rng.gauss(0.0, noise.grasp_sigma), rng.gauss(0.0, noise.grasp_sigma),
                  rng.gauss(0.0, noise.grasp_angle_sigma))


def slips(noise: NoiseModel, rng: random.Random) -> bool:
    """Whether this grasp fails."""
    return noise.slip > 0 and rng.random() < noise.slip


def disturbed_pose(scene, name: str, poses: dict[str, Pose], rng: random.Random) -> Pose | None:
    """Where someone else pushes `name` (at poses[name]): across the surface it stands on, clear of
    the other objects and still on it (a surface on another object: where that object stands in
    `poses`); None when no push found room."""
    from ..geometry.placements import is_on, surfaces_at

    body = scene.body(name)
    here = poses[name]
    surfaces = [s for s in surfaces_at(scene, poses) if s.body != name and is_on(body, here, s)]
    if not surfaces:
        return None
    # the least centre distance to each other object, computed once for all the pushes tried
    # (not to the one under it: the push is across its top)
    room = {o: _radius(scene, name) + _radius(scene, o) + DISTURB_CLEARANCE for o in poses
            if o not in (name, surfaces[0].body)}
    for _ in range(DISTURB_TRIES):
        angle = rng.uniform(-math.pi, math.pi)
        distance = rng.uniform(*DISTURB_DISTANCE)
        pose = turned(here, distance * math.cos(angle), distance * math.sin(angle), rng.uniform(-0.5, 0.5))
        if not is_on(body, pose, surfaces[0]):
            continue
        if all(math.dist(pose.position[:2], poses[o].position[:2]) > r for o, r in room.items()):
            return pose
    return None


def _radius(scene, name: str) -> float:
    """The radius of an object's footprint, whichever way it is turned."""
    from ..geometry.placements import footprint

    fx, fy = footprint(scene.body(name), 0.0)
    return math.hypot(fx, fy)
