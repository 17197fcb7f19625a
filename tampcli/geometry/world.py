"""A pybullet world built from a Scene: one physics client per world, DIRECT unless asked for a GUI.

The world owns the bodies and their state (the arm's configuration, the movable objects' poses,
what the hand holds). Queries that move things put them back (`saved()`), so nothing leaks from
one query to the next. Collision queries live in collision.py, which the world sets up.
"""
from __future__ import annotations

import copy
import math
import os
import sys
import weakref
from collections.abc import Iterator, Sequence
from contextlib import contextmanager, suppress
from dataclasses import dataclass

from ..lang.errors import UnsupportedError
from .poses import Pose
from .scene import Body, Box, Cylinder, RobotSpec, Scene
from .scene_file import scene_error

Conf = tuple[float, ...]

DEFAULT_VELOCITY = 1.0        # rad/s (or m/s) when the URDF gives none and the scene neither
ACCELERATION_PER_VELOCITY = 2.0   # default acceleration limit: full speed in half a second
PARKING = 1000.0              # metres: where objects out of a query wait, far from everything


def import_pybullet():
    """pybullet, imported without the "pybullet build time" line it writes to stderr."""
    if sys.modules.get("pybullet") is not None:    # None: an import that failed, or was blocked
        return sys.modules["pybullet"]
    try:
        saved = os.dup(2)
    except OSError:                 # no stderr to silence
        saved = None
    try:
        if saved is not None:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 2)
            os.close(devnull)
        import pybullet
    except ImportError:
        raise UnsupportedError("robot scenes need pybullet: pip install 'tamp[robot]' (or pybullet)") from None
    finally:
        if saved is not None:
            os.dup2(saved, 2)
            os.close(saved)
    return pybullet


@dataclass(frozen=True, slots=True)
class JointInfo:
    name: str
    index: int                    # pybullet's joint (and child link) index
    kind: str                     # "revolute" | "prismatic"
    lower: float
    upper: float
    max_velocity: float
    max_acceleration: float

    def to_json(self) -> dict:
        return {"name": self.name, "kind": self.kind, "lower": self.lower, "upper": self.upper,
                "max_velocity": self.max_velocity, "max_acceleration": self.max_acceleration}


@dataclass(frozen=True, slots=True)
class Attachment:
    """A held object: it moves with the end-effector link at a fixed transform (the grasp), the
    fingers closed on it."""
    body: str                     # the movable object's name
    link: str                     # the end-effector link's name
    object_in_link: Pose          # the object's pose in the link frame
    fingers: tuple[float, ...] = ()   # the finger joints' values while holding; (): as they are (suction)

    def to_json(self) -> dict:
        out = {"object": self.body, "link": self.link, "pose": self.object_in_link.to_json()}
        if self.fingers:
            out["fingers"] = list(self.fingers)
        return out

    @staticmethod
    def from_json(data: dict) -> Attachment:
        fingers = tuple(float(v) for v in data.get("fingers", ()))
        return Attachment(data["object"], data["link"], Pose.from_json(data["pose"]), fingers)


@dataclass(frozen=True, slots=True)
class Snapshot:
    conf: Conf
    poses: tuple[tuple[str, Pose], ...]
    attachment: Attachment | None
    # the other robots': (name, configuration, what the hand holds)
    others: tuple[tuple[str, Conf, Attachment | None], ...] = ()


