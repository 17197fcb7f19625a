"""Re-checking a robot run's geometry in a fresh pybullet world: the second half of `tamp validate`.

The symbolic check trusts what the samplers made (a motion from `plan-free-motion` is taken
from the run). This one does not: it lays the plan's motions on one clock (execution.py),
builds a new world from the scene and walks the timeline with the objects where the plan has
put them at each moment, checking

* every trajectory sample and the motion between samples, at a joint-space resolution, for
  collisions: the arm against the fixed bodies, against the movable objects where they stand,
  the held object against everything, the arm against itself, as the world's checker defines
  them (the held object never collides with the hand holding it);
* the joint limits, and the velocity and acceleration limits (`check_limits`);
* that each motion starts where the one before ended (the first at the scene's start);
* a team motion (several robots at once, geometry/team.py) in the robots' joint space, every
  robot where it is at each checked instant; a handover (geometry/handover.py): the hand closes on
  the object where the other hand holds it, and the other lets go only once it does;
* that the hand closes on an object where the object is, its fingers (if it has any) to the
  object's width between them, carries it in the grasp it closed with, and lets go of it at the pose the plan says, resting on a surface (one on another object
  where that object stands then); and that it takes away no object another one stands on.
* that a carried object with a `keep_upright` bound stays within it (geometry/upright.py).

The report also gives each motion's joint-space and hand path lengths and the carried object's
largest tilt (geometry/path_stats.py).

The object being picked is an obstacle while the empty hand goes down to it, and the placed one
while the empty hand leaves it, as in the streams' own approach checks (approach.py): only at
the grasp configuration may the hand touch it (a suction face on it, fingers closed on it).
"""
from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

from ..geometry import paths
from ..geometry.checks import Walked, first_collision
from ..geometry.execution import Segment, execution, is_robot_plan
from ..geometry.grasps import closing_width
from ..geometry.path_stats import PlanLengths, measure
from ..geometry.placements import is_on, surfaces_at
from ..geometry.team import first_team_collision, with_loads
from ..geometry.poses import Pose
from ..geometry.trajectory import Trajectory, check_limits
from ..geometry.upright import first_tilt
from ..plan import Plan
from .report import Failure

DEFAULT_RESOLUTION = paths.DEFAULT_RESOLUTION   # the motion planner's, so a planned motion passes as planned
JOINT_TOLERANCE = 1e-6      # rad (or m): two motions meet when no joint differs more
# IK verifies the tool to 0.5 mm and 5 mrad (ik.py); an object hanging a few centimetres from the
# tool inherits the angle as a few tenths of a millimetre more: these leave room for both.
POSITION_TOLERANCE = 2e-3   # m
ANGLE_TOLERANCE = 2e-2      # rad
FINGER_TOLERANCE = 5e-4     # m: a finger value this far from the object's width would press in or leave a gap

KINDS = {
    "collision": "the robot or what it holds collides",
    "joint-limit": "a joint leaves its limits",
    "velocity": "a joint moves faster than its velocity limit",
    "acceleration": "a joint accelerates beyond its limit",
    "continuity": "a motion does not start where the one before it ends",
    "joints": "a motion moves other joints than the robot's planning joints",
    "grasp": "the hand does not hold the object where the plan says",
    "fingers": "the fingers do not close to the object's width",
    "place": "the object is not released where the plan places it",
    "support": "an object rests on no surface",
    "upright": "a carried object tilts beyond its keep_upright bound",
    "timeline": "the plan's motions do not make one timeline",
}

_TIME = re.compile(r" at t = (-?[0-9.]+) s")      # check_limits' words for the time


