"""Re-simulating a robot plan with physics: does what the planner drew also happen?

The planner checks its motions kinematically: the arm passes through free configurations and a
placed object is put down where a stable placement was sampled. `simulate` runs the same
timeline (`geometry.execution`) in a fresh pybullet world with gravity on: the arm tracks each
trajectory with its joints' position motors (at their real force limits), and a released object
is left to gravity. A hand with fingers holds by friction: the fingers close on the object with
the gripper's force (the scene's `force`, by default robots.py's: the Panda's datasheet 70 N)
against pads of `PAD_FRICTION`, so a grasp off the object's centre, or too weak for its weight,
lets it slip. A suction tool holds by a fixed constraint between the tool and the object, as
strong as the gripper's force (`CONSTRAINT_FORCE` when it gives none). What goes wrong is reported as `Event`s: an
object that falls, tips over, slips in the hand or comes to rest away from where the plan put
it, a grasp that closes on nothing, the arm touching a fixed body. (rendering.py draws the frames.)
"""
from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from ..geometry.approach import GRIP_SECONDS
from ..geometry.execution import Segment
from ..geometry.grasps import closing_width
from ..geometry.poses import Pose, quat_rotate
from ..geometry.scene import Scene
from ..record.robot import Frame

RATE = 240                  # physics steps per second (pybullet's default time step)
FRAME_PERIOD = 0.05         # seconds between recorded frames
SETTLE = 1.0                # seconds simulated after the last motion, for objects to come to rest
MAX_STEP_SECONDS = 60.0     # simulated seconds a plan step's motions may last: a run file's times decide no more

FALL_DROP = 0.02            # m: a free object whose centre sinks this much below where it was left fell
# m: an object resting this far from its planned pose is displaced; held by friction it may shift
# in the hand by up to SLIP_DISTANCE without slipping, and the fingers opening push it a little more
END_OFFSET = 0.015
TIP_ANGLE = math.radians(15)  # an object whose up axis turns this far tipped over
GRASP_SLACK = 0.02          # m: how far from the planned grasp the object may be when the hand closes
DEFAULT_FORCE = 100.0       # N or N m, for a joint whose URDF gives no effort limit
CONSTRAINT_FORCE = 1000.0   # N: a suction cup's hold when its gripper gives no force, far more than any object's weight
# Friction coefficient of the finger pads. Bullet multiplies the two bodies' coefficients, and the
# objects keep pybullet's default 0.5: pad on object is 0.5, about hard plastic on wood or cardboard.
PAD_FRICTION = 1.0
DEFAULT_FINGER_SPEED = 0.1  # m/s, for a finger whose URDF gives no velocity limit
CENTRING = 1000.0           # N/m: how much harder a finger pushes for each metre it is farther from the middle
CENTRING_DAMPING = 5.0      # N s/m: and for each m/s it moves faster than the other
# Bullet's default 50 lets a held object creep in the fingers (a stick turned 6 deg in one transfer)
SOLVER_ITERATIONS = 150
SLIP_DISTANCE = 0.01        # m: a held object this far from where the fingers closed on it slipped
SLIP_ANGLE = math.radians(10)   # or turned this far in the hand

FELL, TIPPED, DISPLACED, MISSED, SLIPPED, CONTACT = "fell", "tipped", "displaced", "missed", "slipped", "contact"
FAILURES = frozenset({FELL, TIPPED, DISPLACED, MISSED, SLIPPED})


@dataclass(frozen=True, slots=True)
class Event:
    time: float                 # seconds from the plan's start (a contact: when it began)
    step: int | None            # the plan step under way; None once the plan has ended
    kind: str                   # FELL, TIPPED, DISPLACED, MISSED, SLIPPED or CONTACT
    body: str                   # the object; for a contact the robot link, "robot/panda_hand"
    detail: str                 # what happened, in words
    other: str | None = None    # a contact: the fixed body touched

    @property
    def failure(self) -> bool:
        """Whether the plan failed physically (a contact is a warning: the motion went on)."""
        return self.kind in FAILURES

    def __str__(self) -> str:
        when = f"step {self.step}" if self.step is not None else "after the plan"
        return f"{self.time:.2f} s ({when}): {self.detail}"

    def to_json(self) -> dict:
        return {"time": self.time, "step": self.step, "kind": self.kind, "body": self.body,
                "other": self.other, "detail": self.detail, "failure": self.failure}


@dataclass(frozen=True, slots=True)
class ObjectResult:
    """Where a movable object ends, against where the plan leaves it."""
    name: str
    planned: Pose | None        # the last release pose, or the start pose if never moved; None if held at the end
    final: Pose

    @property
    def offset(self) -> float:
        return math.dist(self.final.position, self.planned.position) if self.planned else 0.0

    @property
    def tilt(self) -> float:
        """Radians between the object's planned and final up axes."""
        return _tilt(self.planned, self.final) if self.planned else 0.0


