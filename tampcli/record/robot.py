"""The motion of a robot plan, as Foxglove-ready run-file channels.

    segments = execution(plan)                       # tampcli/geometry/execution.py
    frames = frames_from_segments(world, segments)   # sampled every 50 ms
    write_run(path, plan, inputs, channels=robot_channels(scene, world, frames, segments=segments))

A `Frame` is one sampled moment: every joint's position by name and every movable object's
world pose. `frames_from_segments` makes them by kinematic playback of the plan's timeline;
`tamp replay` makes them from a physics simulation. The fingers close on an object (to its width)
while the arm waits at the grasp, and open again at the release. Either way `robot_channels` turns them into
`/tf` (every link and object frame), `/joint_states`, `/scene` (what to draw in those frames),
`/trajectory` (the planned motions) and `/attachments` (grasps and releases); docs/run-format.md
describes them. Both functions leave the world as they found it.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from ..geometry.approach import GRIP_SECONDS
from ..geometry.poses import Pose
from . import schemas as s
from .writer import Channel

PERIOD = 0.05                  # seconds between frames, as trajectories sample (geometry/trajectory.py)
_SAME_TIME = 1e-9              # seconds: segment ends and starts this close are one moment
_ROBOT_COLOR = (0.85, 0.85, 0.85, 1.0)     # when the URDF gives its links no color
_MOVABLE_COLOR = (0.8, 0.5, 0.2, 1.0)      # the world's own defaults (geometry/world.py)
_FIXED_COLOR = (0.6, 0.6, 0.6, 1.0)


@dataclass(frozen=True)
class Frame:
    time: float                      # seconds on the run's clock
    joints: dict[str, float]         # joint name -> position (the planning joints, and the fingers)
    poses: dict[str, Pose]           # every movable object -> its world pose
    step: int | None                 # the plan step moving at this moment
    holding: str | None              # the object in the hand (several robots: in the first that holds one)
    # several robots: robot -> the object in its hand; the joints' names are then "<robot>/<joint>"
    hands: dict[str, str | None] | None = None

    def held_by(self, robot: str) -> str | None:
        return self.holding if self.hands is None else self.hands.get(robot)


def joint_prefix(arm) -> str:
    """What goes before an arm's joint and link names in frames and run files: its robot's name
    and a slash in a scene of several robots, nothing in a scene of one."""
    return f"{arm.robot.name}/" if len(arm.arms) > 1 else ""


# ----------------------------------------------------------------------------- kinematic playback

def frames_from_segments(world, segments: Sequence, period: float = PERIOD) -> list[Frame]:
    """The timeline played back kinematically: each segment sampled every `period` seconds and at
    its end, the held object carried by the hand (grasped at a pick's retreat, left at a place's
    release pose), the objects starting at their scene poses. Times strictly increase: where one
    segment ends and the next starts, the frame is the next one's (so a grasp shows at once)."""
    if not period > 0:
        raise ValueError(f"the frame period must be positive, not {period}")
    frames: list[Frame] = []
    with world.saved():
        for arm in world.arms.values():
            arm.detach()
        for body in world.scene.movable:
            world.set_pose(body.name, body.pose)
        for together in _at_once(segments):
            first = together[0]
            moving = []                 # (arm, segment, fingers before, fingers after)
            for segment in together:
                arm = world.arm_for(segment.trajectory)
                before = arm.fingers()
                _enter(arm, segment)
                moving.append((arm, segment, before, arm.fingers()))
            for t in _sample_times(first.trajectory.duration, period):
                for arm, segment, before, after in moving:
                    trajectory = segment.trajectory
                    arm.set_conf(_planning_conf(arm, trajectory.joint_names, trajectory.at(trajectory.times[0] + t)))
                    if before != after:     # the fingers close or open while the arm waits (approach.py)
                        u = min(1.0, t / GRIP_SECONDS)
                        arm.set_fingers([a + (b - a) * u for a, b in zip(before, after)])
                frame = _frame(world, first.start_time + t, first.step)
                if frames and frame.time - frames[-1].time <= _SAME_TIME:
                    frames[-1] = frame
                else:
                    frames.append(frame)
            for arm, _, _, after in moving:
                arm.set_fingers(after)
        for arm in world.others:
            arm.detach()
            arm.set_conf(arm.start_conf)
            arm.set_fingers(arm.robot.gripper.open)
    return frames