@dataclass(frozen=True, slots=True)
class GeometryFailure:
    kind: str                             # one of KINDS
    detail: str                           # what is wrong there, e.g. "panda_link5 touches table (...)"
    step: int | None = None               # the plan step (1-based); None when no step can be named
    action: str | None = None             # its label, "(move-free q0 t6 q3)"
    time: float | None = None             # seconds from the plan's start
    bodies: tuple[str, ...] = ()          # a collision's two bodies (a robot link by its link name)
    depth: float | None = None            # a collision's penetration (m)

    @property
    def message(self) -> str:
        where = f"step {self.step} {self.action}" if self.step is not None else "the plan"
        when = f" at t={self.time:.2f} s" if self.time is not None else ""
        return f"{where}{when}: {self.detail}"

    def to_failure(self) -> Failure:
        """As `tamp validate`'s report has failures (its kinds are ours, see RobotRunReport)."""
        return Failure(self.kind, self.message, self.step, self.action)

    def to_json(self) -> dict:
        out = {"kind": self.kind, "message": self.message, "detail": self.detail}
        if self.step is not None:
            out.update(step=self.step, action=self.action)
        if self.time is not None:
            out["time"] = round(self.time, 6)
        if self.bodies:
            out["bodies"] = list(self.bodies)
        if self.depth is not None:
            out["penetration"] = round(self.depth, 6)
        return out


@dataclass(frozen=True, slots=True)
class Checked:
    segments: int = 0
    samples: int = 0                      # the trajectories' own samples
    interpolated: int = 0                 # configurations checked between samples, at the resolution

    def to_json(self) -> dict:
        return {"segments": self.segments, "samples": self.samples, "interpolated": self.interpolated}


@dataclass(frozen=True)
class GeometryReport:
    failures: tuple[GeometryFailure, ...]
    checked: Checked
    resolution: float                     # rad between checked configurations
    scene: str | None = None              # where the scene came from, for the reader
    paths: PlanLengths | None = None      # the motions' lengths and carried tilts

    @property
    def valid(self) -> bool:
        return not self.failures

    @property
    def summary(self) -> str:
        c = self.checked
        n = len(self.failures)
        verdict = "ok" if self.valid else f"{n} failure{'s' * (n != 1)}"
        return (f"geometry: {c.segments} segment{'s' * (c.segments != 1)}, {c.samples} samples, "
                f"{c.interpolated} interpolated configurations checked at {self.resolution:g} rad: {verdict}")

    def render(self) -> str:
        return "\n".join([self.summary, *self.path_lines(), *(f"  {f.message}" for f in self.failures)])

    def path_lines(self) -> list[str]:
        return [self.paths.summary] if self.paths is not None and self.paths.motions else []

    def to_json(self) -> dict:
        out = {"valid": self.valid, "resolution": self.resolution, "scene": self.scene,
               "checked": self.checked.to_json(), "failures": [f.to_json() for f in self.failures]}
        if self.paths is not None:
            out["paths"] = self.paths.to_json()
        return out


# --------------------------------------------------------------------------- the check

def validate_geometry(scene, plan: Plan, resolution: float = DEFAULT_RESOLUTION, *,
                      scene_origin: str | None = None) -> GeometryReport:
    """Walk the plan's execution timeline in a fresh world built from `scene` (see the module)."""
    from ..geometry.world import World

    if resolution <= 0:
        raise ValueError("the resolution must be positive")
    try:
        segments = execution(plan)
    except (ValueError, KeyError, TypeError) as exc:     # the run's motion values do not read back
        return GeometryReport((GeometryFailure("timeline", str(exc)),), Checked(), resolution, scene_origin)
    with World(scene) as world:
        walk = _Walk(world, resolution)
        for segment in segments:
            walk.segment(segment)
    return GeometryReport(tuple(walk.failures), walk.checked(len(segments)), resolution, scene_origin,
                          PlanLengths(tuple(walk.lengths)))