class World:
    """The world as one arm sees it: its state space (`joints`, `conf`, `set_conf`) and its
    validity check (`checker`), the other robots obstacles where they stand. A scene with several
    robots builds one World per robot over the one physics client, each in `arms` by robot name;
    the World returned is the first robot's (`arm(name)` gives the others)."""

    def __init__(self, scene: Scene, gui: bool = False):
        self.p = p = import_pybullet()
        self.scene = scene
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        self._finalizer = weakref.finalize(self, _disconnect, p, self.client)
        if gui:
            p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=self.client)
        p.setGravity(0, 0, -9.81, physicsClientId=self.client)
        self.body_ids: dict[str, int] = {}
        robot_ids = [self._load_robot(spec) for spec in scene.robots]
        self.body_ids.update((spec.name, rid) for spec, rid in zip(scene.robots, robot_ids))
        for body in scene.bodies:
            self.body_ids[body.name] = self._load_body(body)
        self.names = {bid: name for name, bid in self.body_ids.items()}
        self.movable = tuple(b.name for b in scene.movable)
        self.arms: dict[str, World] = {}      # shared by every arm's World
        for k, (spec, rid) in enumerate(zip(scene.robots, robot_ids)):
            arm = self if k == 0 else copy.copy(self)
            arm._as_arm(spec, rid)
            self.arms[spec.name] = arm
        from .collision import (
            CollisionChecker,  # it needs the world's bodies, so it comes after them
        )
        for arm in self.arms.values():
            arm.checker = CollisionChecker(arm)

    def _as_arm(self, spec: RobotSpec, robot_id: int):
        """This World's own robot, `spec`, loaded as `robot_id`, at its start configuration."""
        self.robot, self.robot_id = spec, robot_id
        self.link_names = self._link_names()
        self.joints = self._planning_joints()
        self.joint_indices = tuple(j.index for j in self.joints)
        self.ee_link = self._end_effector()
        self.tool = spec.tool
        self.gripper_joints = self._gripper_joints()
        self.start_conf = self._start_conf()
        self.attachment: Attachment | None = None
        self.parent_link = {j: self.joint_info_raw(j)[16] for j in self.link_names if j >= 0}
        self.rigid_part = {link: self._part_root(link) for link in self.link_names}
        # Links a held object may touch: the end effector's rigid part and the fingers'.
        hand = {self.rigid_part[self.ee_link]} | {self.rigid_part[j] for j in self.gripper_joints}
        self.hand_links = frozenset(link for link, root in self.rigid_part.items() if root in hand)
        self.set_conf(self.start_conf)
        self.set_fingers(spec.gripper.open)
        self.sweeps: dict = {}        # checks.Sweep's of the motions cfree tests asked about, by motion

    def arm(self, name: str) -> World:
        """The World of the robot `name` (this one's, or another's over the same client)."""
        try:
            return self.arms[name]
        except KeyError:
            raise KeyError(f"the scene has no robot {name!r} (its robots: {', '.join(self.arms)})") from None

    def arm_for(self, trajectory) -> World:
        """The World of the robot a trajectory moves (its `robot`; none named: this one)."""
        return self if trajectory.robot is None else self.arm(trajectory.robot)

    @property
    def others(self) -> tuple[World, ...]:
        """The other robots' Worlds: obstacles to this one, where they stand."""
        return tuple(a for a in self.arms.values() if a is not self)

    # ----------------------------------------------------------------------- building

    def _load_robot(self, spec: RobotSpec) -> int:
        p = self.p
        flags = p.URDF_USE_SELF_COLLISION | p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT if spec.self_collision else 0
        try:
            return p.loadURDF(spec.urdf, spec.base.position, spec.base.orientation, useFixedBase=True,
                              flags=flags, physicsClientId=self.client)
        except p.error as e:
            raise scene_error(self.scene, spec.loc_of("urdf"), f"pybullet cannot load {spec.urdf}: {e}") from None

    def _load_body(self, body: Body) -> int:
        p, cid = self.p, self.client
        shape = body.shape
        color = list(body.color or ((0.8, 0.5, 0.2, 1.0) if body.movable else (0.6, 0.6, 0.6, 1.0)))
        if isinstance(shape, Box):
            half = [s / 2 for s in shape.size]
            col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
            vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=color, physicsClientId=cid)
        elif isinstance(shape, Cylinder):
            col = p.createCollisionShape(p.GEOM_CYLINDER, radius=shape.radius, height=shape.height,
                                         physicsClientId=cid)
            vis = p.createVisualShape(p.GEOM_CYLINDER, radius=shape.radius, length=shape.height,
                                      rgbaColor=color, physicsClientId=cid)
        else:
            try:
                return p.loadURDF(shape.path, body.pose.position, body.pose.orientation, useFixedBase=True,
                                  globalScaling=shape.scale, physicsClientId=cid)
            except p.error as e:
                raise scene_error(self.scene, body.loc, f"pybullet cannot load {shape.path}: {e}") from None
        return p.createMultiBody(body.mass, col, vis, body.pose.position, body.pose.orientation,
                                 physicsClientId=cid)

    def _link_names(self) -> dict[int, str]:
        p, rid, cid = self.p, self.robot_id, self.client
        names = {-1: p.getBodyInfo(rid, physicsClientId=cid)[0].decode()}
        for j in range(p.getNumJoints(rid, physicsClientId=cid)):
            names[j] = p.getJointInfo(rid, j, physicsClientId=cid)[12].decode()
        return names

    def joint_info_raw(self, index: int):
        return self.p.getJointInfo(self.robot_id, index, physicsClientId=self.client)

    def _joint_index(self, name: str, key: str) -> int:
        by_name = {self.joint_info_raw(j)[1].decode(): j for j in self.link_names if j >= 0}
        if name not in by_name:
            movable = [n for n, j in by_name.items() if self.joint_info_raw(j)[2] != self.p.JOINT_FIXED]
            raise scene_error(self.scene, self.robot.loc_of(key), f"{self._who} has no joint {name!r}",
                              hint=f"its moving joints: {', '.join(movable)}")
        return by_name[name]

    def _planning_joints(self) -> tuple[JointInfo, ...]:
        p, spec = self.p, self.robot
        fingers = set(spec.gripper.joints)
        if spec.joints is not None:
            indices = [self._joint_index(n, f"joints[{i}]") for i, n in enumerate(spec.joints)]
        else:
            indices = [j for j in self.link_names if j >= 0 and self.joint_info_raw(j)[2] != p.JOINT_FIXED
                       and self.joint_info_raw(j)[1].decode() not in fingers]
        kinds = {p.JOINT_REVOLUTE: "revolute", p.JOINT_PRISMATIC: "prismatic"}
        vel = _per_joint(spec.max_velocity, len(indices))
        acc = _per_joint(spec.max_acceleration, len(indices))
        if (vel and len(vel) != len(indices)) or (acc and len(acc) != len(indices)):
            key = "max_velocity" if vel and len(vel) != len(indices) else "max_acceleration"
            raise scene_error(self.scene, spec.loc_of(key), f"{key} gives {len(vel if key == 'max_velocity' else acc)}"
                              f" values for {len(indices)} planning joints")
        known_v, known_a = dict(spec.known_velocity), dict(spec.known_acceleration)
        joints = []
        for k, index in enumerate(indices):
            info = self.joint_info_raw(index)
            name = info[1].decode()
            if info[2] not in kinds:
                raise scene_error(self.scene, spec.loc_of(f"joints[{k}]"),
                                  f"joint {name!r} is neither revolute nor prismatic: it cannot be planned")
            lower, upper = info[8], info[9]
            if lower > upper:          # pybullet's mark of a continuous joint
                lower, upper = -math.pi, math.pi
            v = vel[k] if vel else known_v.get(name, info[11] if info[11] > 0 else DEFAULT_VELOCITY)
            a = acc[k] if acc else known_a.get(name, ACCELERATION_PER_VELOCITY * v)
            joints.append(JointInfo(name, index, kinds[info[2]], lower, upper, v, a))
        return tuple(joints)

    @property
    def _who(self) -> str:
        """How messages name this World's robot."""
        return "the robot" if len(self.scene.robots) == 1 else f"robot {self.robot.name!r}"

    def _end_effector(self) -> int:
        spec = self.robot
        if spec.end_effector is None:
            return max(self.link_names)
        for index, name in self.link_names.items():
            if name == spec.end_effector:
                return index
        raise scene_error(self.scene, spec.loc_of("end_effector"), f"{self._who} has no link {spec.end_effector!r}",
                          hint=f"its links: {', '.join(self.link_names.values())}")

    def _gripper_joints(self) -> tuple[int, ...]:
        return tuple(self._joint_index(n, f"gripper.joints[{i}]")
                     for i, n in enumerate(self.robot.gripper.joints))

    def _start_conf(self) -> Conf:
        spec = self.robot
        n = len(self.joints)
        if spec.start is not None:
            if len(spec.start) != n:
                raise scene_error(self.scene, spec.loc_of("start"),
                                  f"'start' gives {len(spec.start)} values for {n} planning joints",
                                  hint="planning joints: " + ", ".join(j.name for j in self.joints))
            conf, keys = list(spec.start), [f"start[{i}]" for i in range(n)]
        else:
            home = spec.home if spec.home is not None and len(spec.home) == n else None
            conf = list(home) if home else [min(max(0.0, j.lower), j.upper) for j in self.joints]
            keys = ["start"] * n
            position = {j.name: i for i, j in enumerate(self.joints)}
            for name, value in spec.start_named:
                if name in position:
                    conf[position[name]] = value
                    keys[position[name]] = f"start.{name}"
                else:       # a joint that does not plan: held at this value throughout
                    index = self._joint_index(name, f"start.{name}")
                    self.p.resetJointState(self.robot_id, index, value, physicsClientId=self.client)
        for joint, value, key in zip(self.joints, conf, keys):
            if not joint.lower - 1e-9 <= value <= joint.upper + 1e-9:
                raise scene_error(self.scene, spec.loc_of(key),
                                  f"the start value {value:g} of joint {joint.name!r} is outside its limits",
                                  expected=f"a value from {joint.lower:g} to {joint.upper:g}")
        return tuple(float(v) for v in conf)

    def _part_root(self, link: int) -> int:
        """The first link at or above `link` not joined to its parent by a fixed joint (-1: the base).

        Links joined by fixed joints move as one rigid part (Panda's link 8, hand and grasp target)."""
        while link >= 0 and self.joint_info_raw(link)[2] == self.p.JOINT_FIXED:
            link = self.parent_link[link]
        return link

    # ----------------------------------------------------------------------- state

    @property
    def lower(self) -> Conf:
        return tuple(j.lower for j in self.joints)

    @property
    def upper(self) -> Conf:
        return tuple(j.upper for j in self.joints)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    def conf(self) -> Conf:
        states = self.p.getJointStates(self.robot_id, self.joint_indices, physicsClientId=self.client)
        return tuple(s[0] for s in states)

    def set_conf(self, q: Sequence[float]):
        self.p.resetJointStatesMultiDof(self.robot_id, self.joint_indices, [(v,) for v in q],
                                        physicsClientId=self.client)
        if self.attachment is not None:
            self._carry()

    def within_limits(self, q: Sequence[float], tolerance: float = 1e-9) -> bool:
        return all(j.lower - tolerance <= v <= j.upper + tolerance for j, v in zip(self.joints, q))

    def pose(self, name: str) -> Pose:
        pos, orn = self.p.getBasePositionAndOrientation(self.body_ids[name], physicsClientId=self.client)
        return Pose.of(pos, orn)

    def set_pose(self, name: str, pose: Pose):
        self.p.resetBasePositionAndOrientation(self.body_ids[name], pose.position, pose.orientation,
                                               physicsClientId=self.client)

    def link_pose(self, link: int, q: Sequence[float] | None = None) -> Pose:
        """Forward kinematics: a link's frame in the world, now or at q (the arm is left as it was)."""
        if q is not None:
            with self.saved():
                self.set_conf(q)
                return self.link_pose(link)
        state = self.p.getLinkState(self.robot_id, link, computeForwardKinematics=1, physicsClientId=self.client)
        return Pose.of(state[4], state[5])

    def tool_pose(self, q: Sequence[float] | None = None) -> Pose:
        """Forward kinematics: the tool frame in the world, now or at q."""
        return self.link_pose(self.ee_link, q) * self.tool

    def fingers(self) -> tuple[float, ...]:
        if not self.gripper_joints:         # pybullet answers no joints with None
            return ()
        states = self.p.getJointStates(self.robot_id, self.gripper_joints, physicsClientId=self.client)
        return tuple(s[0] for s in states)

    def set_fingers(self, values: Sequence[float]):
        for index, value in zip(self.gripper_joints, values):
            self.p.resetJointState(self.robot_id, index, value, physicsClientId=self.client)

    # ----------------------------------------------------------------------- holding

    def attachment_for(self, body: str, tool_in_object: Pose, width: float | None = None) -> Attachment:
        """The attachment of a grasp given as the tool's pose in the object's frame, the fingers
        closed to `width` (the object's extent between them; None: left open)."""
        gripper = self.robot.gripper
        fingers = gripper.closed(width) if width is not None and gripper.joints else ()
        return Attachment(body, self.link_names[self.ee_link], self.tool * tool_in_object.inverse(), fingers)

    def attach(self, attachment: Attachment):
        if attachment.body not in self.movable:
            raise ValueError(f"{attachment.body!r} is not a movable object of the scene")
        if self.attachment is not None:
            self.detach()
        self._hold(attachment)
        self._carry()

    def _hold(self, attachment: Attachment):
        self.attachment = attachment
        self.checker.hold(self.body_ids[attachment.body])
        if attachment.fingers:
            self.set_fingers(attachment.fingers)

    def detach(self):
        if self.attachment is not None:
            self.checker.release(self.body_ids[self.attachment.body])
            if self.attachment.fingers:
                self.set_fingers(self.robot.gripper.open)
            self.attachment = None

    def _carry(self):
        a = self.attachment
        self.set_pose(a.body, self.link_pose(self.ee_link) * a.object_in_link)

    # ----------------------------------------------------------------------- save and restore

    def snapshot(self) -> Snapshot:
        others = tuple((a.robot.name, a.conf(), a.attachment) for a in self.others) if len(self.arms) > 1 else ()
        return Snapshot(self.conf(), tuple((n, self.pose(n)) for n in self.movable), self.attachment, others)

    def restore(self, snap: Snapshot):
        if snap.attachment != self.attachment:   # re-filtering collisions costs: only when it changed
            self.detach()
        for name, pose in snap.poses:
            self.set_pose(name, pose)
        if snap.attachment is not None and self.attachment is None:
            self._hold(snap.attachment)
        for name, conf, attachment in snap.others:
            arm = self.arms[name]
            if arm.attachment != attachment:
                arm.detach()
                if attachment is not None:
                    arm._hold(attachment)
            arm.set_conf(conf)
        self.set_conf(snap.conf)

    @contextmanager
    def saved(self) -> Iterator[World]:
        """Whatever the block moves is put back when it ends, even on an exception."""
        snap = self.snapshot()
        try:
            yield self
        finally:
            self.restore(snap)

    @contextmanager
    def placed(self, poses: dict[str, Pose] | None = None, attachment: Attachment | None = None,
               conf: Sequence[float] | None = None, park_others: bool = False,
               arms: dict[str, Sequence[float]] | None = None,
               holding: dict[str, Attachment] | None = None) -> Iterator[World]:
        """The world with these objects at these poses (and this object held), restored afterwards;
        `arms`: other robots at these configurations, `holding`: other robots holding these
        (what a robot holds moves with it).

        With `park_others`, every movable object neither listed nor held is moved far away, out of
        every query: a stream that is told where the obstacles are ignores the rest."""
        poses = poses or {}
        with self.saved():
            self.detach()
            for name, pose in poses.items():
                self.set_pose(name, pose)
            for name, held in (holding or {}).items():
                self.arm(name).attach(held)
            for name, q in (arms or {}).items():
                self.arm(name).set_conf(q)
            if park_others:
                held = {attachment.body} if attachment else set()
                held |= {a.attachment.body for a in self.others if a.attachment is not None}
                for k, name in enumerate(n for n in self.movable if n not in poses and n not in held):
                    self.set_pose(name, Pose.translation(PARKING + 10.0 * k, PARKING, -PARKING))
            if conf is not None:
                self.set_conf(conf)
            if attachment is not None:
                self.attach(attachment)
            yield self

    def close(self):
        self._finalizer()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _per_joint(value, n: int) -> tuple[float, ...] | None:
    if value is None:
        return None
    if isinstance(value, (int, float)):
        return (float(value),) * n
    return tuple(value)


def _disconnect(p, client: int):
    with suppress(p.error):     # the client is gone already
        p.disconnect(physicsClientId=client)