def _at_once(segments: Sequence) -> list[list]:
    """The segments in groups that move at once: a team motion's parts together, any other alone."""
    groups: list[list] = []
    for segment in segments:
        team = segment.team
        if team is not None and groups and groups[-1][0].team is team:
            groups[-1].append(segment)
        else:
            groups.append([segment])
    return groups


def _sample_times(duration: float, period: float) -> list[float]:
    # a sample a hair before the end (duration / period just above a whole number) is the end's
    times = [k * period for k in range(math.ceil(duration / period - 1e-6))]
    return [*times, duration] if times else [duration]


def _enter(world, segment) -> None:
    """What the hand does as the segment starts: release, grasp, or carry on."""
    if segment.released is not None:
        name, pose = segment.released
        world.detach()
        if segment.handover is None:      # handed over: it stays in the other hand
            world.set_pose(name, pose)
    if segment.grasped is not None:
        name, pose = segment.grasped
        world.detach()
        world.set_pose(name, pose)
        world.set_conf(_planning_conf(world, segment.trajectory.joint_names, segment.trajectory.start))
        world.attach(segment.attachment or _attachment_here(world, name))
    elif segment.holding is None:
        world.detach()
    elif world.attachment is None or world.attachment.body != segment.holding:
        # a timeline that starts with the object in hand: its grasp is the trajectory's
        world.attach(segment.attachment or _attachment_here(world, segment.holding))


def _attachment_here(world, name: str):
    """The object held where it is now, relative to the hand (a hand-made trajectory names none)."""
    from ..geometry.world import Attachment

    return Attachment(name, world.link_names[world.ee_link], world.link_pose(world.ee_link).inverse() * world.pose(name))


def _planning_conf(world, names: Sequence[str], row: Sequence[float]) -> tuple[float, ...]:
    if tuple(names) == world.joint_names:
        return tuple(row)
    conf = dict(zip(world.joint_names, world.conf()))
    unknown = [n for n in names if n not in conf]
    if unknown:
        raise ValueError(f"the trajectory moves {', '.join(unknown)}, which the world does not plan "
                         f"(its joints: {', '.join(world.joint_names)})")
    conf.update(zip(names, row))
    return tuple(conf[n] for n in world.joint_names)


def _frame(world, time: float, step: int | None) -> Frame:
    """Every robot's joints (by `joint_prefix`ed name) and hand, every object's pose, as they are now."""
    joints, hands = {}, {}
    for arm in world.arms.values():
        prefix = joint_prefix(arm)
        joints.update((prefix + n, v) for n, v in zip(arm.joint_names, arm.conf()))
        joints.update((prefix + n, v) for n, v in _finger_state(arm).items())
        hands[arm.robot.name] = arm.attachment.body if arm.attachment is not None else None
    held = next((h for h in hands.values() if h is not None), None)
    return Frame(time, joints, {name: world.pose(name) for name in world.movable}, step, held,
                 hands if len(hands) > 1 else None)


def _finger_state(world) -> dict[str, float]:
    """The finger joints' positions: the world's save and restore covers only the planning joints."""
    p = world.p
    return {name: p.getJointState(world.robot_id, index, physicsClientId=world.client)[0]
            for name, index in zip(world.robot.gripper.joints, world.gripper_joints)}


def _restore_fingers(world, fingers: dict[str, float]) -> None:
    for index, value in zip(world.gripper_joints, fingers.values()):
        world.p.resetJointState(world.robot_id, index, value, physicsClientId=world.client)


def _joint_indices(world) -> dict[str, int]:
    """Every moving joint of the robot by name (fixed joints cannot be set)."""
    p = world.p
    out = {}
    for j in world.link_names:
        if j >= 0:
            info = world.joint_info_raw(j)
            if info[2] != p.JOINT_FIXED:
                out[info[1].decode()] = j
    return out


# ----------------------------------------------------------------------------- channels

def robot_channels(scene, world, frames: Sequence[Frame], *, segments: Sequence | None = None,
                   prefix: str = "") -> list[Channel]:
    """The robot channels of `frames` (and of `segments`, the planned motions, if given).

    `prefix` ("/sim", say) goes before every topic and, without its slash, before every frame
    name but the world's, so that a second robot (a replay beside the plan) has its own frames
    in the same 3D view."""
    bare = prefix.strip("/")
    topic, name = ("/" + bare, bare + "/") if bare else ("", "")
    frames = sorted(frames, key=lambda f: f.time)
    tf, joint_states, grasps = _per_frame(world, frames, name)
    channels = [
        Channel(topic + s.TF_TOPIC, s.FRAME_TRANSFORMS, tf),
        Channel(topic + s.JOINT_STATES_TOPIC, s.JOINT_STATES, joint_states),
        Channel(topic + s.SCENE_TOPIC, s.SCENE_UPDATE, [(0, _scene_update(scene, world, name))]),
    ]
    if segments is not None:
        channels.append(Channel(topic + s.TRAJECTORY_TOPIC, s.TRAJECTORY,
                                [(_ns(group[0].start_time), _trajectory_message(group))
                                 for group in _at_once(segments)]))
    channels.append(Channel(topic + s.ATTACHMENTS_TOPIC, s.ATTACHMENT, grasps))
    return channels