@dataclass(frozen=True)
class Simulation:
    frames: tuple[Frame, ...]
    events: tuple[Event, ...]
    objects: tuple[ObjectResult, ...]
    segments: tuple[Segment, ...]
    physics: bool
    duration: float             # simulated seconds, settling included
    wall_time: float            # seconds it took
    tracking_error: float       # rad: the worst a planning joint lagged its trajectory
    steps: dict[int, str] = field(default_factory=dict)   # plan step -> action label, for steps with motions

    @property
    def failed(self) -> bool:
        return any(e.failure for e in self.events)

    @property
    def final_poses(self) -> dict[str, Pose]:
        return {o.name: o.final for o in self.objects}

    def step_span(self, step: int) -> tuple[float, float]:
        mine = [s for s in self.segments if s.step == step]
        return (mine[0].start_time, mine[-1].end_time) if mine else (0.0, 0.0)

    def summary(self) -> str:
        mode = "physics" if self.physics else "kinematic playback"
        failures = sum(e.failure for e in self.events)
        warnings = len(self.events) - failures
        if failures:
            verdict = "FAILED: " + "; ".join(e.detail for e in self.events if e.failure)
        elif self.physics:
            verdict = "the plan works physically" + (" (with warnings)" if warnings else "")
        else:
            verdict = "the motions play back as planned" + (" (with warnings)" if warnings else "")
        head = (f"{mode}: {self.duration:.2f} s simulated in {self.wall_time:.2f} s, {len(self.frames)} frames; "
                f"{failures} failure(s), {warnings} warning(s)")
        lines = [head]
        if self.physics:
            lines.append(f"worst joint tracking error {math.degrees(self.tracking_error):.2f} deg")
        lines.append(verdict)
        return "\n".join(lines)

    def to_json(self) -> dict:
        return {"physics": self.physics, "duration": self.duration, "failed": self.failed,
                "tracking_error": self.tracking_error, "events": [e.to_json() for e in self.events],
                "objects": {o.name: {"planned": o.planned.to_json() if o.planned else None,
                                     "final": o.final.to_json(), "offset": o.offset, "tilt": o.tilt}
                            for o in self.objects}}


def _up(pose: Pose):
    return quat_rotate(pose.orientation, (0.0, 0.0, 1.0))


def _tilt(a: Pose, b: Pose) -> float:
    """The angle between two poses' z axes: a turn about the vertical is not tipping."""
    ua, ub = _up(a), _up(b)
    return math.acos(max(-1.0, min(1.0, sum(x * y for x, y in zip(ua, ub)))))


def planned_poses(scene: Scene, segments: Sequence[Segment]) -> dict[str, Pose | None]:
    """Where the plan leaves each movable object: its last release, its start pose if never
    picked, None if it is still in the hand at the end."""
    out: dict[str, Pose | None] = {b.name: b.pose for b in scene.movable}
    for seg in segments:
        if seg.grasped is not None:
            out[seg.grasped[0]] = None
        if seg.released is not None and seg.handover is None:
            out[seg.released[0]] = seg.released[1]
    return out


class _Contacts:
    """Touches between robot links and fixed bodies, merged into one event per touch.

    A touch lasts while the pair keeps touching from one physics step to the next; its event
    says when it began, in which step, how long and how deep it went."""

    def __init__(self, world):
        self.world = world
        self.fixed = {world.body_ids[b.name]: b.name for b in world.scene.fixed}
        self.open: dict[tuple[int, int], list] = {}      # (link, body) -> [start, step, depth, last seen]
        self.events: list[Event] = []

    def check(self, t: float, step: int | None, points_of, threshold: float):
        seen = set()
        for bid in self.fixed:
            for c in points_of(bid):
                depth = -c[8]
                if depth < threshold:
                    continue
                key = (c[3], bid)
                seen.add(key)
                entry = self.open.get(key)
                if entry is None:
                    self.open[key] = [t, step, depth, t]
                else:
                    entry[2], entry[3] = max(entry[2], depth), t
        for key in [k for k in self.open if k not in seen]:
            self._close(key)

    def _close(self, key):
        link, bid = key
        start, step, depth, last = self.open.pop(key)
        name = f"{self.world.robot.name}/{self.world.link_names[link]}"
        fixed = self.fixed[bid]
        self.events.append(Event(start, step, CONTACT, name,
                                 f"{name} touched {fixed} for {max(last - start, 0.0) * 1000:.0f} ms, "
                                 f"up to {depth * 1000:.1f} mm deep", fixed))

    def finish(self) -> list[Event]:
        for key in list(self.open):
            self._close(key)
        return self.events