def validate_executed(scene, plan: Plan, steps: Sequence[dict], resolution: float = DEFAULT_RESOLUTION, *,
                      scene_origin: str | None = None) -> GeometryReport:
    """The same walk over an executed trajectory (`tamp execute`): `steps` are its /execution
    step records, each with the plan it came from and where the objects truly stood and what the
    hand held as it began. Each plan's motions are laid out from its first step on; at each step
    the objects are put where they stood. Collisions, limits and continuity are checked as for a
    plan; where the hand closed and opened is the execution's monitor's business (its divergences)."""
    from ..geometry.world import World

    segments: list[Segment] = []
    by_index = {s["step"]: s for s in steps}
    k = 0
    while k < len(plan.steps):
        first = by_index.get(k + 1)
        if first is None:
            return GeometryReport((GeometryFailure("timeline", f"step {k + 1} has no /execution record"),),
                                  Checked(), resolution, scene_origin)
        end = k + 1
        while end < len(plan.steps) and by_index.get(end + 1, {}).get("plan") == first["plan"]:
            end += 1
        try:
            piece = execution(replace(plan, steps=plan.steps[k:end]), first.get("holding"))
        except (ValueError, KeyError, TypeError) as exc:
            return GeometryReport((GeometryFailure("timeline", str(exc)),), Checked(), resolution, scene_origin)
        segments += [replace(seg, step=seg.step + k, start_time=by_index[seg.step + k]["start"] + seg.start_time
                             - _first_start(piece, seg.step)) for seg in piece]
        k = end
    with World(scene) as world:
        walk = _Walk(world, resolution, executed=True)
        started: set[int] = set()
        for segment in segments:
            if segment.step not in started:
                started.add(segment.step)
                record = by_index[segment.step]
                walk.stood({name: Pose.from_json(p) for name, p in record.get("poses", {}).items()},
                           record.get("holding"))
            walk.segment(segment)
    return GeometryReport(tuple(walk.failures), walk.checked(len(segments)), resolution, scene_origin,
                          PlanLengths(tuple(walk.lengths)))


def _first_start(segments: Sequence[Segment], step: int) -> float:
    return next(s.start_time for s in segments if s.step == step)


class _Walk:
    """The timeline's state (where the objects are, what each hand holds, where each robot is) and
    the failures so far. Each segment is checked in the World of the robot it moves (`arm`), the
    other robots standing where their last motion left them, holding what they hold.
    `executed`: an executed trajectory, whose grasps and releases are not checked (validate_executed)."""

    def __init__(self, world, resolution: float, executed: bool = False):
        self.world, self.resolution, self.executed = world, resolution, executed
        self.arm = world                  # the World of the robot the current segment moves
        self.poses: dict[str, Pose] = {b.name: b.pose for b in world.scene.movable}
        self.hands: dict[str, object] = {}      # robot -> the Attachment its hand closed with
        self.last: dict[str, Segment] = {}      # robot -> its last segment
        self.failures: list[GeometryFailure] = []
        self.walked = Walked()              # what the collision check walked, up to each first collision
        self.lengths = []                 # path_stats.MotionLengths of each segment

    @property
    def held(self):
        return self.hands.get(self.arm.robot.name)

    @held.setter
    def held(self, attachment) -> None:
        self.hands[self.arm.robot.name] = attachment

    @property
    def previous(self) -> Segment | None:
        return self.last.get(self.arm.robot.name)

    @previous.setter
    def previous(self, seg: Segment) -> None:
        self.last[self.arm.robot.name] = seg

    @property
    def robot_prefix(self) -> str:
        return self.arm.robot.name + "/"

    def checked(self, segments: int) -> Checked:
        return Checked(segments, self.walked.samples, self.walked.interpolated)

    def stood(self, poses: dict[str, Pose], holding: str | None) -> None:
        """The objects where they truly stood as a step began, the hand holding `holding`."""
        if holding is None:
            self.held = None
        self.poses = {n: p for n, p in poses.items() if n != holding}

    def fail(self, seg: Segment, kind: str, detail: str, time: float | None = None, **extra):
        if self.executed and kind in ("grasp", "fingers", "place", "support"):
            return
        self.failures.append(GeometryFailure(kind, detail, seg.step, seg.action,
                                             seg.start_time if time is None else time, **extra))

    def segment(self, seg: Segment):
        traj = seg.trajectory
        try:
            self.arm = self.world.arm_for(traj)
        except KeyError as exc:
            self.fail(seg, "joints", f"the motion moves {traj.robot!r}: {exc.args[0]}")
            return
        if tuple(traj.joint_names) != self.arm.joint_names:
            self.fail(seg, "joints", f"the motion moves {', '.join(traj.joint_names)}; the robot's planning "
                                     f"joints are {', '.join(self.arm.joint_names)}")
            self.previous = seg
            return
        self._continuity(seg)
        if seg.grasped is not None:
            self._close(seg)
        elif seg.released is not None:
            self._open(seg)
        self._carried(seg)
        self._upright(seg)
        self._collisions(seg)       # before the limits: a waypoint in the table breaks both, the contact says more
        self._limits(seg)
        self.previous = seg

    def _continuity(self, seg: Segment):
        if self.previous is None:
            expected, after = self.arm.start_conf, "the scene's start configuration"
        else:
            expected, after = self.previous.trajectory.end, (f"where step {self.previous.step} "
                                                             f"{self.previous.action} ends")
        start = seg.trajectory.start
        gaps = [abs(a - b) for a, b in zip(start, expected)]
        worst = max(range(len(gaps)), key=gaps.__getitem__, default=None)
        if worst is not None and gaps[worst] > JOINT_TOLERANCE:
            name = self.arm.joint_names[worst]
            self.fail(seg, "continuity", f"the {seg.kind} starts {paths.distance(start, expected):.4f} rad from "
                                         f"{after} ({name} differs by {gaps[worst]:.4f})")

    def _hand(self, conf: Sequence[float], attachment) -> Pose:
        """Where an object hangs under `attachment` with the arm at conf."""
        w = self.arm
        return w.link_pose(w.ee_link, conf) * attachment.object_in_link

    def _close(self, seg: Segment):
        """The hand closes at the start of a pick's retreat: on the object, where it stands."""
        name, pose = seg.grasped
        here = self.poses.get(name) if seg.handover is None else self._in_hand_of(seg.handover, name)
        if here is None:
            what = "not a free-standing movable object" if seg.handover is None else f"not in the hand of {seg.handover}"
            self.fail(seg, "grasp", f"the hand closes on {name}, which is {what}")
            return
        off = _offset(pose, here)
        if off:
            self.fail(seg, "grasp", f"the pick takes {name} at a pose {off} from where it stands")
        if seg.attachment is None or seg.attachment.body != name:
            self.fail(seg, "grasp", f"the retreat of the pick does not carry {name}")
            return
        off = _offset(self._hand(seg.trajectory.start, seg.attachment), here)
        if off:
            self.fail(seg, "grasp", f"the hand closes {off} away from {name}: under the grasp it would "
                                    "hang elsewhere than it stands")
        self._fingers(seg, seg.attachment)
        self.held = seg.attachment
        if seg.handover is None:
            del self.poses[name]
            self._left_standing(seg, name, here)

    def _in_hand_of(self, robot: str, name: str) -> Pose | None:
        """Where `name` hangs in the hand of `robot`, where its last motion left it; None when that
        hand does not hold it."""
        held, last = self.hands.get(robot), self.last.get(robot)
        if held is None or held.body != name:
            return None
        arm = self.world.arm(robot)
        conf = arm.start_conf if last is None else last.trajectory.end
        return arm.link_pose(arm.ee_link, conf) * held.object_in_link

    def _fingers(self, seg: Segment, attachment):
        """The fingers close to the object's width between them in the attachment's grasp (a
        suction tool has none, a URDF's object no width to check): the plan's finger values are
        not taken on trust."""
        w = self.arm
        gripper = w.robot.gripper
        width = closing_width(w.scene.body(attachment.body).shape, attachment.object_in_link.inverse() * w.tool)
        if not gripper.joints or width is None:
            return
        expected = gripper.closed(width)
        recorded = tuple(attachment.fingers) or tuple(gripper.open)     # none recorded: left open
        if len(recorded) != len(expected) or any(abs(a - b) > FINGER_TOLERANCE for a, b in zip(recorded, expected)):
            self.fail(seg, "fingers", f"the fingers close on {attachment.body} at {_values(recorded)} m; its width of "
                                      f"{width * 1000:.1f} mm between them gives {_values(expected)} m")

    def _open(self, seg: Segment):
        """The hand opens at the start of a place's retreat: the object stays where it hangs."""
        name, pose = seg.released
        if self.held is None or self.held.body != name:
            self.fail(seg, "place", f"the hand releases {name}, which it does not hold")
            return
        off = _offset(self._hand(seg.trajectory.start, self.held), pose)
        if off:
            self.fail(seg, "place", f"the plan places {name} {off} from where the hand holds it")
        self.held = None
        if seg.handover is not None:          # handed over: the other hand has it
            if self._in_hand_of(seg.handover, name) is None:
                self.fail(seg, "place", f"the hand lets go of {name} in the air, which the hand of {seg.handover} "
                                        "does not hold")
            return
        self.poses[name] = pose
        if not self._supports(name, pose):
            self.fail(seg, "support", f"{name} is placed at {_where(pose)}, on no surface or region of the scene"
                                      " where it is now")

    def _supports(self, name: str, pose: Pose, poses: dict[str, Pose] | None = None) -> list:
        """The surfaces and regions `name` at `pose` rests on, one on a movable object where the
        object stands now (in `poses`, default the walk's)."""
        scene = self.world.scene
        body = scene.body(name)
        return [s for s in surfaces_at(scene, self.poses if poses is None else poses)
                if s.body != name and is_on(body, pose, s)]

    def _left_standing(self, seg: Segment, taken: str, stood: Pose):
        """What stood on the object the hand has just taken from `stood`: it rests on nothing now."""
        before = {**self.poses, taken: stood}
        for name, pose in self.poses.items():
            under = self._supports(name, pose, before)
            if under and all(s.body == taken for s in under):
                self.fail(seg, "support", f"{name} stands on {under[0].name} of {taken}, which the pick takes away")

    def _carried(self, seg: Segment):
        """A motion carries just what the hand holds, in the grasp it closed with."""
        held, own = self.held, seg.attachment
        if held is None:
            if own is not None:
                self.fail(seg, "grasp", f"the {seg.kind} carries {own.body}, which the hand does not hold")
            return
        if own is None or own.body != held.body:
            self.fail(seg, "grasp", f"the hand holds {held.body} but the {seg.kind} does not carry it")
        elif own.link != held.link or _offset(own.object_in_link, held.object_in_link):
            self.fail(seg, "grasp", f"the {seg.kind} carries {held.body} in another grasp than the hand "
                                    f"closed with ({_offset(own.object_in_link, held.object_in_link) or own.link})")

    def _upright(self, seg: Segment):
        """The held object within its keep_upright bound, at the samples the collision walk takes."""
        carried = replace(seg.trajectory, attachment=self.held)
        self.lengths.append(measure(self.arm, carried, seg.step, seg.kind, self.resolution))
        found = first_tilt(self.arm, carried, self.resolution)
        if found is not None:     # at the first sample beyond the bound, saying how far it goes
            self.fail(seg, "upright", f"{self.held.body} tilts up to {math.degrees(self.lengths[-1].tilt):.1f} deg "
                                      f"from upright, beyond its keep_upright bound of {math.degrees(found.bound):g} deg",
                      seg.start_time + found.time - seg.trajectory.times[0])

    def _limits(self, seg: Segment):
        traj, w = seg.trajectory, self.arm
        max_velocity = [j.max_velocity for j in w.joints]
        max_acceleration = [j.max_acceleration for j in w.joints]
        for t, row in zip(traj.times, traj.positions):
            if not w.within_limits(row):
                j, value = next((j, v) for j, v in zip(w.joints, row) if not j.lower - 1e-9 <= v <= j.upper + 1e-9)
                self.fail(seg, "joint-limit", f"{j.name} is at {value:.4f}, outside its limits "
                                              f"[{j.lower:.4f}, {j.upper:.4f}]", seg.start_time + t - traj.times[0])
                break
        # On the plan's clock, so that the limit check's own message tells the time from the plan's start.
        shifted = Trajectory(traj.joint_names, traj.positions,
                             tuple(seg.start_time + t - traj.times[0] for t in traj.times))
        broken = check_limits(shifted, max_velocity)
        kind = "velocity"
        if broken is None:
            broken, kind = check_limits(shifted, max_velocity, max_acceleration), "acceleration"
        if broken is not None:
            found = _TIME.search(broken)
            # The failure states the time itself, so the message need not say it twice.
            self.fail(seg, kind, _TIME.sub("", broken, count=1), float(found.group(1)) if found else None)

    def _collisions(self, seg: Segment):
        """The planner's own swept-motion check (geometry/checks.py), the objects where the plan
        has put them, the hand holding what it closed on and the other robots where they stand.
        A team motion is walked once, at its first part, in the team's joint space: every robot of
        it where it is at each checked instant (geometry/team.py)."""
        w, traj = self.arm, seg.trajectory
        team = seg.team
        if team is not None and traj is not team.parts[0]:
            return                        # walked with the team's first part
        moving = set(team.robots) if team is not None else {w.robot.name}
        for other in w.others:
            if other.robot.name in moving:
                continue
            last = self.last.get(other.robot.name)
            other.set_conf(other.start_conf if last is None else last.trajectory.end)
            held = self.hands.get(other.robot.name)
            if held is None:
                other.detach()
            elif other.attachment != held:
                other.attach(held)
        with w.placed(poses=self.poses):
            if team is not None:
                found = first_team_collision(w, with_loads(team, self.hands), self.resolution, self.walked)
            else:
                found = first_collision(w, replace(traj, attachment=self.held), self.resolution, walked=self.walked,
                                        grasp=seg.touching)
        if found is not None:
            self._collision(seg, seg.start_time + found.time - traj.times[0], found.contacts, team is not None)

    def _collision(self, seg: Segment, time: float, contacts, team: bool = False):
        if not contacts:
            self.fail(seg, "collision", "the configuration is in collision", time)
            return
        c = contacts[0]
        if c.b.startswith(self.robot_prefix) and not c.a.startswith(self.robot_prefix):
            c = replace(c, a=c.b, b=c.a)          # the robot first: "panda_hand touches table"
        a, b = (c.a, c.b) if team else (self._body(c.a), self._body(c.b))    # a team: every robot named
        more = f"; {len(contacts) - 1} more contact{'s' * (len(contacts) != 2)}" if len(contacts) > 1 else ""
        self.fail(seg, "collision", f"{a} touches {b} (penetration {c.depth * 1000:.1f} mm{more})", time,
                  bodies=(a, b), depth=c.depth)

    def _body(self, name: str) -> str:
        return name.removeprefix(self.robot_prefix)


