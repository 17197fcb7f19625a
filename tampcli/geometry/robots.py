"""What a URDF does not say about the robots pybullet_data ships: which joints plan, where the tool is.

A scene may name any URDF; for these two it may name nothing else. Each field of a preset is
only a default: the scene's robot entry overrides it (docs/scene-format.md).
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from .poses import Pose


@dataclass(frozen=True, slots=True)
class GripperSpec:
    joints: tuple[str, ...] = ()          # finger joints, held at `open` while planning
    open: tuple[float, ...] = ()
    max_opening: float = float("inf")     # widest object the fingers close on (m); inf: a suction tool
    depth: float = 0.0                    # how far the tool point goes past an object's face (m)
    # how high above an object's bottom a side grasp's point must be for the fingers and the
    # hand to clear the surface it stands on (m): flatter objects are grasped from the top only
    side_clearance: float = 0.0
    # each finger joint's value when its pad is at the closing axis' centre (m): a finger at
    # width / 2 + pad_offset touches an object `width` wide
    pad_offset: float = 0.0
    # N each finger presses with when closed (a suction tool: the most its hold bears); 0: the
    # finger joints' URDF effort limit (the suction's replay.simulation.CONSTRAINT_FORCE)
    force: float = 0.0
    # m from the tool point back to the hand's front (the palm between the fingers): a box's side
    # grasp may go this far past its face, less a clearance (grasps.py); 0: the gripper's depth only
    palm: float = 0.0
    # m: the finger pads' width across the closing axis. A box held off its middle along the pads
    # by more than half what its face is wider has a vertical edge under one pad, and the squeeze
    # throws it out of the hand (tamp execute's grasp check); 0: not known, no check
    pad_width: float = 0.0

    def closed(self, width: float) -> tuple[float, ...]:
        """The finger values whose pads close on an object `width` wide (never wider than open)."""
        return tuple(min(o, width / 2 + self.pad_offset) for o in self.open)


@dataclass(frozen=True, slots=True)
class RobotPreset:
    arm_joints: tuple[str, ...]
    end_effector: str                     # the link whose frame, times `tool`, is the tool frame
    tool: Pose                            # tool frame in the end-effector link: z is the approach axis
    gripper: GripperSpec | None
    home: tuple[float, ...]               # default start configuration of the arm joints
    max_velocity: tuple[float, ...] | None      # None: the URDF's limits
    max_acceleration: tuple[float, ...]


# Franka's datasheet limits; the URDF's velocity limits are the datasheet's too. The tool frame is
# pybullet_data's panda_grasptarget, between the fingertips, z out of the hand, fingers along y.
# A finger at q leaves its pad q - 1.1 mm from the centre, and the hand's front is 3.9 cm behind the
# tool point, its pads 1.75 cm wide (all measured on the collision meshes); the force is the datasheet's continuous
# grasping force (the URDF's effort limit says 20 N).
PANDA = RobotPreset(
    arm_joints=tuple(f"panda_joint{i}" for i in range(1, 8)),
    end_effector="panda_grasptarget",
    tool=Pose(),
    gripper=GripperSpec(("panda_finger_joint1", "panda_finger_joint2"), (0.04, 0.04), 0.07, 0.02, 0.03,
                        pad_offset=0.0011, force=70.0, palm=0.039, pad_width=0.0175),
    home=(0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785),
    max_velocity=None,
    max_acceleration=(15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0),
)

# pybullet_data's iiwa has no gripper and claims 10 rad/s on every joint; KUKA's LBR iiwa 14
# datasheet speeds are used instead. The tool is a suction cup on the flange face, 4.5 cm past
# link 7's origin along its z axis.
KUKA_IIWA = RobotPreset(
    arm_joints=tuple(f"lbr_iiwa_joint_{i}" for i in range(1, 8)),
    end_effector="lbr_iiwa_link_7",
    tool=Pose.translation(0.0, 0.0, 0.045),
    gripper=GripperSpec(),
    home=(0.0, 0.5, 0.0, -1.5, 0.0, 1.1, 0.0),
    max_velocity=(1.71, 1.71, 1.75, 2.27, 2.44, 3.14, 3.14),
    max_acceleration=(8.0, 8.0, 8.0, 10.0, 10.0, 12.0, 12.0),
)

PRESETS = {
    "franka_panda/panda.urdf": PANDA,
    "kuka_iiwa/model.urdf": KUKA_IIWA,
}
# a scene's robot may name its preset by model instead of by URDF file
MODELS = {"panda": "franka_panda/panda.urdf", "kuka_iiwa": "kuka_iiwa/model.urdf"}


def pybullet_data_path() -> Path | None:
    try:
        import pybullet_data
    except ImportError:
        return None
    return Path(pybullet_data.getDataPath())


def resolve_urdf(name: str, scene_dir: Path | None) -> Path | None:
    """An absolute path, a path next to the scene file, or one inside pybullet_data."""
    candidates = [Path(name)] if os.path.isabs(name) else []
    if scene_dir is not None and not os.path.isabs(name):
        candidates.append(scene_dir / name)
    data = pybullet_data_path()
    if data is not None and not os.path.isabs(name):
        candidates.append(data / name)
    return next((c.resolve() for c in candidates if _is_file(c)), None)


def _is_file(path: Path) -> bool:
    try:
        return path.is_file()
    except OSError:             # a name too long for the file system, say: no such file
        return False


def preset_for(urdf: Path) -> RobotPreset | None:
    data = pybullet_data_path()
    if data is None:
        return None
    try:
        key = urdf.resolve().relative_to(data.resolve()).as_posix()
    except ValueError:
        return None
    return PRESETS.get(key)