class _Tracker:
    """Whether each free object stays where it was left: fell (sank) or tipped, once per rest.

    An event is opened when the object first sinks or turns past the threshold and says, once
    the object is picked again or the run ends, how far it went in all. A fall counts however it
    lands; a tilt only if the object is still tilted then (a wobble as it settles is no tipping)."""

    def __init__(self, world):
        self.world = world
        self.rest: dict[str, Pose | None] = {n: world.pose(n) for n in world.movable}  # None: in the hand
        self.worst: dict[tuple[str, str], list] = {}     # (object, kind) -> [time, step, worst so far]
        self.events: list[Event] = []

    def hold(self, name: str):
        self._close(name)
        self.rest[name] = None

    def free(self, name: str):
        self._close(name)
        self.rest[name] = self.world.pose(name)

    def check(self, t: float, step: int | None, poses: dict[str, Pose]):
        for name, rest in self.rest.items():
            if rest is None:
                continue
            now = poses[name]
            for kind, amount, limit in ((FELL, rest.position[2] - now.position[2], FALL_DROP),
                                        (TIPPED, _tilt(rest, now), TIP_ANGLE)):
                entry = self.worst.get((name, kind))
                if entry is not None:
                    entry[2] = max(entry[2], amount)
                elif amount > limit:
                    self.worst[(name, kind)] = [t, step, amount]

    def _close(self, name: str):
        rest = self.rest.get(name)
        for kind in (FELL, TIPPED):
            entry = self.worst.pop((name, kind), None)
            if entry is None:
                continue
            t, step, amount = entry
            if kind == TIPPED:
                amount = _tilt(rest, self.world.pose(name))
                if amount <= TIP_ANGLE:
                    continue
            detail = (f"{name} fell {amount * 100:.1f} cm" if kind == FELL
                      else f"{name} tipped over {math.degrees(amount):.0f} deg")
            self.events.append(Event(t, step, kind, name, detail))

    def finish(self) -> list[Event]:
        for name in self.rest:
            self._close(name)
        return self.events


def _segment_at(segments: Sequence[Segment], k: int, t: float) -> int:
    """The index of the segment under way at t, moving on from k (segments are in time order)."""
    while k + 1 < len(segments) and t >= segments[k].end_time - 1e-12:
        k += 1
    return k


def duration_limit(segments: Sequence[Segment]) -> float:
    """The longest timeline a replay simulates: MAX_STEP_SECONDS for each plan step with motions
    (a real motion lasts seconds; a run file that says it takes hours is refused, not run)."""
    return MAX_STEP_SECONDS * len({s.step for s in segments})


def simulate(scene: Scene, segments: Sequence[Segment], *, rate: int = RATE, frame_period: float = FRAME_PERIOD,
             physics: bool = True, settle: float = SETTLE, gui: bool = False,
             grip_force: float | None = None) -> Simulation:
    """Run the plan's timeline in a fresh world (see the module); with `physics` off, the arm is
    set to each configuration and the held object carried along, nothing falls. `grip_force`
    (N per finger, or a suction tool's hold) replaces the gripper's own (the scene's `force`)."""
    from ..geometry.world import World

    started = time.perf_counter()
    segments = tuple(segments)
    world = World(scene, gui=gui)
    try:
        def run_of(arm, mine):
            if physics:
                return _Physics(arm, mine, rate, frame_period, settle, gui, grip_force)
            return _Kinematic(arm, mine, rate, frame_period, settle, gui)
        if len(world.arms) == 1:
            sim = run_of(world, segments)
        else:       # one run per robot, its own motions; one clock and one physics step for all
            sim = _Team({name: run_of(arm, tuple(s for s in segments if world.arm_for(s.trajectory) is arm))
                         for name, arm in world.arms.items()}, world, segments)
        frames, events, error = sim.run()
        finals = {n: world.pose(n) for n in world.movable}
    finally:
        world.close()
    last = {}
    for seg in segments:
        last[seg.robot] = seg
    held_at_end = {seg.holding for seg in last.values()} - {None}
    planned = planned_poses(scene, segments)
    end = (segments[-1].end_time if segments else 0.0) + settle
    objects = []
    for name in world.movable:
        result = ObjectResult(name, planned[name], finals[name])
        objects.append(result)
        if result.planned is None or name in held_at_end:
            continue
        if result.offset > END_OFFSET:
            events.append(Event(end, None, DISPLACED, name,
                                f"{name} ended {result.offset * 100:.1f} cm from where the plan left it"))
        elif result.tilt > TIP_ANGLE and not any(e.kind == TIPPED and e.body == name for e in events):
            events.append(Event(end, None, TIPPED, name,
                                f"{name} ended tilted {math.degrees(result.tilt):.0f} deg from its planned pose"))
    events.sort(key=lambda e: (e.time, e.kind))
    return Simulation(tuple(frames), tuple(events), tuple(objects), segments, physics, end,
                      time.perf_counter() - started, error, {s.step: s.action for s in segments})


