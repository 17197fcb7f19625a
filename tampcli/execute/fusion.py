"""What the robot makes of several sightings of an object that has not moved.

Each sighting is off by independent Gaussian errors (noise.py), so their mean weighted by the
inverse of each one's variance is the best estimate, with sigma 1 / sqrt(sum of 1 / sigma_i^2):
six sightings at 1 cm see as well as one at 4 mm, and one closer look at 2 mm counts for 25 of
them. Height and tilt are seen exactly: the estimate takes them from the latest sighting.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..geometry.poses import Pose, quat_yaw
from .noise import turned


def yaw(pose: Pose) -> float:
    return quat_yaw(pose.orientation)


@dataclass
class Track:
    """The sightings of one object since its pose got the name `name` (a new name: a new track)."""
    name: str
    sightings: list[tuple[Pose, float]] = field(default_factory=list)     # (pose, sigma in metres)

    def add(self, pose: Pose, sigma: float) -> None:
        self.sightings.append((pose, sigma))

    @property
    def sigma(self) -> float:
        """The estimate's standard deviation along x and y (inf with no sighting)."""
        if not self.sightings:
            return math.inf
        if any(s == 0.0 for _, s in self.sightings):
            return 0.0
        return 1.0 / math.sqrt(sum(1.0 / (s * s) for _, s in self.sightings))

    def estimate(self) -> Pose | None:
        """The weighted mean of the sightings (None with none); an exact one (sigma 0) wins."""
        if not self.sightings:
            return None
        exact = [p for p, s in self.sightings if s == 0.0]
        if exact:
            return exact[-1]
        latest = self.sightings[-1][0]
        weights = [1.0 / (s * s) for _, s in self.sightings]
        total = sum(weights)
        x = sum(w * p.position[0] for w, (p, _) in zip(weights, self.sightings)) / total
        y = sum(w * p.position[1] for w, (p, _) in zip(weights, self.sightings)) / total
        # the yaws as turns from the latest's, so that the mean does not wrap at pi
        here = yaw(latest)
        turn = sum(w * _wrapped(yaw(p) - here) for w, (p, _) in zip(weights, self.sightings)) / total
        return turned(latest, x - latest.position[0], y - latest.position[1], turn)


def _wrapped(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi
