"""Geometric streams for PDDLStream robot domains, to tampcli.streams' protocol.

The stream names are those of PDDLStream's pybullet examples (`sample-pose`, `sample-grasp`,
`inverse-kinematics`, `plan-free-motion`, `plan-holding-motion`, `test-cfree-pose-pose`,
`test-cfree-approach-pose`, `test-cfree-traj-pose`), plus `sample-pose-on` (on another object's
surface, where that object stands), `test-supported`, `test-reachable` and the cost function
`distance`. `test-supported` is the region test: decided as soon as a pose is real (the start
poses too) and never assumed for a pose not sampled yet, so a goal `(on o r)` that holds where o
stands needs no step (docs/streams.md). An example's `streams.py` next to its domain needs only

    from tampcli.geometry.streams import GeometricStreams
    GEOMETRY = GeometricStreams.next_to(__file__)      # reads scene.json beside it
    STREAMS = GEOMETRY.streams()
    values = GEOMETRY.values
    from_json = GEOMETRY.from_json       # the run file's values back, for tamp validate

Values: the problem's objects are the scene's names (strings); `values()` adds the start
configuration as `q0` and each movable object's scene pose as `p0-<object>`. Streams make
`Pose`, `Grasp`, configurations (tuples of joint values, in `world.joint_names` order),
`Trajectory` (a motion) and `Approach` (the pick/place motion, see approach.py).

A scene of several robots (docs/scene-format.md) has one World, IK and planner per robot, and the
streams that move an arm take the robot first: `inverse-kinematics ?a ?o ?p ?g`,
`plan-free-motion ?a ?q1 ?q2` and `plan-holding-motion ?a ?q1 ?q2 ?o ?g` (planned around the other
robots where `at-conf ?b ?q` fluents put them, holding what `at-grasp ?b ?o ?g` fluents say),
`test-reachable ?a ?o ?p ?g`, `distance ?a ?q1 ?q2`; `test-cfree-traj-conf ?t ?b ?q` tests a
motion against the robot ?b at ?q. `values()` gives each robot's start as `q0-<robot>`.
`plan-team-motion ?a ?qa1 ?qa2 ?b ?qb1 ?qb2` moves two robots at once (team.py, team_motion.py);
`plan_handover` makes a direct handover from one hand to the other (handover.py), for an
example's stream module to bind with its handover place (examples/handover-direct).

Every stream call builds its situation in the one world (objects where the fluents say, the
rest parked away) and puts the world back when it returns, so calls do not leak into each other.
"""
from __future__ import annotations

import math
import random
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

from . import paths, upright
from .approach import Approach, plan_approach
from .execution import is_robot_plan, motion_value
from .checks import bounding_box, boxes_apart, first_collision, trajectory_pose_free
from .grasps import APPROACH_DISTANCE, Grasp, sample_grasps
from .handover import Handover
from .ik import IkSettings, InverseKinematics
from .motion import MotionPlanner, MotionQuery, MotionSettings, check_planner
from .path_stats import plan_lengths
from .placements import MAX_FAILURES, bearing, is_on, sample_placements, spread_out, surface_at
from .poses import Pose, quat_angle, quat_from_rpy, quat_multiply, quat_rotate
from .team import TeamChecker, TeamTrajectory, team_of
from .team_motion import TeamMotionPlanner
from .scene import Scene
from .scene_file import load_scene
from .trajectory import Trajectory
from .world import Conf, World

SCENE_FILE_NAMES = ("scene.json",)
START_CONF = "q0"
START_POSE = "p0-{}"
# m per rad: a tool pose's turn against its move when the nearest answered one is looked for (a
# turn of the hand is mostly the last joint's, a move of it the whole arm's)
ROTATION_WEIGHT = 0.05


@dataclass(frozen=True)
class StreamSettings:
    motion: MotionSettings = field(default_factory=MotionSettings)
    ik: IkSettings = field(default_factory=IkSettings)
    approach_distance: float = APPROACH_DISTANCE
    placement_failures: int = MAX_FAILURES      # rejected samples in a row before sample-pose gives up
    placement_candidates: int = 16              # sample-pose's candidates a placement is the best of (spread_out)
    # m between two objects' centres at which a placement has room enough: the Panda hand's open
    # fingers (8 cm apart, 1 cm thick) about one 4-5 cm object clear another beside it
    placement_room: float = 0.09
    ik_failures: int = 3                        # failed calls in a row before inverse-kinematics gives up
    motion_attempts: int = 2                    # planner runs before a motion stream gives up
    seed: int = 0
    gui: bool = False