def _tick_done(run, frames: list, n: int, t: float, step: int | None, every: int, rate: int) -> None:
    """The end of a tick of a run (_Run or _Team): every `every`th tick's frame kept and its objects
    checked; with a GUI, paced to real time."""
    if n % every == 0:
        frame = run.frame(t, step)
        frames.append(frame)
        run.tracker.check(t, step, frame.poses)
    if run.gui:
        time.sleep(max(0.0, 1.0 / rate))


class _Run:
    """What the physics run and the kinematic playback share: the clock, frames, finger targets."""

    def __init__(self, world, segments, rate, frame_period, settle, gui):
        self.world, self.segments, self.rate = world, segments, rate
        self.frame_period, self.settle, self.gui = frame_period, settle, gui
        self.p, self.cid, self.rid = world.p, world.client, world.robot_id
        p = self.p
        self.moving = [j for j in sorted(world.link_names) if j >= 0
                       and world.joint_info_raw(j)[2] != p.JOINT_FIXED]
        self.joint_name = {j: world.joint_info_raw(j)[1].decode() for j in self.moving}
        self.fingers = list(world.gripper_joints)
        self.open = list(world.robot.gripper.open)
        self.position = {name: k for k, name in enumerate(world.joint_names)}
        self.finger_target = list(self.open)
        self.contacts = _Contacts(world)
        self.tracker = _Tracker(world)
        self.holding: str | None = None
        self.stopped: int | None = None         # the physics step a guarded run stopped at (span's `until`)
        self.rest_conf = world.start_conf       # where the arm is held when no motion is under way
        # called as the hand closes on an object: it may move the object in the hand (tampcli/execute's
        # grasp noise); False: the grasp fails
        self.on_grasp = lambda name: True

    def joint_state(self) -> dict[str, float]:
        """Every moving joint of the robot by name, as it is now."""
        states = self.p.getJointStates(self.rid, self.moving, physicsClientId=self.cid)
        return {self.joint_name[j]: s[0] for j, s in zip(self.moving, states)}

    def frame(self, t: float, step: int | None) -> Frame:
        poses = {n: self.world.pose(n) for n in self.world.movable}
        return Frame(t, self.joint_state(), poses, step, self.holding)

    def closed_fingers(self, name: str, object_in_link: Pose) -> list[float]:
        """Finger positions whose pads just touch the object: its width along the closing axis."""
        body = self.world.scene.body(name)
        width = closing_width(body.shape, object_in_link.inverse() * self.world.tool)
        return list(self.world.robot.gripper.closed(width or 0.0))

    def run(self):
        segments, rate = self.segments, self.rate
        end = (segments[-1].end_time if segments else 0.0) + self.settle
        frames = self.span(0, math.ceil(end * rate - 1e-9))
        events = self.tracker.finish() + self.contacts.finish()
        return frames, events, self.tracking_error()

    def span(self, first: int, last: int, until=None) -> list[Frame]:
        """Physics steps first..last (on the clock of self.segments) and the frames recorded on them.
        `until(segment, t)`, asked after each step: True stops the run there (`self.stopped` says
        at which step; None when it ran to `last`)."""
        segments, rate = self.segments, self.rate
        every = max(1, round(self.frame_period * rate))
        frames = []
        k = 0
        entered = -1
        previous = self.world.conf()
        for n in range(first, last + 1):
            t = n / rate
            seg = None
            if segments:
                k = _segment_at(segments, k, t)
                seg = segments[k]
                while entered < k:      # a segment's grasp or release happens as it starts
                    entered += 1
                    self.enter(segments[entered], t)
            step = seg.step if seg is not None and t <= seg.end_time + 1e-9 else None
            if seg is not None:
                local = seg.trajectory.times[0] + t - seg.start_time
                target = self.conf(seg, seg.trajectory.at(local), previous)
                ahead = self.conf(seg, seg.trajectory.at(local + 1.0 / rate), previous)
                velocity = [(b - a) * rate for a, b in zip(target, ahead)]
            else:
                target, velocity = self.rest_conf, [0.0] * len(self.world.joints)
            previous = target
            self.advance(n, t, target, velocity, step)
            _tick_done(self, frames, n, t, step, every, rate)
            if until is not None and until(seg, t):
                self.stopped = n
                return frames
        self.stopped = None
        return frames

    def conf(self, seg: Segment, row, previous) -> tuple[float, ...]:
        """A trajectory row as a full planning configuration: a trajectory that moves only some
        joints leaves the others where they were."""
        names = seg.trajectory.joint_names
        if names == self.world.joint_names:
            return tuple(row)
        out = list(previous)
        for name, value in zip(names, row):
            if name not in self.position:
                raise ValueError(f"step {seg.step} {seg.action}: the trajectory moves {name!r}, which is "
                                 f"not a planning joint (those: {', '.join(self.world.joint_names)})")
            out[self.position[name]] = value
        return tuple(out)

    def advance(self, n, t, target, velocity, step):
        """One step of the clock: the robot commanded, the world stepped, what happened noted."""
        self.command(n, t, target, velocity)
        self.tick(n)
        self.after(n, t, target, step)

    def tracking_error(self) -> float:
        return 0.0


