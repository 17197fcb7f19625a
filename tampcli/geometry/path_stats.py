"""How far a plan's motions go: joint-space and hand path lengths, and how far what they carry tilts.

Each motion is walked at the samples `checks.timed_samples` gives (those `tamp validate`
checks): its joint-space length (rad), the length of the tool frame origin's path and the
straight distance between its two ends (m), and the carried object's largest tilt from upright
(upright.py). A plan's hand path ratio is its hand path over the sum of its straight distances:
1 when every motion moves the hand in a straight line.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from . import paths
from .upright import hanging_up, tilt_of

SHORT_MOTION = 0.05           # m: a motion whose ends are closer has no meaningful ratio of its own


@dataclass(frozen=True, slots=True)
class MotionLengths:
    step: int                     # the plan step (1-based)
    kind: str                     # execution.Segment's kind: move, pick, place
    joint: float                  # rad: joint-space path length
    hand: float                   # m: the tool's path length
    straight: float               # m: the straight distance between the tool's two ends
    carried: str | None = None
    tilt: float | None = None     # rad: the carried object's largest tilt

    @property
    def ratio(self) -> float | None:
        return self.hand / self.straight if self.straight >= SHORT_MOTION else None

    def to_json(self) -> dict:
        out = {"step": self.step, "kind": self.kind, "joint_length": round(self.joint, 6),
               "hand_length": round(self.hand, 6), "hand_straight": round(self.straight, 6)}
        if self.carried is not None:
            out.update(carried=self.carried, max_tilt_deg=round(math.degrees(self.tilt), 3))
        return out


def measure(world, trajectory, step: int = 0, kind: str = "move",
            resolution: float = paths.DEFAULT_RESOLUTION) -> MotionLengths:
    """One motion's lengths and its carried object's largest tilt."""
    from .checks import timed_samples

    confs = [q for _, q in timed_samples(trajectory, resolution)]
    carried = trajectory.attachment.body if trajectory.attachment is not None else None
    up = hanging_up(world, trajectory.attachment) if carried else None
    hand, tilt = [], 0.0
    with world.saved():
        for q in confs:
            world.set_conf(q)
            link = world.link_pose(world.ee_link)
            hand.append((link * world.tool).position)
            if up is not None:
                tilt = max(tilt, tilt_of(link.orientation, up))
    return MotionLengths(step, kind, paths.path_length(confs), paths.path_length(hand),
                         math.dist(hand[0], hand[-1]), carried, tilt if carried else None)


@dataclass(frozen=True)
class PlanLengths:
    motions: tuple[MotionLengths, ...]

    @property
    def joint(self) -> float:
        return sum(m.joint for m in self.motions)

    @property
    def hand(self) -> float:
        return sum(m.hand for m in self.motions)

    @property
    def straight(self) -> float:
        return sum(m.straight for m in self.motions)

    @property
    def ratio(self) -> float | None:
        return self.hand / self.straight if self.straight > 0 else None

    @property
    def worst_ratio(self) -> float | None:
        """The largest hand path ratio of one motion (over those not too short to have one)."""
        return max((m.ratio for m in self.motions if m.ratio is not None), default=None)

    @property
    def max_tilt(self) -> MotionLengths | None:
        """The motion carrying an object at the largest tilt, or None when nothing is carried."""
        return max((m for m in self.motions if m.tilt is not None), key=lambda m: m.tilt, default=None)

    @property
    def summary(self) -> str:
        ratio = "" if self.ratio is None else f" (ratio {self.ratio:.2f}, worst motion {self.worst_ratio or 0:.2f})"
        worst = self.max_tilt
        tilt = "" if worst is None else (f", max carried tilt {math.degrees(worst.tilt):.1f} deg "
                                         f"({worst.carried}, step {worst.step})")
        return (f"paths: joint {self.joint:.2f} rad, hand {self.hand:.2f} m for {self.straight:.2f} m "
                f"straight{ratio}{tilt}")

    def statistics(self) -> dict:
        """The plan's figures, as a run's statistics hold them."""
        worst = self.max_tilt
        out = {"plan_joint_path": round(self.joint, 4), "plan_hand_path": round(self.hand, 4),
               "plan_hand_straight": round(self.straight, 4)}
        if self.ratio is not None:
            out["plan_hand_path_ratio"] = round(self.ratio, 3)
        if worst is not None:
            out["plan_max_carried_tilt_deg"] = round(math.degrees(worst.tilt), 2)
        return out

    def to_json(self) -> dict:
        return {**self.statistics(), "motions": [m.to_json() for m in self.motions]}


def plan_lengths(world, plan, resolution: float = paths.DEFAULT_RESOLUTION) -> PlanLengths:
    """Every motion of a robot plan measured (execution.py's timeline)."""
    from .execution import execution

    with world.saved():
        return PlanLengths(tuple(measure(world.arm_for(seg.trajectory), seg.trajectory, seg.step, seg.kind, resolution)
                                 for seg in execution(plan)))