def _offset(a: Pose, b: Pose) -> str | None:
    """How far apart two poses are, in words, when it is beyond the tolerances; None when they agree."""
    d, angle = a.distance(b)
    if d <= POSITION_TOLERANCE and angle <= ANGLE_TOLERANCE:
        return None
    return f"{d * 1000:.1f} mm and {math.degrees(angle):.1f} deg"


def _values(values: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:.4f}" for v in values) + ")"


def _where(pose: Pose) -> str:
    return "(" + ", ".join(f"{c:.3f}" for c in pose.position) + ")"


# --------------------------------------------------------------------------- runs

def with_geometry(run, symbolic, resolution: float = DEFAULT_RESOLUTION, scene_folder: Path | None = None):
    """The symbolic report of a stream run, with the geometric check added when it is a robot plan.

    Anything else is returned unchanged, so a run without motions reads as it always did."""
    try:
        robot = is_robot_plan(run.plan)
    except (ValueError, KeyError, TypeError):
        robot = True                      # motion values that do not read: validate_geometry says so
    if not robot:
        return symbolic
    from ..record.robot import scene_of_run

    found = scene_of_run(run, scene_folder)
    if found is None:
        return RobotRunReport(symbolic, None, "geometry: not checked: the run has no scene attachment")
    scene, origin = found
    return RobotRunReport(symbolic, validate_geometry(scene, run.plan, resolution, scene_origin=origin))