class _Physics(_Run):
    def __init__(self, world, segments, rate, frame_period, settle, gui, grip_force: float | None = None):
        super().__init__(world, segments, rate, frame_period, settle, gui)
        p, cid, rid = self.p, self.cid, self.rid
        from ..geometry.collision import HELD, OBSTACLE, ROBOT

        p.setPhysicsEngineParameter(fixedTimeStep=1.0 / rate, numSolverIterations=SOLVER_ITERATIONS,
                                    physicsClientId=cid)
        # The planner's collision groups keep resting objects from colliding with what they rest
        # on (it never asks); with gravity on they must, or everything sinks through the table.
        robots = {arm.robot_id for arm in world.arms.values()}
        for bid in world.body_ids.values():
            if bid in robots:
                continue
            for link in range(-1, p.getNumJoints(bid, physicsClientId=cid)):
                p.setCollisionFilterGroupMask(bid, link, OBSTACLE, ROBOT | OBSTACLE | HELD, physicsClientId=cid)
        self.arm = list(world.joint_indices)
        self.forces = [self._force(j) for j in self.arm]
        force = grip_force if grip_force is not None else world.robot.gripper.force
        self.finger_forces = [force or self._force(j) for j in self.fingers]
        self.suction_force = force or CONSTRAINT_FORCE
        self.finger_speeds = [world.joint_info_raw(j)[11] or DEFAULT_FINGER_SPEED for j in self.fingers]
        for link in self.fingers:
            p.changeDynamics(rid, link, lateralFriction=PAD_FRICTION, physicsClientId=cid)
        # Joints that neither plan nor grip hold where the scene set them (else they sag).
        self.others = [j for j in self.moving if j not in self.arm and j not in self.fingers]
        self.others_at = [p.getJointState(rid, j, physicsClientId=cid)[0] for j in self.others]
        if self.segments:
            world.set_conf(self.conf(self.segments[0], self.segments[0].trajectory.start, world.conf()))
        self.constraint: int | None = None
        self.worst = 0.0
        # while the fingers hold an object: (when they have closed on it, its pose in the hand then)
        self.grip: tuple[float, Pose | None] | None = None
        self.squeeze_from = 0.0                     # when the fingers, closed on the object, start pressing
        self.slipped = False

    def _force(self, joint: int) -> float:
        force = self.world.joint_info_raw(joint)[10]
        return force if force > 0 else DEFAULT_FORCE

    def _in_hand(self, name: str) -> Pose:
        w = self.world
        return w.link_pose(w.ee_link).inverse() * w.pose(name)

    def enter(self, seg: Segment, t: float):
        w, p, cid = self.world, self.p, self.cid
        if seg.grasped is not None and seg.attachment is not None:
            name = seg.grasped[0]
            if not self.on_grasp(name):
                self.tracker.events.append(Event(t, seg.step, MISSED, name, f"the grasp of {name} slipped: "
                                                 "the hand closed and lifted without it"))
                return
            planned = seg.attachment.object_in_link
            link_pose = w.link_pose(w.ee_link)
            actual = link_pose.inverse() * w.pose(name)
            if math.dist(actual.position, planned.position) > GRASP_SLACK:
                self.tracker.events.append(Event(
                    t, seg.step, MISSED, name, f"the hand closed {math.dist(actual.position, planned.position) * 100:.1f}"
                    f" cm from {name}: nothing was grasped"))
                return
            if self.fingers:
                self.finger_target = self.closed_fingers(name, actual)
                # closing takes the fingers a fraction of the wait; pressing then jolts the object, so
                # where it sits in the hand is taken once the wait is over
                self.squeeze_from = t + GRIP_SECONDS / 2
                self.grip, self.slipped = (t + GRIP_SECONDS, None), False
            else:
                self.constraint = self._suction(name)
            self.holding = name
            self.tracker.hold(name)
        if seg.released is not None and self.holding is not None:
            name = self.holding
            if self.constraint is not None:
                p.removeConstraint(self.constraint, physicsClientId=cid)
                self.constraint = None
            self.finger_target = list(self.open)
            self.holding, self.grip = None, None
            if seg.handover is None:          # handed over, the other hand holds it
                self.tracker.free(name)

    def _squeeze(self):
        """Closed on the object, the fingers push with the gripper's force, as one motor drives both
        (the Franka hand's fingers are geared): each pushes towards the other, and the farther
        one from the middle a little more, so that the object between them stays centred."""
        p, cid, rid = self.p, self.cid, self.rid
        states = p.getJointStates(rid, self.fingers, physicsClientId=cid)
        at, speed = [st[0] for st in states], [st[1] for st in states]
        middle, drift = sum(at) / len(at), sum(speed) / len(speed)
        forces = [-f - CENTRING * (q - middle) - CENTRING_DAMPING * (v - drift)
                  for f, q, v in zip(self.finger_forces, at, speed)]
        p.setJointMotorControlArray(rid, self.fingers, p.VELOCITY_CONTROL, forces=[0.0] * len(at),
                                    physicsClientId=cid)
        p.setJointMotorControlArray(rid, self.fingers, p.TORQUE_CONTROL, forces=forces, physicsClientId=cid)

    def _suction(self, name: str) -> int:
        w, p, cid = self.world, self.p, self.cid
        # pybullet places a constraint's parent frame relative to the link's centre of mass
        state = p.getLinkState(self.rid, w.ee_link, computeForwardKinematics=1, physicsClientId=cid)
        in_com = Pose.of(state[0], state[1]).inverse() * w.pose(name)
        constraint = p.createConstraint(self.rid, w.ee_link, w.body_ids[name], -1, p.JOINT_FIXED, (0, 0, 0),
                                        in_com.position, (0, 0, 0), in_com.orientation, (0, 0, 0, 1),
                                        physicsClientId=cid)
        p.changeConstraint(constraint, maxForce=self.suction_force, physicsClientId=cid)
        return constraint

    def _check_slip(self, t: float, step: int | None):
        """Once the fingers have closed, the object must stay where they closed on it."""
        since, closed = self.grip
        if t < since or self.slipped:
            return
        now = self._in_hand(self.holding)
        if closed is None:
            self.grip = (since, now)
            return
        moved, turned = closed.distance(now)
        if moved > SLIP_DISTANCE or turned > SLIP_ANGLE:
            self.slipped = True
            body = self.world.scene.body(self.holding)
            self.tracker.events.append(Event(
                t, step, SLIPPED, self.holding,
                f"{self.holding} slipped in the hand: {moved * 100:.1f} cm and {math.degrees(turned):.0f} deg "
                f"from where the fingers closed on it (they press {self.finger_forces[0]:g} N each at friction "
                f"{self._friction(self.holding):g}; it weighs {body.mass * 9.81:.1f} N)"))

    def _friction(self, name: str) -> float:
        """The pads' friction coefficient on the object, as Bullet combines the two."""
        own = self.p.getDynamicsInfo(self.world.body_ids[name], -1, physicsClientId=self.cid)[1]
        return round(PAD_FRICTION * own, 3)

    def command(self, n, t, target, velocity):
        p, cid, rid = self.p, self.cid, self.rid
        p.setJointMotorControlArray(rid, self.arm, p.POSITION_CONTROL, targetPositions=list(target),
                                    targetVelocities=velocity, forces=self.forces, physicsClientId=cid)
        if self.grip is not None and t >= self.squeeze_from:
            self._squeeze()
        else:       # closing to the object's width (or opening), at the fingers' speed limit
            for joint, goal, force, speed in zip(self.fingers, self.finger_target, self.finger_forces,
                                                 self.finger_speeds):
                p.setJointMotorControl2(rid, joint, p.POSITION_CONTROL, targetPosition=goal, force=force,
                                        maxVelocity=speed, physicsClientId=cid)
        if self.others:
            p.setJointMotorControlArray(rid, self.others, p.POSITION_CONTROL, targetPositions=self.others_at,
                                        physicsClientId=cid)

    def tick(self, n):
        self.p.stepSimulation(physicsClientId=self.cid)

    def after(self, n, t, target, step):
        p, cid, rid = self.p, self.cid, self.rid
        if self.grip is not None:
            self._check_slip(t, step)
        actual = self.world.conf()
        self.worst = max(self.worst, max(abs(a - b) for a, b in zip(actual, target)))
        self.contacts.check(t, step, lambda bid: p.getContactPoints(rid, bid, physicsClientId=cid), 0.0)

    def tracking_error(self) -> float:
        return self.worst


