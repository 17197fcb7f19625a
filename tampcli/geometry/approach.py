"""The approach: the short straight motion between a pre-grasp configuration and a grasp.

A pick runs it forward with the hand empty, closes the hand, and runs it back carrying the
object (the retreat); a place runs it forward carrying the object and back empty. One Approach
value serves both, as PDDLStream's `Kin ?o ?p ?g ?q ?t` facts do: `executed(holding)` gives the
two concrete trajectories, with their attachments, for the hand's state before the step. A
hand with fingers closes (or opens) while the arm stands at the grasp for `GRIP_SECONDS`: the
retreat starts with that wait.

At the grasp configuration, and only there, the hand may touch the object it closes on (a
suction face lies on it, closed fingers press on it): the IK and the motion checks say so
(`checks.first_collision`'s `grasp`); while held, the object never collides with the hand.
"""
from __future__ import annotations

import random
from dataclasses import dataclass

from . import paths
from .checks import first_collision
from .grasps import Grasp
from .ik import InverseKinematics
from .poses import Pose
from .trajectory import Trajectory, timed
from .world import Attachment, Conf, World

MAX_JOINT_JUMP = 1.0          # rad: an approach whose two ends differ more is not a short straight motion
# seconds the arm waits at the grasp while the fingers close or open: the Panda's fingers move at
# up to 0.2 m/s (its URDF), so they cross the whole 4 cm stroke in a fifth of this
GRIP_SECONDS = 0.5


@dataclass(frozen=True, slots=True)
class Approach:
    object: str
    pose: Pose                    # the object's pose at the grasp (where it is picked or placed)
    grasp: Grasp
    attachment: Attachment        # how the object hangs from the hand once grasped
    path: Trajectory              # pre-grasp configuration -> grasp configuration, no attachment

    @property
    def robot(self) -> str | None:
        return self.path.robot

    @property
    def approach_conf(self) -> Conf:
        return self.path.start

    @property
    def grasp_conf(self) -> Conf:
        return self.path.end

    def executed(self, holding: bool) -> tuple[Trajectory, Trajectory]:
        """(in, out) for a hand that holds the object before the step (a place) or not (a pick)."""
        forward, back = self.path, self.path.reversed()
        if self.attachment.fingers:
            back = _waiting(back, GRIP_SECONDS)
        carried = Trajectory(forward.joint_names, forward.positions, forward.times, self.attachment, robot=forward.robot)
        carried_back = Trajectory(back.joint_names, back.positions, back.times, self.attachment, robot=back.robot)
        return (carried, back) if holding else (forward, carried_back)

    @property
    def touching(self) -> tuple[str, Conf]:
        """Where the hand may touch the object: `checks.first_collision`'s `grasp`."""
        return self.object, self.grasp_conf

    def to_json(self) -> dict:
        return {"type": "approach", "object": self.object, "pose": self.pose.to_json(),
                "grasp": self.grasp.to_json(), "attachment": self.attachment.to_json(),
                "trajectory": self.path.to_json()}

    @staticmethod
    def from_json(data: dict) -> Approach:
        return Approach(data["object"], Pose.from_json(data["pose"]), Grasp.from_json(data["grasp"]),
                        Attachment.from_json(data["attachment"]), Trajectory.from_json(data["trajectory"]))


def plan_approach(world: World, ik: InverseKinematics, obj: str, pose: Pose, grasp: Grasp, rng: random.Random,
                  resolution: float = paths.DEFAULT_RESOLUTION, seeds: int | None = None,
                  include_start: bool = True, prefer: Conf | None = None) -> Approach | None:
    """IK for the grasp, IK for the pre-grasp seeded from it, and a free straight motion between,
    both empty-handed and carrying the object. `prefer`: the grasp IK's configuration to stay
    near (ik.py). The world is as the caller arranged it, with the object at `pose`; it is left
    as it was."""
    attachment = world.attachment_for(obj, grasp.tool_in_object, grasp.width)
    with world.placed(poses={obj: pose}):
        for grasp_conf in ik.solutions(grasp.tool_pose(pose), rng, limit=seeds, include_start=include_start,
                                       touching=obj, prefer=prefer):
            approach_conf = ik.solve(grasp.approach_pose(pose), rng, seed=grasp_conf, limit=2)
            if approach_conf is None or paths.distance(grasp_conf, approach_conf) > MAX_JOINT_JUMP:
                continue
            approach = Approach(obj, pose, grasp, attachment, timed(world, [approach_conf, grasp_conf]))
            # each way it is run (a pick's, a place's), by the check `tamp validate` makes of it
            if all(first_collision(world, t, resolution, grasp=approach.touching) is None
                   for holding in (False, True) for t in approach.executed(holding)):
                return approach
    return None


def recentred(world: World, ik: InverseKinematics, approach: Approach, pose: Pose, rng: random.Random,
              resolution: float = paths.DEFAULT_RESOLUTION, seeds: int = 4) -> Approach | None:
    """The same grasp of the object seen anew at `pose` (a little off where `approach` was
    planned), from the same pre-grasp configuration: over the object first, then down the grasp's
    own approach line, so that the fingers straddle the object where it is. Walked back, it ends
    where the planned one did, and the plan's next motion starts there. None when the arm cannot
    (no IK near the planned one, or a collision). The world is as the caller arranged it; the
    object is put at `pose` for the check and left as it was."""
    obj, grasp = approach.object, approach.grasp
    with world.placed(poses={obj: pose}):
        above = ik.solve(grasp.approach_pose(pose), rng, seed=approach.approach_conf, limit=2)
        if above is None or paths.distance(above, approach.approach_conf) > MAX_JOINT_JUMP:
            return None
        for grasp_conf in ik.solutions(grasp.tool_pose(pose), rng, seed=approach.grasp_conf, limit=seeds,
                                       touching=obj):
            if paths.distance(grasp_conf, above) > MAX_JOINT_JUMP:
                continue
            moved = Approach(obj, pose, grasp, approach.attachment,
                             timed(world, [approach.approach_conf, above, grasp_conf]))
            if all(first_collision(world, t, resolution, grasp=moved.touching) is None
                   for holding in (False, True) for t in moved.executed(holding)):
                return moved
    return None


def _waiting(trajectory: Trajectory, seconds: float) -> Trajectory:
    """The trajectory after `seconds` standing still at its start."""
    times = (0.0, *(t - trajectory.times[0] + seconds for t in trajectory.times))
    return Trajectory(trajectory.joint_names, (trajectory.positions[0], *trajectory.positions), times,
                      trajectory.attachment, trajectory.motion, trajectory.robot)