EXECUTED_NOTE = ("an executed trajectory (tamp execute): its steps come from several plans, each made from the "
                 "state as seen, so they are not re-checked symbolically; /execution holds each plan and what was seen")


def executed_run_report(run, resolution: float = DEFAULT_RESOLUTION, scene_folder: Path | None = None):
    """The verdict on a `tamp execute` run: its executed trajectory checked in a fresh world."""
    from ..record.robot import scene_of_run
    from ..record.schemas import EXECUTION_TOPIC
    from .report import ValidationReport

    plan = run.plan
    symbolic = ValidationReport(run.path, True, len(plan.steps), len(plan.steps), plan.cost, None, plan.unit_cost,
                                notes=(EXECUTED_NOTE,))
    found = scene_of_run(run, scene_folder)
    if found is None:
        return RobotRunReport(symbolic, None, "geometry: not checked: the run has no scene attachment")
    scene, origin = found
    steps = [m["data"] for m in run.channels.get(EXECUTION_TOPIC, ()) if m.get("event") == "step"]
    return RobotRunReport(symbolic, validate_executed(scene, plan, steps, resolution, scene_origin=origin))


@dataclass(frozen=True)
class RobotRunReport:
    """A robot run's verdict: the symbolic report and the geometric one; valid when both are.

    It reads as a `ValidationReport` (what `tamp validate`, its JSON and JUnit output use); any
    other attribute is the symbolic report's."""
    symbolic: object                      # the ValidationReport of the symbolic check
    geometry: GeometryReport | None       # None: not checked (no scene), see `note`
    note: str | None = field(default=None)

    def __getattr__(self, name):
        if name.startswith("__") or name == "symbolic":     # not set yet (copying, unpickling): no recursion
            raise AttributeError(name)
        return getattr(self.symbolic, name)

    @property
    def valid(self) -> bool:
        return self.symbolic.valid and (self.geometry is None or self.geometry.valid)

    @property
    def failures(self) -> tuple[Failure, ...]:
        extra = tuple(f.to_failure() for f in self.geometry.failures) if self.geometry else ()
        return tuple(self.symbolic.failures) + extra

    @property
    def headline(self) -> str:
        if not self.symbolic.valid or self.valid:
            return self.symbolic.headline
        first = self.geometry.failures[0]
        if first.step is not None:
            return (f"{self.symbolic.name}: INVALID: step {first.step} of {self.symbolic.steps}, {first.action}: "
                    f"{KINDS[first.kind]}")
        return f"{self.symbolic.name}: INVALID: {KINDS[first.kind]}"

    def render(self) -> str:
        lines = [self.headline, *(f.render() for f in self.symbolic.failures)]
        if self.geometry is not None:
            lines.append("  " + self.geometry.summary)
            lines.extend("  " + line for line in self.geometry.path_lines())
            lines.extend(f"  {f.message}" for f in self.geometry.failures)
        elif self.note:
            lines.append("  " + self.note)
        return "\n".join(lines)

    def to_json(self) -> dict:
        out = self.symbolic.to_json()
        out["valid"] = self.valid
        out["failures"] = [f.to_json() for f in self.failures]
        out["geometry"] = self.geometry.to_json() if self.geometry is not None else {"checked": False,
                                                                                      "note": self.note}
        return out