class _Kinematic(_Run):
    """The plan played back as drawn: no forces, so only contacts can go wrong."""

    def __init__(self, world, segments, rate, frame_period, settle, gui):
        super().__init__(world, segments, rate, frame_period, settle, gui)
        from ..geometry.collision import TOLERANCE

        self.tolerance = TOLERANCE
        if segments:
            world.set_conf(self.conf(segments[0], segments[0].trajectory.start, world.conf()))

    def enter(self, seg: Segment, t: float):
        w = self.world
        if seg.grasped is not None or seg.released is not None:
            # the arm is only set at frame times: put it where the hand opens or closes first
            w.set_conf(self.conf(seg, seg.trajectory.start, w.conf()))
        if seg.grasped is not None and seg.attachment is not None:
            w.attach(seg.attachment)
            self.holding = seg.attachment.body
            self.finger_target = self.closed_fingers(self.holding, seg.attachment.object_in_link)
            self.tracker.hold(self.holding)
        if seg.released is not None and self.holding is not None:
            w.detach()
            if seg.handover is None:
                self.tracker.free(self.holding)
            self.holding = None
            self.finger_target = list(self.open)

    def _frame_step(self, n) -> bool:
        """Nothing moves but the arms: setting and checking them at the frame rate is enough."""
        return n % max(1, round(self.frame_period * self.rate)) == 0

    def command(self, n, t, target, velocity):
        if not self._frame_step(n):
            return
        for joint, value in zip(self.fingers, self.finger_target):
            self.p.resetJointState(self.rid, joint, value, physicsClientId=self.cid)
        self.world.set_conf(target)

    def tick(self, n):
        if self._frame_step(n):
            self.p.performCollisionDetection(physicsClientId=self.cid)

    def after(self, n, t, target, step):
        p, cid, rid = self.p, self.cid, self.rid
        if self._frame_step(n):
            self.contacts.check(t, step, lambda bid: p.getContactPoints(rid, bid, physicsClientId=cid), self.tolerance)


