"""What a robot plan does in time: its motions, one after the other, each with what the hand holds.

A robot plan's steps bind values the geometric streams made (their JSON form, as the plan and
the run file carry them): a `Trajectory` for a transit or transfer, an `Approach` for a pick or
a place (down to the grasp and back up). `execution(plan)` lays them end to end on one clock:
the timeline that the run file records, `tamp validate` checks and `tamp replay` re-simulates.

An approach is a pick when the hand is empty before it and a place when the hand holds its
object; the hand's load is followed from the start (empty) through the plan.
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from ..plan import Plan
from .approach import Approach
from .handover import HANDOVER, Handover
from .poses import Pose
from .team import TEAM_MOTION, TeamTrajectory
from .trajectory import Trajectory
from .world import Attachment

PICK, PLACE, MOVE = "pick", "place", "move"


@dataclass(frozen=True, slots=True)
class Segment:
    step: int                       # the plan step (1-based) this motion belongs to
    action: str                     # the step's label, e.g. "(pick cup p0-cup g3 q1 t1)"
    kind: str                       # MOVE, or PICK / PLACE for the two halves of an approach
    trajectory: Trajectory          # times from this segment's own start
    start_time: float               # seconds from the plan's start
    holding: str | None             # the object in the hand during the segment
    grasped: tuple[str, Pose] | None = None   # PICK: the object and its pose when the hand closes
    released: tuple[str, Pose] | None = None  # PLACE: the object and the pose it is left at
    # PICK / PLACE: the object and the grasp configuration, where the hand may touch it
    touching: tuple[str, tuple[float, ...]] | None = None
    # a team motion: the several robots' motion this segment is one robot's part of, all parts
    # on the same clock (the segments of its parts follow one another in the timeline, same start)
    team: TeamTrajectory | None = None
    # a handover's grasp: the robot that holds the object as the hand closes on it; its release:
    # the robot that holds it as the hand lets go (the object is never free)
    handover: str | None = None

    @property
    def end_time(self) -> float:
        return self.start_time + self.trajectory.duration

    @property
    def attachment(self) -> Attachment | None:
        return self.trajectory.attachment

    @property
    def robot(self) -> str | None:
        """The robot that moves (a scene of several robots); None: the scene's only one."""
        return self.trajectory.robot


def motion_value(data) -> Trajectory | Approach | TeamTrajectory | Handover | None:
    """The motion a step value stands for, if it is one (its JSON form, or the object itself)."""
    if isinstance(data, (Trajectory, Approach, TeamTrajectory, Handover)):
        return data
    if isinstance(data, dict):
        try:
            if data.get("type") == "approach":
                return Approach.from_json(data)
            if data.get("type") == TEAM_MOTION:
                return TeamTrajectory.from_json(data)
            if data.get("type") == HANDOVER:
                return Handover.from_json(data)
            if "joint_names" in data and "positions" in data and "times" in data:
                return Trajectory.from_json(data)
        except (ValueError, TypeError, KeyError, AttributeError) as exc:
            raise ExecutionError(f"a motion value does not read: {exc}") from None
    return None


def _step_motions(step) -> Iterator[Trajectory | Approach]:
    values = step.values or {}
    for arg in step.args:
        entry = values.get(arg)
        if entry is None:
            continue
        motion = motion_value(entry.get("value") if isinstance(entry, dict) and "value" in entry else entry)
        if motion is not None:
            yield motion


class ExecutionError(ValueError):
    """The plan's motions do not make one timeline (a place with nothing in hand, ...)."""


def execution(plan: Plan, held: str | None = None) -> list[Segment]:
    """The plan's motions in order, on one clock, one robot moving at a time but in a team motion
    (one segment per robot, the same start). Steps without motions (a symbolic `cook`) add none. `held`: what the hand holds as the plan starts (a plan made
    mid-way, tampcli/execute). Each robot's hand is followed on its own (a motion's `robot`)."""
    segments: list[Segment] = []
    clock = 0.0
    hands: dict[str | None, str | None] = {None: held}
    for index, step in enumerate(plan.steps, 1):
        for motion in _step_motions(step):
            if isinstance(motion, TeamTrajectory):
                segments += [Segment(index, step.label, MOVE, part, clock, hands.get(part.robot), team=motion)
                             for part in motion.parts]
                clock += motion.duration
                continue
            if isinstance(motion, Handover):
                clock = _handover(segments, index, step.label, motion, clock, hands)
                continue
            held = hands.get(motion.robot)
            if isinstance(motion, Trajectory):
                segments.append(Segment(index, step.label, MOVE, motion, clock, held))
                clock += motion.duration
                continue
            placing = held == motion.object
            if held is not None and not placing:
                hand = "the hand" if motion.robot is None else f"the hand of {motion.robot}"
                raise ExecutionError(f"step {index} {step.label}: {hand} holds {held}, "
                                     f"so it cannot pick {motion.object}")
            down, up = motion.executed(holding=placing)
            touching = motion.touching
            if placing:
                segments.append(Segment(index, step.label, PLACE, down, clock, held, touching=touching))
                clock += down.duration
                segments.append(Segment(index, step.label, PLACE, up, clock, None,
                                        released=(motion.object, motion.pose), touching=touching))
                hands[motion.robot] = None
            else:
                segments.append(Segment(index, step.label, PICK, down, clock, None, touching=touching))
                clock += down.duration
                segments.append(Segment(index, step.label, PICK, up, clock, motion.object,
                                        grasped=(motion.object, motion.pose), touching=touching))
                hands[motion.robot] = motion.object
            clock += up.duration
    return segments


def _handover(segments: list[Segment], index: int, label: str, handover: Handover, clock: float,
              hands: dict) -> float:
    """A handover's segments (handover.py) after `segments`; the clock after them."""
    giver, taker = handover.robots
    o, pose = handover.object, handover.pose
    if hands.get(giver) != o or hands.get(taker) is not None:
        raise ExecutionError(f"step {index} {label}: {giver} hands {o} over only while it holds it and the hand of "
                             f"{taker} is empty")
    for motion in handover.executed():
        segments.append(Segment(index, label, HANDOVER, motion.trajectory, clock, motion.holding,
                                grasped=(o, pose) if motion.grasped else None,
                                released=(o, pose) if motion.released else None, touching=motion.touching,
                                handover=giver if motion.grasped else taker if motion.released else None))
        clock += motion.trajectory.duration
    hands[giver], hands[taker] = None, o
    return clock


def is_robot_plan(plan: Plan) -> bool:
    return any(True for step in plan.steps for _ in _step_motions(step))