@dataclass
class GeometricStreams:
    scene: Scene
    settings: StreamSettings = StreamSettings()
    _world: World | None = field(default=None, repr=False)
    _teams: dict = field(default_factory=dict, repr=False)     # (a, b) -> (a's World, TeamSpace, planner)

    @classmethod
    def next_to(cls, module_file: str | Path, settings: StreamSettings = StreamSettings()) -> GeometricStreams:
        """The streams of the scene file beside a stream module (or a domain file)."""
        folder = Path(module_file).resolve().parent
        for name in SCENE_FILE_NAMES:
            if (folder / name).is_file():
                return cls(load_scene(folder / name), settings)
        from ..lang.errors import UsageError
        raise UsageError(f"no scene file next to {module_file}: expected {' or '.join(SCENE_FILE_NAMES)} in {folder}")

    @classmethod
    def from_file(cls, path: str | Path, settings: StreamSettings = StreamSettings()) -> GeometricStreams:
        return cls(load_scene(path), settings)

    def configure(self, **changes) -> None:
        """Change settings (the CLI's --motion-planner, --seed, --gui): MotionSettings' fields
        (planner, resolution, time_limit ...) or StreamSettings' own. The world is rebuilt."""
        motion_fields = {f.name for f in fields(MotionSettings)}
        motion = replace(self.settings.motion, **{k: changes.pop(k) for k in list(changes) if k in motion_fields})
        check_planner(motion.planner, motion.smooth)   # an unknown name is a usage error now, not at the first motion
        self.settings = replace(self.settings, motion=motion, **changes)
        self.close()

    # ----------------------------------------------------------------------- the world, built on first use

    @property
    def world(self) -> World:
        return self._built()._world

    def _built(self) -> GeometricStreams:
        """The world, its IK and its motion planner, made on first use (reading a scene needs no pybullet)."""
        if self._world is None:
            self._bind(World(self.scene, gui=self.settings.gui))
        return self

    def _bind(self, world: World, arms: dict | None = None) -> None:
        """These streams on `world`'s arm; with several robots, one GeometricStreams per arm in
        `_arms` (its own IK and planner, the world shared)."""
        self._world = world
        self._ik = InverseKinematics(world, self.settings.ik)
        self._planner = MotionPlanner(world, self.settings.motion, seed=self.settings.seed)
        self._rng = random.Random(self.settings.seed)
        # object -> (grasp, tool pose, grasp configuration) of each first answer of inverse-kinematics
        self._answered: dict[str, list[tuple[Grasp, Pose, Conf]]] = {}
        # (object, position) of every start pose and every placement sample-pose handed out
        self._taken: list[tuple[str, tuple]] = [(b.name, b.pose.position) for b in self.scene.movable]
        self._arms = {} if arms is None else arms
        self._arms[world.robot.name] = self
        if arms is None:
            for other in world.others:
                GeometricStreams(self.scene, self.settings)._bind(other, self._arms)

    def arm(self, name: str) -> GeometricStreams:
        """The streams of the robot `name`: its IK, its motions (a scene of several robots)."""
        arms = self._built()._arms
        if name not in arms:
            raise ValueError(f"{name!r} is not a robot of the scene (its robots: {', '.join(arms)})")
        return arms[name]

    @property
    def planner(self) -> MotionPlanner:
        return self._built()._planner

    def close(self):
        if self._world is not None:
            self._world.close()
            self._world = None
            self._teams.clear()

    def _rng_of(self, rng) -> random.Random:
        return rng if rng is not None else self._built()._rng

    def values(self, problem=None) -> dict:
        """The problem objects' values: `q0` the start configuration (with several robots,
        `q0-<robot>` each one's), `p0-<o>` each object's pose."""
        if len(self.scene.robots) == 1:
            out = {START_CONF: self.world.start_conf}
        else:
            out = {f"{START_CONF}-{name}": arm.start_conf for name, arm in self.world.arms.items()}
        out.update((START_POSE.format(b.name), b.pose) for b in self.scene.movable)
        return out

    def _poses(self, fluents: Iterable[tuple] | None, held: str | None = None) -> dict[str, Pose]:
        """Where the fluents (AtPose o p facts, also spelled at-pose or at_pose) put the movable objects."""
        return {str(f[1]).lower(): f[2] for f in _facts(fluents, "atpose") if f[1] != held and isinstance(f[2], Pose)}

    # ----------------------------------------------------------------------- samplers

    def sample_pose(self, obj: str, place: str, rng=None) -> Iterator[Pose]:
        """sample-pose: stable poses of obj on a surface or region, clear of the fixed bodies and
        the robot's base, each spread out from the other objects' poses (`spread_out`)."""
        poses = self._placements(obj, self._fixed_place(place), rng)
        return spread_out(obj, poses, self._built()._taken, self.settings.placement_candidates,
                          self.settings.placement_room)

    def _fixed_place(self, place: str):
        """A surface or region that stays where the scene has it: one on a movable object moves
        with the object, so a pose on it needs the object's pose too (sample-pose-on)."""
        surface = self.scene.place(place)
        if self.scene.body(surface.body).movable:
            raise ValueError(f"{place!r} lies on the movable object {surface.body!r}: its poses come from "
                             "sample-pose-on, which is given where the object stands")
        return surface

    def _placements(self, obj: str, surface, rng, square: bool = False) -> Iterator[Pose]:
        # No world context is held across a yield (other calls run in between): the obstacles are
        # named instead, and each sample is checked and undone on its own.
        fixed = [b.name for b in self.scene.fixed] + [r.name for r in self.scene.robots]     # a robot: its base
        # turned with the arm of the robot whose base is nearest the place
        centre = surface.pose.position
        base = min((r.base.position for r in self.scene.robots), key=lambda b: math.dist(b[:2], centre[:2]))
        return sample_placements(self.world, obj, surface, self._rng_of(rng), fixed,
                                 self.settings.placement_failures, square, base)

    def sample_pose_on(self, obj: str, place: str, support: str, support_pose: Pose, rng=None) -> Iterator[Pose]:
        """sample-pose-on: stable poses of obj on a surface or region of the movable object
        `support` standing at `support_pose` (a pose value of the state, not its start pose),
        square to it and clear of the fixed bodies and the robot's base."""
        surface = self.scene.place(place)
        if surface.body != support:
            raise ValueError(f"{place!r} lies on {surface.body!r}, not on {support!r}")
        return self._placements(obj, surface_at(self.scene, surface, support_pose), rng, square=True)

    def sample_grasp(self, obj: str, rng=None) -> Iterator[Grasp]:
        """sample-grasp: top and side grasps that fit the gripper."""
        body = self.scene.body(obj)
        yield from sample_grasps(obj, body.shape, self.scene.robot.gripper, self._rng_of(rng),
                                 approach=self.settings.approach_distance, rank=self._hand_turn(body))

    def _hand_turn(self, body):
        """How far the hand turns to take the object at its start pose in a grasp (rad), from
        its start orientation carried round with the arm to face the object: a top grasp's
        whole turn; a side grasp's quarter turn up (the Panda's and the iiwa's hands start
        pointing down) and the turn of its approach from straight away from the base. The
        grasps the arm takes in its start posture come first, rather than those that turn the
        last joint past its limits and the arm into another posture (or a side grasp reaching
        round the object towards the base)."""
        w = self.world
        home, base = w.tool_pose(w.start_conf), w.robot.base.position
        facing = bearing(base, body.pose.position)
        top = quat_multiply(quat_from_rpy(0.0, 0.0, facing - bearing(base, home.position)), home.orientation)
        outward = (math.cos(facing), math.sin(facing), 0.0)

        def turn(grasp: Grasp) -> float:
            tool = grasp.tool_pose(body.pose).orientation
            if grasp.kind == "top":
                return quat_angle(tool, top)
            approach = quat_rotate(tool, (0.0, 0.0, 1.0))
            return math.pi / 2 + math.acos(max(-1.0, min(1.0, sum(a * b for a, b in zip(approach, outward)))))
        return turn

    def inverse_kinematics(self, obj: str, pose: Pose, grasp: Grasp, rng=None) -> Iterator[tuple[Conf, Approach] | None]:
        """inverse-kinematics: (pre-grasp configuration, approach) for the object at pose in the grasp.

        Against the fixed bodies only: the other objects are the cfree tests' business.
        The plan carries the object from one pose of the grasp to another (or changes the grasp
        where it stands), so the configuration to stay near is the answer given for the same
        object in the same grasp (else in any grasp) at the nearest tool pose (`_reference`):
        seeded from it, the answer keeps its posture of the arm; seeded from the start alone,
        two answers a few centimetres apart may land in opposite postures (joints 1 and 3 turned
        2-3 rad opposite ways) and the hand travels far between them."""
        w, rng = self.world, self._rng_of(rng)
        failures = 0
        found: set[tuple] = set()
        target = grasp.tool_pose(pose)
        reference = self._reference(obj, grasp, target)
        while failures < self.settings.ik_failures:
            first = not found and failures == 0
            with w.placed(park_others=True):
                # after the first call, random seeds only: the reference and the start would give
                # the first answer again
                approach = plan_approach(w, self._ik, obj, pose, grasp, rng, self.settings.motion.resolution,
                                         include_start=first, prefer=reference if first else None)
            if approach is not None and not self._upright(approach):
                approach = None
            key = None if approach is None else tuple(round(v, 3) for v in approach.approach_conf)
            if approach is None or key in found:      # the solver found nothing new: a failure too
                failures += 1
                yield None
            else:
                failures = 0
                found.add(key)
                if first:
                    self._answered.setdefault(obj, []).append((grasp, target, approach.grasp_conf))
                yield approach.approach_conf, approach

    def _reference(self, obj: str, grasp: Grasp, target: Pose) -> Conf | None:
        """The grasp configuration answered for obj at the tool pose nearest `target`, in the same
        grasp if there is one, else in any; None before obj's first answer."""
        answered = self._answered.get(obj, [])
        same = [a for a in answered if a[0] == grasp] or answered
        if not same:
            return None

        def apart(answer) -> float:
            dpos, dang = answer[1].distance(target)
            return dpos + ROTATION_WEIGHT * dang
        return min(same, key=apart)[2]

    def _upright(self, approach: Approach) -> bool:
        """Whether the approach's carrying ways keep the object within its keep_upright bound,
        walked as `tamp validate` walks them."""
        res = self.settings.motion.resolution
        return all(upright.first_tilt(self.world, t, res) is None
                   for holding in (False, True) for t in approach.executed(holding) if t.attachment is not None)

    def _motion(self, q1: Conf, q2: Conf, poses: dict, attachment=None, arms: dict[str, Conf] | None = None,
                holding: dict | None = None) -> Iterator[Trajectory | None]:
        """The planner's path, timed, and kept only if `tamp validate`'s walk of the timed motion
        (checks.first_collision's, done by `best_timing`) passes: the timing's samples are not the
        path's checked configurations. After such a graze the path is planned again at half the
        resolution."""
        w = self.world
        path_resolution = self.settings.motion.resolution
        for _ in range(self.settings.motion_attempts):
            with w.placed(poses=poses, attachment=attachment, park_others=True, arms=arms, holding=holding):
                path = self._planner.plan(q1, q2, path_resolution)
                trajectory = None if path is None else self._planner.timed(path, attachment, walk_kept=True)
                if path is not None and trajectory is None:
                    path_resolution /= 2
            if trajectory is not None:
                yield trajectory
                return
            yield None

    def plan_free_motion(self, q1: Conf, q2: Conf, fluents=()) -> Iterator[Trajectory | None]:
        """plan-free-motion: the empty hand from q1 to q2, around the objects where the fluents put them."""
        return self._motion(tuple(q1), tuple(q2), self._poses(fluents))

    def plan_holding_motion(self, q1: Conf, q2: Conf, obj: str, grasp: Grasp, fluents=()) -> Iterator[Trajectory | None]:
        """plan-holding-motion: q1 to q2 carrying obj in grasp."""
        attachment = self.world.attachment_for(obj, grasp.tool_in_object, grasp.width)
        return self._motion(tuple(q1), tuple(q2), self._poses(fluents, held=obj), attachment)

    # ----------------------------------------------------------------------- several robots: the arm first

    def _confs(self, fluents: Iterable[tuple] | None, arm: str) -> dict[str, Conf]:
        """Where the fluents (AtConf robot q facts) have the robots other than `arm`."""
        robots = set(self.world.arms) - {arm}
        return {str(f[1]).lower(): tuple(f[2]) for f in _facts(fluents, "atconf") if str(f[1]).lower() in robots}

    def _held(self, fluents: Iterable[tuple] | None, arm: str) -> dict:
        """What the fluents (AtGrasp robot o g facts) have the robots other than `arm` hold."""
        out = {}
        for f in _facts(fluents, "atgrasp", 4):
            name = str(f[1]).lower()
            if name != arm and name in self.world.arms and isinstance(f[3], Grasp):
                out[name] = self.world.arm(name).attachment_for(str(f[2]).lower(), f[3].tool_in_object, f[3].width)
        return out

    def arm_inverse_kinematics(self, arm: str, obj: str, pose: Pose, grasp: Grasp, rng=None):
        """inverse-kinematics (arm o p g): the robot `arm`'s, the other robots where they start
        (test-cfree-traj-conf checks its approach against where they are)."""
        return self.arm(arm).inverse_kinematics(obj, pose, grasp, rng)

    def arm_free_motion(self, arm: str, q1: Conf, q2: Conf, fluents=()) -> Iterator[Trajectory | None]:
        """plan-free-motion (arm q1 q2): around the objects and the other robots (and what they
        hold) where the fluents (at-pose, at-conf, at-grasp) put them."""
        return self.arm(arm)._motion(tuple(q1), tuple(q2), self._poses(fluents), arms=self._confs(fluents, arm),
                                     holding=self._held(fluents, arm))

    def arm_holding_motion(self, arm: str, q1: Conf, q2: Conf, obj: str, grasp: Grasp,
                           fluents=()) -> Iterator[Trajectory | None]:
        """plan-holding-motion (arm q1 q2 o g)."""
        streams = self.arm(arm)
        attachment = streams.world.attachment_for(obj, grasp.tool_in_object, grasp.width)
        return streams._motion(tuple(q1), tuple(q2), self._poses(fluents, held=obj), attachment,
                               arms=self._confs(fluents, arm), holding=self._held(fluents, arm))

    def arm_reachable(self, arm: str, obj: str, pose: Pose, grasp: Grasp, rng=None) -> bool:
        """test-reachable (arm o p g)."""
        return self.arm(arm).test_reachable(obj, pose, grasp, rng)

    def arm_distance(self, arm: str, q1: Conf, q2: Conf) -> float:
        """distance (arm q1 q2): a motion's cost, as `distance`'s."""
        return self.distance(q1, q2)

    def test_cfree_traj_conf(self, motion: Trajectory | Approach | TeamTrajectory, other: str, conf: Conf) -> bool:
        """The robot a motion moves (and what it carries, both ways of an approach; each robot of
        a team motion) never touches the robot `other` at `conf`; a robot is no obstacle to itself
        (its own links are the motion checks' business)."""
        if isinstance(motion, TeamTrajectory):     # its own robots were checked against each other as planned
            return other in motion.robots or all(self.test_cfree_traj_conf(part, other, conf) for part in motion.parts)
        if motion.robot is None or motion.robot == other:
            return True
        w, res = self.world.arm(motion.robot), self.settings.motion.resolution
        ways = motion.executed(holding=False) if isinstance(motion, Approach) else (motion,)
        with w.placed(park_others=True, arms={other: tuple(conf)}):
            return all(first_collision(w, t, res, against=other) is None for t in ways)

    # ----------------------------------------------------------------------- several robots at once

    def plan_team_motion(self, a: str, qa1: Conf, qa2: Conf, b: str, qb1: Conf, qb2: Conf,
                         fluents=()) -> Iterator[TeamTrajectory | None]:
        """plan-team-motion (a qa1 qa2 b qb1 qb2): the robots a and b moving at once, in their
        product joint space (team_motion.py), each carrying what the fluents' at-grasp say, around
        the objects and the other robots where at-pose and at-conf put them, the two checked
        against each other at every configuration."""
        if a == b:
            return
        loads = self._held(fluents, "")
        held = {x.body for x in loads.values()}
        poses = {n: p for n, p in self._poses(fluents).items() if n not in held}
        others = {n: q for n, q in self._confs(fluents, a).items() if n != b}
        w, space, planner = self._team(a, b)
        start, goal = space.join([qa1, qb1]), space.join([qa2, qb2])
        for _ in range(self.settings.motion_attempts):
            begin = time.perf_counter()
            with w.placed(poses=poses, attachment=loads.get(a), park_others=True, arms=others,
                          holding={r: x for r, x in loads.items() if r != a}):
                checker = TeamChecker(space)
                free = checker.compile()
                planner.setup(free, start, goal)
                status = planner.solve(self.settings.motion.time_limit)
                motion = None
                if status == "exact":
                    motion = space.timed(planner.path, free, self.settings.motion.resolution)
                    # validate walks the timed samples, not the planned path's configurations
                    if paths.first_collision(free, motion.combined().positions, self.settings.motion.resolution):
                        motion, status = None, "timed samples collide"
                planner.clear()
            self._planner.queries.append(MotionQuery(planner.planner, time.perf_counter() - begin, checker.checks,
                                                     motion is not None, status, 0 if motion is None else
                                                     len(motion.parts[0].times)))
            if motion is not None:
                yield replace(motion, motion={**motion.motion, "planner": planner.planner})
                return
            yield None

    def _team(self, a: str, b: str):
        """(a's World, the team space of a and b, its planner), made on first use."""
        teams = self._built()._teams
        if (a, b) not in teams:
            space = team_of(self.world, (a, b))
            teams[(a, b)] = (self.world.arm(a), space,
                             TeamMotionPlanner(space, self.settings.motion, self.settings.seed))
        return teams[(a, b)]

    def plan_handover(self, giver: str, taker: str, obj: str, grasp: Grasp, rng=None, *,
                      around: Pose, spread: float = 0.05,
                      taker_grasps=None) -> Iterator[tuple | None]:
        """plan-handover (giver taker o g): (the taker's grasp, the giver's and the taker's
        pre-grasp configurations, Handover) for the giver holding o in g: a pose of o near
        `around` (within `spread` along each axis, turned about the vertical so that the giver's
        grasp faces the giver), the giver's approach to holding it there and the taker's to
        grasping it there in one of `taker_grasps(o)` (default: sample-grasp's), with the giver at
        its grasp holding it; each of the handover's motions (handover.py) free with the other
        robot where it is then. The other robots stand at their starts."""
        if giver == taker:
            return
        rng = self._rng_of(rng)
        giving, taking = self.arm(giver), self.arm(taker)
        wg, wt = giving.world, taking.world
        base = wg.robot.base.position
        res = self.settings.motion.resolution
        failures = 0
        while failures < self.settings.ik_failures:
            pose = _facing(around, spread, grasp, base, rng)
            found = None
            with wg.placed(park_others=True):
                given = plan_approach(wg, giving._ik, obj, pose, grasp, rng, res)
            if given is not None:
                candidates = list((taker_grasps or self.sample_grasp)(obj))
                rng.shuffle(candidates)
                for other in candidates:
                    found = self._taking(given, taking, obj, pose, other, rng)
                    if found is not None:
                        break
            if found is None:
                failures += 1
                yield None
                continue
            failures = 0
            handover = Handover(obj, pose, given, found)
            yield found.grasp, given.approach_conf, found.approach_conf, handover

    def _taking(self, given: Approach, taking: GeometricStreams, obj: str, pose: Pose, grasp: Grasp,
                rng) -> Approach | None:
        """The taker's approach to `grasp` of obj at `pose` held by the giver (`given`), or None;
        every motion of the handover checked with the other robot where it is then."""
        giver, wt, res = given.robot, taking.world, self.settings.motion.resolution
        wg = self.world.arm(giver)
        with wt.placed(park_others=True, arms={giver: given.grasp_conf}, holding={giver: given.attachment}):
            took = plan_approach(wt, taking._ik, obj, pose, grasp, rng, res)
        if took is None:
            return None
        motions = Handover(obj, pose, given, took).executed()
        # where the other robot is during each motion: handover.py's order
        other_at = [(took.approach_conf, None), (given.grasp_conf, given.attachment),
                    (given.grasp_conf, given.attachment), (took.grasp_conf, took.attachment),
                    (given.approach_conf, None)]
        for motion, (conf, load) in zip(motions, other_at):
            mover = motion.trajectory.robot
            w, other = (wg, took.robot) if mover == giver else (wt, giver)
            holding = {other: load} if load is not None else {}
            with w.placed(park_others=True, arms={other: conf}, holding=holding):
                if first_collision(w, motion.trajectory, res, grasp=motion.touching) is not None:
                    return None
        return took

    # ----------------------------------------------------------------------- tests

    def test_cfree_pose_pose(self, o1: str, p1: Pose, o2: str, p2: Pose) -> bool:
        if o1 == o2:
            return True
        return self.world.checker.poses_free(o1, p1, o2, p2)

    def test_cfree_approach_pose(self, o1: str, p1: Pose, g1: Grasp, o2: str, p2: Pose) -> bool:
        """o1, carried from p1 along its approach line, never overlaps o2 at p2."""
        if o1 == o2:
            return True
        w = self.world
        start = p1
        end = g1.approach_pose(p1) * g1.tool_in_object.inverse()
        # o1 only translates (as below): its boxes at the two ends bound the whole way
        low_a, high_a = bounding_box(w, o1, start)
        low_b, high_b = bounding_box(w, o1, Pose(end.position, start.orientation))
        way = (tuple(map(min, low_a, low_b)), tuple(map(max, high_a, high_b)))
        if boxes_apart(way, bounding_box(w, o2, p2)):
            return True
        steps = max(1, math.ceil(math.dist(start.position, end.position) / 0.01))
        with w.placed(poses={o2: p2}):
            for k in range(steps + 1):
                u = k / steps
                xyz = tuple(a + (b - a) * u for a, b in zip(start.position, end.position))
                w.set_pose(o1, Pose(xyz, start.orientation))
                if w.checker.overlap(o1, o2) > w.checker.tolerance:
                    return False
        return True

    def test_cfree_traj_pose(self, motion: Trajectory | Approach | TeamTrajectory, o2: str, p2: Pose) -> bool:
        """The arm, and what it carries, along a motion (both ways of an approach; each arm of a
        team motion) never touches o2 at p2."""
        if isinstance(motion, TeamTrajectory):
            return all(self.test_cfree_traj_pose(part, o2, p2) for part in motion.parts)
        w, res = self.world.arm_for(motion), self.settings.motion.resolution
        if isinstance(motion, Approach):
            if motion.object == o2:
                return True
            return all(trajectory_pose_free(w, t, o2, p2, res) for t in motion.executed(holding=False))
        # a motion keeps the planner's margin from o2, as if planned with o2 there
        return trajectory_pose_free(w, motion, o2, p2, res, self.settings.motion.held_clearance)

    def test_supported(self, obj: str, pose: Pose, place: str) -> bool:
        return is_on(self.scene.body(obj), pose, self._fixed_place(place))

    def test_reachable(self, obj: str, pose: Pose, grasp: Grasp, rng=None) -> bool:
        """An IK solution for the grasp, the hand touching nothing but obj (as inverse-kinematics')."""
        with self.world.placed(poses={obj: pose}, park_others=True):
            return self._ik.solve(grasp.tool_pose(pose), self._rng_of(rng), touching=obj) is not None

    def distance(self, q1: Conf, q2: Conf) -> float:
        """A motion's cost: its joint-space length (optimistically the straight line)."""
        return paths.distance(q1, q2)

    def statistics(self, plan=None) -> dict:
        """What the geometry did in this run: motion queries (and how long the median took),
        configurations checked for collision; with the plan found, its motions' joint-space and
        hand path lengths and largest carried tilt (path_stats.py)."""
        if self._world is None:
            return {}
        queries = self._planner.queries
        times = sorted(q.seconds for q in queries)
        lengths = {}
        if plan is not None and is_robot_plan(plan):
            lengths = plan_lengths(self._world, plan, self.settings.motion.resolution).statistics()
        return {
            "motion_queries": len(queries),
            "motion_queries_solved": sum(1 for q in queries if q.solved),
            "motion_queries_direct": sum(1 for q in queries if q.planner == "direct"),
            "motion_query_median_s": times[len(times) // 2] if times else 0.0,
            "motion_planner": self.settings.motion.planner + (f"+{self.settings.motion.smooth}"
                                                              if self.settings.motion.smooth else ""),
            "motion_queries_optimised": sum(1 for q in queries if q.optimisation is not None),
            "collision_checks": sum(a._world.checker.checks for a in self._arms.values()),
            **lengths,
        }

    @staticmethod
    def from_json(data):
        """A value back from its JSON form in a run file (a stream module's `from_json` hook)."""
        return decode_value(data)

    def streams(self, eager: Iterable[str] = ()) -> dict:
        """Stream name -> code, for a stream module's STREAMS; the tests named in `eager` are
        called as soon as their inputs are real (docs/streams.md), not when a skeleton needs them."""
        code = {
            "sample-pose": self.sample_pose,
            "sample-pose-on": self.sample_pose_on,
            "sample-grasp": self.sample_grasp,
            "inverse-kinematics": self.inverse_kinematics,
            "plan-free-motion": self.plan_free_motion,
            "plan-holding-motion": self.plan_holding_motion,
            "test-cfree-pose-pose": self.test_cfree_pose_pose,
            "test-cfree-approach-pose": self.test_cfree_approach_pose,
            "test-cfree-traj-pose": self.test_cfree_traj_pose,
            "test-supported": _region_test(self.test_supported),
            "test-reachable": self.test_reachable,
            "distance": self.distance,
        }
        if len(self.scene.robots) > 1:      # each stream that moves an arm takes the robot first
            code.update({
                "inverse-kinematics": self.arm_inverse_kinematics,
                "plan-free-motion": self.arm_free_motion,
                "plan-holding-motion": self.arm_holding_motion,
                "test-reachable": self.arm_reachable,
                "test-cfree-traj-conf": self.test_cfree_traj_conf,
                "distance": self.arm_distance,
                "plan-team-motion": self.plan_team_motion,
            })
        for name in eager:
            if not getattr(code[name], "eager", False):     # test-supported is already
                code[name] = _eager(code[name])
        return code


def _facing(around: Pose, spread: float, grasp: Grasp, base, rng: random.Random) -> Pose:
    """A pose near `around`, turned about the vertical so that the grasp's point on the object
    faces `base` (the giver's) from the object's centre, a little noise on both."""
    xyz = tuple(c + rng.uniform(-spread, spread) for c in around.position)
    point = grasp.tool_in_object.position
    towards = math.atan2(base[1] - xyz[1], base[0] - xyz[0])
    yaw = towards - math.atan2(point[1], point[0]) if math.hypot(point[0], point[1]) > 1e-6 else 0.0
    turned = Pose((0.0, 0.0, 0.0), quat_from_rpy(0.0, 0.0, yaw + rng.uniform(-0.2, 0.2)))
    return Pose(xyz, (turned * around).orientation)


def _region_test(test):
    """A test on a pose and a place's footprint: cheap, so eager; and never optimistic, because
    a pose not sampled yet is in the place its sampler certifies, not in another."""
    region_test = _eager(test)
    region_test.optimistic = False
    return region_test


def _facts(fluents: Iterable[tuple] | None, predicate: str, length: int = 3) -> list[tuple]:
    """The fluents (predicate, argument, ...) of a predicate spelled in any case, with or without
    '-' or '_' (at-pose, AtPose, at_pose)."""
    return [f for f in fluents or ()
            if len(f) == length and str(f[0]).lower().replace("-", "").replace("_", "") == predicate]


def _eager(test):
    def eager_test(*args):
        return test(*args)
    eager_test.eager = True
    return eager_test


def decode_value(data):
    """Pose, Grasp, Approach, Trajectory by their JSON keys; a list of numbers a configuration."""
    motion = motion_value(data)
    if motion is not None:
        return motion
    if isinstance(data, dict):
        if "tool_in_object" in data and "kind" in data:
            return Grasp.from_json(data)
        if "xyz" in data and set(data) <= {"xyz", "quat"}:
            return Pose.from_json(data)
        return {k: decode_value(v) for k, v in data.items()}
    if isinstance(data, list):
        return tuple(decode_value(v) for v in data)
    return data
