"""A direct handover: one robot (the giver) holds an object in the air, another (the taker) grasps
it from the giver's hand, then the giver lets go.

A `Handover` is two approaches (approach.py) to the object at one pose: the giver's, in its
grasp, and the taker's, in another grasp of the same object. `executed()` is the order in which
they run, one robot at a time, the object never free:

1. the giver comes down its approach carrying the object to the handover pose;
2. the taker comes down its approach, empty; at its grasp (only there) its hand may touch the object;
3. the taker's fingers close (it waits `GRIP_SECONDS`): both hands hold the object;
4. the giver's fingers open and it goes back up its approach, empty;
5. the taker goes back up its approach carrying the object.

The two hands must not touch each other; the holding hand touches the object (it holds it).
"""
from __future__ import annotations

from dataclasses import dataclass

from .approach import GRIP_SECONDS, Approach
from .poses import Pose
from .trajectory import Trajectory

HANDOVER = "handover"


@dataclass(frozen=True, slots=True)
class HandoverMotion:
    """One trajectory of a handover: the robot that moves and what happens as it starts."""
    trajectory: Trajectory
    holding: str | None           # the object in this robot's hand during it
    grasped: bool = False         # the taker closes on the object (held by the giver) as it starts
    released: bool = False        # the giver lets go of it (held by the taker now) as it starts
    touching: tuple[str, tuple[float, ...]] | None = None   # where this robot's hand may touch the object


@dataclass(frozen=True, slots=True)
class Handover:
    object: str
    pose: Pose                    # where the object is handed over
    giver: Approach               # the giver's approach, its grasp holding the object at `pose`
    taker: Approach               # the taker's, in its own grasp of it

    @property
    def robots(self) -> tuple[str, str]:
        return self.giver.robot, self.taker.robot

    def executed(self) -> list[HandoverMotion]:
        """The five motions, in order (see the module)."""
        o = self.object
        giver_in, giver_out = self.giver.executed(holding=True)     # its way out starts with the fingers opening
        taker_in = self.taker.executed(holding=False)[0]
        at = self.taker.grasp_conf
        closing = Trajectory(taker_in.joint_names, (at, at), (0.0, GRIP_SECONDS), self.taker.attachment,
                             robot=self.taker.robot)
        back = self.taker.path.reversed()
        taker_out = Trajectory(back.joint_names, back.positions, back.times, self.taker.attachment, robot=back.robot)
        return [HandoverMotion(giver_in, o),
                HandoverMotion(taker_in, None, touching=self.taker.touching),
                HandoverMotion(closing, o, grasped=True, touching=self.taker.touching),
                HandoverMotion(giver_out, None, released=True, touching=self.giver.touching),
                HandoverMotion(taker_out, o)]

    def to_json(self) -> dict:
        return {"type": HANDOVER, "object": self.object, "pose": self.pose.to_json(),
                "giver": self.giver.to_json(), "taker": self.taker.to_json()}

    @staticmethod
    def from_json(data: dict) -> Handover:
        return Handover(data["object"], Pose.from_json(data["pose"]), Approach.from_json(data["giver"]),
                        Approach.from_json(data["taker"]))