def _per_frame(world, frames: Sequence[Frame], name: str):
    """/tf, /joint_states and /attachments: the world posed at each frame in turn, then put back."""
    arms = list(world.arms.values())
    tf, joint_states, grasps = [], [], []
    previous: Frame | None = None
    previous_hands: dict[str, Pose] = {}
    fingers = {arm.robot.name: _finger_state(arm) for arm in arms}
    indices = {arm.robot.name: {joint_prefix(arm) + n: j for n, j in _joint_indices(arm).items()} for arm in arms}
    every = {joint: (arm, j) for arm in arms for joint, j in indices[arm.robot.name].items()}
    with world.saved():
        try:
            bases = {arm.robot.name: _base_link_pose(arm) for arm in arms}
            for frame in frames:
                for joint, value in frame.joints.items():
                    if joint not in every:
                        raise ValueError(f"frame at {frame.time:g} s sets joint {joint!r}, which the robot "
                                         "does not have")
                    arm, index = every[joint]
                    arm.p.resetJointState(arm.robot_id, index, value, physicsClientId=arm.client)
                ns = _ns(frame.time)
                stamp = _stamp(ns)
                transforms, hands = [], {}
                for arm in arms:
                    prefix, robot = joint_prefix(arm), arm.robot.name
                    link_poses = _link_poses(arm, bases[robot])
                    transforms += [_transform(stamp, name + prefix + link, pose) for link, pose in link_poses.items()]
                    ee_name = arm.link_names[arm.ee_link]
                    hands[robot] = hand = link_poses[ee_name]
                    grasps += _hand_events(previous, previous_hands.get(robot), frame, hand, prefix + ee_name, ns,
                                           robot)
                transforms += [_transform(stamp, name + obj, pose) for obj, pose in sorted(frame.poses.items())]
                tf.append((ns, {"transforms": transforms}))
                names = list(frame.joints)
                message = {"timestamp": stamp, "name": names, "position": [frame.joints[n] for n in names],
                           "step": frame.step, "holding": frame.holding}
                if frame.hands is not None:
                    message["hands"] = dict(frame.hands)
                joint_states.append((ns, message))
                previous, previous_hands = frame, hands
        finally:
            for arm in arms:
                _restore_fingers(arm, fingers[arm.robot.name])
    return tf, joint_states, grasps


def _link_poses(arm, base: Pose) -> dict[str, Pose]:
    """Every link of the arm's robot where it is now, by link name."""
    links = sorted(i for i in arm.link_names if i >= 0)
    states = arm.p.getLinkStates(arm.robot_id, links, computeForwardKinematics=1, physicsClientId=arm.client)
    out = {arm.link_names[-1]: base}
    out.update((arm.link_names[i], Pose.of(st[4], st[5])) for i, st in zip(links, states))
    return out


def _hand_events(previous: Frame | None, before_hand: Pose | None, frame: Frame, hand: Pose, link: str,
                 ns: int, robot: str) -> list[tuple[int, dict]]:
    """A release and/or a grasp where the hand of `robot` changes its load. The grasp is read off
    the frames (the object's pose relative to the hand), so simulated frames give it as planned ones do."""
    before = previous.held_by(robot) if previous is not None else None
    holding = frame.held_by(robot)
    if before == holding:
        return []
    out = []
    stamp = _stamp(ns)
    if before is not None:
        # how it hung: the last frame that held it; where it was left: this one
        grasp = before_hand.inverse() * previous.poses[before]
        out.append((ns, {"timestamp": stamp, "event": "release", "object": before, "link": link,
                         "grasp": _pose_json(grasp), "pose": _pose_json(frame.poses.get(before, previous.poses[before])),
                         "step": frame.step}))
    if holding is not None:
        pose = frame.poses[holding]
        out.append((ns, {"timestamp": stamp, "event": "grasp", "object": holding, "link": link,
                         "grasp": _pose_json(hand.inverse() * pose), "pose": _pose_json(pose), "step": frame.step}))
    return out