class _Team:
    """Several robots' runs (each a _Physics or _Kinematic on its robot's World, with that robot's
    motions) on one clock: each tick every robot is commanded (those whose motion is under way
    along it, several at once in a team motion, the others held where their last motion ended), the world is stepped once, and each
    notes what happened. The objects' tracker is shared; each robot has its contacts."""

    def __init__(self, runs: dict[str, _Run], world, segments):
        self.runs, self.world, self.segments = runs, world, segments
        first = next(iter(runs.values()))
        self.rate, self.frame_period, self.settle, self.gui = first.rate, first.frame_period, first.settle, first.gui
        self.tracker = _Tracker(world)
        for r in runs.values():
            r.tracker = self.tracker

    def run(self):
        end = (self.segments[-1].end_time if self.segments else 0.0) + self.settle
        frames = self.span(0, math.ceil(end * self.rate - 1e-9))
        events = self.tracker.finish() + [e for r in self.runs.values() for e in r.contacts.finish()]
        return frames, events, max(r.tracking_error() for r in self.runs.values())

    def span(self, first: int, last: int) -> list[Frame]:
        segments, rate = self.segments, self.rate
        every = max(1, round(self.frame_period * rate))
        runs = self.runs
        current: dict[str, Segment] = {}               # each robot's latest motion begun
        previous = {name: r.world.conf() for name, r in runs.items()}
        frames, k, entered = [], 0, -1
        for n in range(first, last + 1):
            t = n / rate
            step = None
            if segments:
                k = _segment_at(segments, k, t)
                # every segment begun by now: a team motion's parts begin together
                while entered < k or (entered + 1 < len(segments) and segments[entered + 1].start_time <= t + 1e-12):
                    entered += 1
                    seg = segments[entered]
                    name = self.world.arm_for(seg.trajectory).robot.name
                    runs[name].enter(seg, t)
                    current[name] = seg
                step = segments[k].step if t <= segments[k].end_time + 1e-9 else None
            targets = {}
            for name, r in runs.items():
                seg = current.get(name)
                if seg is None:
                    targets[name] = (r.rest_conf, [0.0] * len(r.world.joints))
                    continue
                local = seg.trajectory.times[0] + t - seg.start_time
                target = r.conf(seg, seg.trajectory.at(local), previous[name])
                ahead = r.conf(seg, seg.trajectory.at(local + 1.0 / rate), previous[name])
                targets[name] = (target, [(b - a) * rate for a, b in zip(target, ahead)])
            for name, r in runs.items():
                r.command(n, t, *targets[name])
            next(iter(runs.values())).tick(n)
            for name, r in runs.items():
                r.after(n, t, targets[name][0], step)
                previous[name] = targets[name][0]
            _tick_done(self, frames, n, t, step, every, rate)
        return frames

    def frame(self, t: float, step: int | None) -> Frame:
        from ..record.robot import joint_prefix

        joints, hands = {}, {}
        for name, r in self.runs.items():
            prefix = joint_prefix(r.world)
            joints.update((prefix + j, v) for j, v in r.joint_state().items())
            hands[name] = r.holding
        poses = {n: self.world.pose(n) for n in self.world.movable}
        held = next((h for h in hands.values() if h is not None), None)
        return Frame(t, joints, poses, step, held, hands)


def cut(segment: Segment, t: float) -> Segment:
    """`segment` as played until time t (on its clock): a motion stopped there."""
    if t >= segment.end_time:
        return segment
    trajectory = segment.trajectory
    local = trajectory.times[0] + t - segment.start_time
    keep = [k for k, s in enumerate(trajectory.times) if s < local]
    return replace(segment, trajectory=replace(
        trajectory, positions=(*(trajectory.positions[k] for k in keep), trajectory.at(local)),
        times=(*(trajectory.times[k] for k in keep), local)))


class Session:
    """One physics world kept from call to call, for executing a plan step by step
    (tampcli/execute): `run` plays a step's motions from wherever the last ones left the arm and
    the objects, on one clock; in between, the caller may look at the world and move objects."""

    def __init__(self, scene: Scene, rate: int = RATE, frame_period: float = FRAME_PERIOD):
        from ..geometry.world import World

        self.world = World(scene)
        self.sim = _Physics(self.world, (), rate, frame_period, 0.0, False)
        self.next_step = 0                              # the physics step the next call starts at
        self.frames: list[Frame] = []
        self.segments: list[Segment] = []               # every motion played, on the session's clock

    @property
    def clock(self) -> float:
        return self.next_step / self.sim.rate

    @property
    def holding(self) -> str | None:
        return self.sim.holding

    def run(self, segments: Sequence[Segment], settle: float = 0.0, until=None) -> float | None:
        """Play `segments` (on their own clock) from now, then hold still for `settle` seconds.
        `until(segment, t)` (a guarded motion: the segment under way, the session's clock), asked
        after every physics step: True stops the arm where it stands, and the rest of the motion
        is dropped (the segment under way is cut there); the clock then, else None."""
        rate = self.sim.rate
        segments = list(segments)
        if segments:
            shift = self.clock - segments[0].start_time
            segments = [replace(seg, start_time=seg.start_time + shift) for seg in segments]
        self.sim.segments = tuple(segments)
        end = (segments[-1].end_time if segments else self.clock) + settle
        last = max(self.next_step, math.ceil(end * rate - 1e-9))
        self.frames += self.sim.span(self.next_step, last, until)
        stopped = self.sim.stopped
        self.next_step = (last if stopped is None else stopped) + 1
        if stopped is not None:
            t = stopped / rate
            segments = [cut(seg, t) for seg in segments if seg.start_time < t]
            self.sim.rest_conf = self.world.conf()
        elif segments:
            final = segments[-1]
            self.sim.rest_conf = self.sim.conf(final, final.trajectory.end, self.sim.rest_conf)
        self.segments += segments
        return None if stopped is None else stopped / rate

    def touching(self) -> dict[int, tuple[str, float]]:
        """Per body id the robot touches now, its strongest contact point: (robot link, normal force
        in N). One query for every body: the guard asks after every physics step."""
        sim, world = self.sim, self.world
        strongest: dict[int, tuple[str, float]] = {}
        for c in sim.p.getContactPoints(sim.rid, physicsClientId=sim.cid):
            body, link = (c[2], c[3]) if c[1] == sim.rid else (c[1], c[4])    # the robot as either side
            if body not in strongest or c[9] > strongest[body][1]:
                strongest[body] = (world.link_names[link], c[9])
        return strongest

    def move(self, name: str, pose: Pose) -> None:
        """Someone else puts a free object at `pose` (it comes to rest there, it did not fall)."""
        p = self.sim.p
        self.world.set_pose(name, pose)
        p.resetBaseVelocity(self.world.body_ids[name], (0, 0, 0), (0, 0, 0), physicsClientId=self.sim.cid)
        self.sim.tracker.free(name)

    def events(self) -> list[Event]:
        """What went wrong so far (falls, tips, missed grasps, contacts), in time order; call once, at the end."""
        return sorted(self.sim.tracker.finish() + self.sim.contacts.finish(), key=lambda e: (e.time, e.kind))

    def close(self) -> None:
        self.world.close()