def _link_frame(p, body: int, link: int, cid: int, inertial: bool = True) -> Pose:
    """A link's frame in the world: its URDF frame, or for the base without `inertial` the
    inertial frame pybullet places bodies by (what World.pose reports)."""
    if link >= 0:
        state = p.getLinkState(body, link, computeForwardKinematics=1, physicsClientId=cid)
        return Pose.of(state[4], state[5])
    if inertial:
        return _urdf_base_pose(p, body, cid)
    return Pose.of(*p.getBasePositionAndOrientation(body, physicsClientId=cid))


def _base_link_pose(world) -> Pose:
    """The robot base's URDF frame: pybullet reports the base's inertial frame instead."""
    return _urdf_base_pose(world.p, world.robot_id, world.client)


def _urdf_base_pose(p, body: int, cid: int) -> Pose:
    position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=cid)
    info = p.getDynamicsInfo(body, -1, physicsClientId=cid)
    return Pose.of(position, orientation) * Pose.of(info[3], info[4]).inverse()


# ----------------------------------------------------------------------------- messages

def _ns(seconds: float) -> int:
    return max(0, round(seconds * s.SECOND))


def _stamp(ns: int) -> dict:
    return {"sec": ns // s.SECOND, "nsec": ns % s.SECOND}


def _vector(v) -> dict:
    return {"x": v[0], "y": v[1], "z": v[2]}


def _quaternion(q) -> dict:
    return {"x": q[0], "y": q[1], "z": q[2], "w": q[3]}


def _pose_json(pose: Pose) -> dict:
    return {"position": _vector(pose.position), "orientation": _quaternion(pose.orientation)}


def _color(rgba) -> dict:
    r, g, b, *a = rgba
    return {"r": r, "g": g, "b": b, "a": a[0] if a else 1.0}


def _transform(stamp: dict, child: str, pose: Pose) -> dict:
    return {"timestamp": stamp, "parent_frame_id": s.WORLD_FRAME, "child_frame_id": child,
            "translation": _vector(pose.position), "rotation": _quaternion(pose.orientation)}


def _trajectory_message(group: Sequence) -> dict:
    """One motion's message: a segment's, or a team motion's with every robot's joints
    (`<robot>/<joint>` columns), `robots` and each one's `hands`."""
    segment = group[0]
    trajectory = segment.trajectory if len(group) == 1 else segment.team.combined()
    offset = segment.start_time - (trajectory.times[0] if trajectory.times else 0.0)
    attachment = segment.attachment
    out = {"step": segment.step, "action": segment.action, "kind": segment.kind,
           "joint_names": list(trajectory.joint_names), "positions": [list(row) for row in trajectory.positions],
           "times": [offset + t for t in trajectory.times], "holding": segment.holding,
           "attachment": attachment.to_json() if attachment is not None else None}
    if len(group) > 1:
        out["holding"] = next((g.holding for g in group if g.holding is not None), None)
        out["attachment"] = next((g.attachment.to_json() for g in group if g.attachment is not None), None)
        out["robots"] = [g.robot for g in group]
        out["hands"] = {g.robot: g.holding for g in group}
        return {**out, **_motion_fields(segment.team.motion)}
    if trajectory.robot is not None:
        out["robot"] = trajectory.robot
    return {**out, **_motion_fields(trajectory.motion)}


def _motion_fields(motion: dict | None) -> dict:
    """How a planned motion was made (geometry/motion.py), the fields it has of the schema's."""
    if not motion:
        return {}
    return {key: motion[key] for key in ("planner", "optimiser", "iterations", "costs", "min_clearance", "timing")
            if key in motion}


# ----------------------------------------------------------------------------- the scene

def _scene_update(scene, world, name: str) -> dict:
    """Everything to draw: fixed bodies in the world frame, objects and robot links in their own
    (frame-locked, so they move as /tf moves those frames)."""
    from ..geometry.scene import Box, Cylinder

    stamp = _stamp(0)
    entities = []
    for body in scene.fixed:
        color = body.color or _FIXED_COLOR
        if isinstance(body.shape, (Box, Cylinder)):
            shapes = _primitive(body.shape, body.pose, color)
        else:       # a URDF: its links where they stand, in the world frame
            shapes = _urdf_body_shapes(world, world.body_ids[body.name], color)
        entities.append(_entity(stamp, s.WORLD_FRAME, body.name, False, "fixed", *shapes))
    for body in scene.movable:
        color = body.color or _MOVABLE_COLOR
        if isinstance(body.shape, (Box, Cylinder)):
            shapes = _primitive(body.shape, Pose(), color)
        else:       # in the frame /tf moves: pybullet's base frame, as world.pose reports it
            shapes = _link_shapes(world, world.body_ids[body.name], -1, color, inertial=False)
        entities.append(_entity(stamp, name + body.name, body.name, True, "movable", *shapes))
    for arm in world.arms.values():
        colors, prefix = _link_colors(arm), joint_prefix(arm)
        for index, link in sorted(arm.link_names.items()):
            shapes = _link_shapes(arm, arm.robot_id, index, colors.get(index, _ROBOT_COLOR))
            if any(shapes):
                entities.append(_entity(stamp, name + prefix + link, f"{arm.robot.name}/{link}", True, "robot", *shapes))
    return {"deletions": [], "entities": entities}


def _entity(stamp: dict, frame_id: str, entity_id: str, locked: bool, kind: str, cubes, cylinders, models) -> dict:
    return {"timestamp": stamp, "frame_id": frame_id, "id": entity_id, "lifetime": {"sec": 0, "nsec": 0},
            "frame_locked": locked, "metadata": [{"key": "kind", "value": kind}], "arrows": [], "cubes": cubes,
            "spheres": [], "cylinders": cylinders, "lines": [], "triangles": [], "texts": [], "models": models}


def _cube(pose: Pose, size, color) -> dict:
    return {"pose": _pose_json(pose), "size": _vector(size), "color": _color(color)}


def _cylinder(pose: Pose, radius: float, height: float, color) -> dict:
    return {"pose": _pose_json(pose), "size": _vector((2 * radius, 2 * radius, height)),
            "bottom_scale": 1.0, "top_scale": 1.0, "color": _color(color)}


def _model(pose: Pose, scale, color, mesh: tuple[str, str]) -> dict:
    media_type, data = mesh
    return {"pose": _pose_json(pose), "scale": _vector(scale), "color": _color(color), "override_color": True,
            "url": "", "media_type": media_type, "data": data}


def _primitive(shape, pose: Pose, color) -> tuple[list, list, list]:
    from ..geometry.scene import Box

    if isinstance(shape, Box):
        return [_cube(pose, shape.size, color)], [], []
    return [], [_cylinder(pose, shape.radius, shape.height, color)], []


def _link_colors(world) -> dict[int, tuple]:
    """Each robot link's URDF color (its first visual's)."""
    out = {}
    for shape in world.p.getVisualShapeData(world.robot_id, physicsClientId=world.client):
        out.setdefault(shape[1], tuple(shape[7]))
    return out


def _urdf_body_shapes(world, body: int, color) -> tuple[list, list, list]:
    p, cid = world.p, world.client
    shapes: tuple[list, list, list] = ([], [], [])
    for link in range(-1, p.getNumJoints(body, physicsClientId=cid)):
        frame = _link_frame(p, body, link, cid)
        for placed, local in zip(shapes, _link_shapes(world, body, link, color)):
            placed += [{**shape, "pose": _pose_json(frame * _pose_of(shape["pose"]))} for shape in local]
    return shapes


def _pose_of(data: dict) -> Pose:
    v, q = data["position"], data["orientation"]
    return Pose((v["x"], v["y"], v["z"]), (q["x"], q["y"], q["z"], q["w"]))


def _link_shapes(world, body: int, link: int, color, inertial: bool = True) -> tuple[list, list, list]:
    """A link's collision shapes as primitives in the link's URDF frame (cubes, cylinders,
    models): cylinders as cylinders, a mesh Foxglove reads as a model with the file embedded,
    everything else as its bounding box (other meshes: the box of their vertices).

    pybullet gives each collision shape's frame relative to the link's inertial frame; with
    `inertial` the box is moved into the URDF frame, else it stays in pybullet's base frame."""
    p, cid = world.p, world.client
    offset = Pose()
    if inertial:
        info = p.getDynamicsInfo(body, link, physicsClientId=cid)
        offset = Pose.of(info[3], info[4])
    cubes, cylinders, models = [], [], []
    for shape in p.getCollisionShapeData(body, link, physicsClientId=cid):
        kind, dims, file_name = shape[2], shape[3], shape[4]
        local = offset * Pose.of(shape[5], shape[6])
        if kind == p.GEOM_CYLINDER:
            cylinders.append(_cylinder(local, dims[1], dims[0], color))
            continue
        mesh = _mesh_data(file_name.decode(errors="replace")) if kind == p.GEOM_MESH else None
        if mesh is not None:
            models.append(_model(local, dims, color, mesh))
            continue
        box = _shape_box(p, kind, dims, file_name)
        if box is None:
            box = _box_from_aabb(world, body, link, _link_frame(p, body, link, cid, inertial) * local)
        if box is not None:
            center, size = box
            cubes.append(_cube(local * Pose(center), size, color))
    return cubes, cylinders, models


def _shape_box(p, kind: int, dims, file_name: bytes):
    """(centre, size) of a collision shape in its own frame, or None when it cannot be told."""
    if kind == p.GEOM_BOX:
        return (0.0, 0.0, 0.0), tuple(dims)
    if kind == p.GEOM_SPHERE:
        return (0.0, 0.0, 0.0), (2 * dims[0],) * 3
    if kind == p.GEOM_CAPSULE:
        return (0.0, 0.0, 0.0), (2 * dims[1], 2 * dims[1], dims[0] + 2 * dims[1])
    if kind == p.GEOM_MESH:
        bounds = _mesh_bounds(file_name.decode(errors="replace"))
        if bounds is None:
            return None
        lo, hi = bounds
        scale = tuple(dims)
        corners = [lo[i] * scale[i] for i in range(3)], [hi[i] * scale[i] for i in range(3)]
        lo, hi = [min(a, b) for a, b in zip(*corners)], [max(a, b) for a, b in zip(*corners)]
        return tuple((a + b) / 2 for a, b in zip(lo, hi)), tuple(b - a for a, b in zip(lo, hi))
    return None


# mesh files Foxglove's 3D panel draws from embedded data, by suffix
MESH_MEDIA_TYPES = {".obj": "model/obj", ".stl": "model/stl", ".dae": "model/vnd.collada+xml",
                    ".glb": "model/gltf-binary"}
MAX_MESH_BYTES = 4 * 2**20     # a larger mesh file is drawn as its bounding box: run files stay small


@cache
def _mesh_data(path: str) -> tuple[str, str] | None:
    """(media type, base64 text: JSON's form of Foxglove's bytes) of a mesh file to embed, or None."""
    import base64

    media_type = MESH_MEDIA_TYPES.get(Path(path).suffix.lower())
    if media_type is None:
        return None
    try:
        if Path(path).stat().st_size > MAX_MESH_BYTES:
            return None
        data = Path(path).read_bytes()
    except OSError:
        return None
    return media_type, base64.b64encode(data).decode("ascii")


@cache
def _mesh_bounds(path: str):
    """The bounding box of an OBJ file's vertices; None for other formats or unreadable files."""
    if not path.lower().endswith(".obj"):
        return None
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    try:
        with Path(path).open(encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.startswith("v "):
                    xyz = [float(c) for c in line.split()[1:4]]
                    lo = [min(a, b) for a, b in zip(lo, xyz)]
                    hi = [max(a, b) for a, b in zip(hi, xyz)]
    except (OSError, ValueError):
        return None
    return (tuple(lo), tuple(hi)) if lo[0] <= hi[0] else None


def _box_from_aabb(world, body: int, link: int, shape_frame: Pose):
    """pybullet's world-axis box of the link, taken into the shape's frame: larger than the shape
    unless the link is axis-aligned, but never smaller (for meshes tamp cannot read)."""
    lo, hi = world.p.getAABB(body, link, physicsClientId=world.client)
    to_shape = shape_frame.inverse()
    points = [to_shape.apply((x, y, z)) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    low = [min(pt[i] for pt in points) for i in range(3)]
    high = [max(pt[i] for pt in points) for i in range(3)]
    return tuple((a + b) / 2 for a, b in zip(low, high)), tuple(b - a for a, b in zip(low, high))


def scene_of_run(run, folder: Path | None = None):
    """(Scene, where it came from) of a robot run, or None when the run attaches no scene.

    The attached scene is data from elsewhere: its URDF names resolve in pybullet_data, or in
    `folder` when the caller names one (the folder of the stream code the user gave), never in a
    folder the run names (tampcli.geometry.scene_file.UrdfFiles)."""
    from ..geometry.scene_file import parse_scene

    attached = run.inputs.get("scene")
    if attached is None:
        return None
    return parse_scene(attached.text, f"{run.path}[{attached.name}]", folder, attached=True), f"attached {attached.name}"

