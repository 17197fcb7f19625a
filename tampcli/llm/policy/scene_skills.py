"""The skills of skills.py acting in a robot problem's scene (a stream task whose module has
GEOMETRY, tampcli.geometry.streams.GeometricStreams): each one calls the task's own streams
(sample-grasp, inverse-kinematics, sample-pose, the motion streams and the collision tests) and
appends the steps it took to a plan of the task's domain, every value bound with the stream call
that made it, exactly as the stream planners record them. So the plan a policy makes is checked by
the same validator and recorded in the same run file as a planned one.

A skill that cannot do its job (no reachable grasp, no free spot, no motion) raises SkillFailure
and leaves the plan as it was."""
from __future__ import annotations

import copy
import itertools
import random
from dataclasses import dataclass, field, replace

from ...plan import Plan, PlanStep
from ...streams.values import to_json
from .interpreter import SkillFailure

GRASPS_TRIED = 6        # grasps of an object tried before a skill gives up
POSES_TRIED = 6         # placements on a surface tried before place gives up
IK_TRIED = 3            # inverse-kinematics answers tried per grasp and pose
MOTIONS_TRIED = 3       # motions planned to one configuration before a skill gives up


@dataclass(frozen=True)
class ConfHandle:
    """A configuration as a policy holds it (from above() or home()): the plan's name for it."""
    name: str

    def __str__(self) -> str:
        return f"configuration {self.name}"


@dataclass
class _Tries:
    """What one skill's tries found, for its failure message."""
    reachable: int = 0              # approaches inverse kinematics found
    touched: set = field(default_factory=set)   # objects an approach ran into
    touched_all: bool = True        # no approach was free of them
    occupied: int = 0               # placements refused: another object stands there


@dataclass(frozen=True)
class _Reach:
    obj: str
    pose: str               # names in the plan
    grasp: str
    conf: str
    approach: str


class SceneSkills:
    """The skills on `task` (a loaded robot stream task); `plan()` is what they did."""

    def __init__(self, task, seed: int = 0):
        self.task = task
        self.geometry = task.code.module.GEOMETRY
        self.scene = self.geometry.scene
        self.rng = random.Random(seed)
        self.values = {name: v.value for name, v in task.values.by_name.items()}
        self.problem_objects = set(self.values)
        self.entries: dict[str, dict] = {}
        self.calls: dict[tuple, int] = {}
        self.counters: dict[str, itertools.count] = {}
        self.steps: list[PlanStep] = []
        self.messages: list[str] = []
        self.prepared: dict[str, _Reach] = {}
        self.tried = _Tries()
        self.placed: dict[str, str] = {}            # object -> the surface a place left it on
        self.poses: dict[str, str] = {}             # object -> its pose's name, for objects not in the hand
        self.held: tuple[str, str] | None = None    # (object, grasp name)
        self.carried = None                         # how the held object hangs: the pick's Attachment
        self.conf = None
        self.can_move = True
        for atom in task.problem.init:
            if atom.predicate == "at-pose":
                self.poses[atom.args[0]] = atom.args[1]
            elif atom.predicate == "at-conf":
                self.conf = atom.args[0]
        self.start_conf = self.conf

    # ------------------------------------------------------------------ what the policy calls

    def call(self, name: str, args: tuple):
        return getattr(self, "skill_" + name)(*args)

    def skill_objects(self):
        return [b.name for b in self.scene.movable]

    def skill_surfaces(self):
        return [s.name for s in (*self.scene.surfaces, *self.scene.regions)]

    def skill_detect(self, name):
        self._object(name)
        return name

    def skill_on(self, obj, surface):
        self._object(obj)
        place = self._surface(surface)
        if self.held is not None and self.held[0] == obj:
            return False
        return self._rests_on(obj, self.poses[obj], place)

    def skill_holding(self):
        return None if self.held is None else self.held[0]

    def skill_home(self):
        return ConfHandle(self.start_conf)

    def skill_say(self, text):
        self.messages.append(str(text))

    def skill_above(self, obj):
        self._object(obj)
        if self.held is not None:
            raise SkillFailure(f"the hand holds {self.held[0]}: above() prepares a grasp, so place it first")
        self.tried = _Tries()
        for reach in self._reaches(obj, self.poses[obj], None):
            self.prepared[reach.conf] = reach
            return ConfHandle(reach.conf)
        raise SkillFailure(self._why_not(f"no grasp of {obj}", obj))

    def skill_move_to(self, conf):
        if not isinstance(conf, ConfHandle):
            raise SkillFailure("move_to takes a configuration from above() or home()")
        self._move(conf.name)

    def skill_grasp(self, obj):
        self._object(obj)
        if self.held is not None:
            raise SkillFailure(f"the hand holds {self.held[0]}: place it first")
        ready = self.prepared.get(self.conf)
        if ready is not None and ready.obj == obj and ready.pose == self.poses[obj]:
            self._hand_step("pick", ready)
            return
        self.tried = _Tries()
        for reach in self._reaches(obj, self.poses[obj], None):
            self.tried.touched_all = False
            if self._try_move(reach.conf):
                self._hand_step("pick", reach)
                return
        raise SkillFailure(self._why_not(f"no grasp of {obj}", obj))

    def skill_place(self, obj, surface):
        self._object(obj)
        place = self._surface(surface)
        if self.held is None or self.held[0] != obj:
            what = "nothing" if self.held is None else self.held[0]
            raise SkillFailure(f"the hand holds {what}: grasp({obj!r}) first")
        stream, inputs, samples = self._placements(obj, surface, place)
        self.tried = _Tries()
        for made in itertools.islice(samples, POSES_TRIED):
            pose = self._made(stream, inputs, (made,), "p")[0]
            if not self._pose_free(obj, pose):
                self.tried.occupied += 1
                continue
            for reach in self._reaches(obj, pose, self.held[1]):
                self.tried.touched_all = False
                if self._try_move(reach.conf):
                    self._set_down(reach, stream, inputs)
                    if not self._rests_on(obj, pose, place):   # the sampler's promise, checked
                        raise SkillFailure(f"{obj} is not on {surface} after the place")
                    self.placed[obj] = surface
                    return
        if not self.tried.reachable and self.tried.occupied:
            raise SkillFailure(f"no free spot on {surface} for {obj}: the other objects take the spots tried")
        raise SkillFailure(self._why_not(f"no spot on {surface} where the arm can set down {obj}", obj))

    # ------------------------------------------------------------------ the plan

    STATE = ("steps", "poses", "held", "carried", "conf", "can_move", "placed", "prepared")

    def snapshot(self) -> dict:
        """Where the skills stand (the values made stay: names are never reused)."""
        return {name: copy.copy(getattr(self, name)) for name in self.STATE}

    def restore(self, snapshot: dict) -> None:
        for name, value in snapshot.items():
            setattr(self, name, copy.copy(value))

    def where(self, obj: str) -> str:
        """Where `obj` is, in words: in the hand, or on which surface."""
        if self.held is not None and self.held[0] == obj:
            return "in the hand"
        on = [s for s in self.skill_surfaces() if self.skill_on(obj, s)]
        return f"on {on[0]}" if on else "on no surface"

    def plan(self) -> Plan:
        return Plan(tuple(self.steps), unit_cost=False, planner="policy")

    def _object(self, name) -> None:
        if name not in self.skill_objects():
            raise SkillFailure(f"the scene has no object {name!r} (objects: {', '.join(self.skill_objects())})")

    def _surface(self, name):
        if name not in self.skill_surfaces():
            raise SkillFailure(f"the scene has no surface {name!r} (surfaces: {', '.join(self.skill_surfaces())})")
        return self.scene.place(name)

    def _placements(self, obj: str, surface: str, place):
        """The stream, its inputs and its samples of poses of `obj` on `surface`: sample-pose, or
        on a surface of a movable object sample-pose-on, given where that object stands now."""
        support = place.body
        if not self.scene.body(support).movable:
            if ("stackable", obj, surface) not in self.task.init.facts:     # sample-pose's domain
                raise SkillFailure(f"the problem does not let {obj} be set down on {surface} "
                                   f"(no (stackable {obj} {surface}) in its :init)")
            return "sample-pose", (obj, surface), self.geometry.sample_pose(obj, surface, self.rng)
        if not {("stackable-on", obj, surface), ("top", surface, support)} <= self.task.init.facts:
            raise SkillFailure(f"the problem does not let {obj} be set down on {surface} (no (stackable-on "
                               f"{obj} {surface}) and (top {surface} {support}) in its :init)")
        if support not in self.poses:
            raise SkillFailure(f"{surface} is on {support}, which is in the hand")
        here = self.poses[support]
        return ("sample-pose-on", (obj, surface, support, here),
                self.geometry.sample_pose_on(obj, surface, support, self.values[here], self.rng))

    def _rests_on(self, obj: str, pose: str, place) -> bool:
        """Whether `obj` at `pose` rests on `place` where it lies now (one on a movable object
        moves with it, and is nowhere while that object is in the hand)."""
        from ...geometry.placements import is_on, surfaces_at

        now = {o: self.values[p] for o, p in self.poses.items()}
        return any(s.name == place.name and is_on(self.scene.body(obj), self.values[pose], s)
                   for s in surfaces_at(self.scene, now))

    def _fresh(self, prefix: str) -> str:
        counter = self.counters.setdefault(prefix, itertools.count(1))
        while True:
            name = f"{prefix}{next(counter)}"
            if name not in self.values:
                return name

    def _made(self, stream: str, inputs: tuple[str, ...], outputs: tuple, prefixes: str) -> tuple[str, ...]:
        """Name the outputs of one call of `stream` on `inputs` and remember where they came from."""
        key = (stream, inputs)
        self.calls[key] = call = self.calls.get(key, 0) + 1
        names = []
        for index, (value, prefix) in enumerate(zip(outputs, prefixes)):
            name = self._fresh(prefix)
            self.values[name] = value
            self.entries[name] = {"value": to_json(value), "stream": stream, "inputs": list(inputs),
                                  "output": index, "call": call}
            names.append(name)
        return tuple(names)

    def _step(self, action: str, args: tuple[str, ...], cost: float) -> None:
        values = {a: self.entries.get(a) or {"value": to_json(self.values[a])} for a in args if a in self.values
                  and not isinstance(self.values[a], str)}
        self.steps.append(PlanStep(action, args, cost, values or None))

    def _others(self, obj: str) -> list[tuple[str, str]]:
        return [(o, p) for o, p in self.poses.items() if o != obj]

    def _pose_free(self, obj: str, pose: str) -> bool:
        g = self.geometry
        return all(g.test_cfree_pose_pose(obj, self.values[pose], o, self.values[p]) for o, p in self._others(obj))

    def _reaches(self, obj: str, pose: str, grasp: str | None):
        """Grasp, configuration and approach for obj at pose (in the given grasp, or sampled ones)
        whose approach misses every other object where it stands."""
        g = self.geometry
        if ("graspable", obj) not in self.task.init.facts:       # sample-grasp's domain
            raise SkillFailure(f"the problem does not let {obj} be grasped (no (graspable {obj}) in its :init)")
        if grasp is None:
            grasps = (self._made("sample-grasp", (obj,), (made,), "g")[0]
                      for made in itertools.islice(g.sample_grasp(obj, self.rng), GRASPS_TRIED))
        else:
            grasps = iter((grasp,))
        for grasp_name in grasps:
            answers = g.inverse_kinematics(obj, self.values[pose], self.values[grasp_name], self.rng)
            for answer in itertools.islice(answers, IK_TRIED):
                if answer is None:
                    continue
                conf, approach = self._made("inverse-kinematics", (obj, pose, grasp_name), answer, "qt")
                self.tried.reachable += 1
                touched = [o for o, p in self._others(obj)
                           if not (g.test_cfree_approach_pose(obj, self.values[pose], self.values[grasp_name], o,
                                                              self.values[p])
                                   and g.test_cfree_traj_pose(self.values[approach], o, self.values[p]))]
                self.tried.touched.update(touched)
                if not touched:
                    yield _Reach(obj, pose, grasp_name, conf, approach)

    def _why_not(self, what: str, obj: str) -> str:
        """Why no reach of the last skill worked, from what its tries found."""
        tried = self.tried
        if not tried.reachable:
            return f"{what}: inverse kinematics found no arm configuration for any grasp tried"
        if tried.touched and tried.touched_all:
            return (f"{what}: every approach the arm can reach runs the hand or {obj} into "
                    f"{' and '.join(sorted(tried.touched))}")
        return f"{what}: no collision-free motion reaches the {tried.reachable} approaches found"

    def _set_down(self, reach: _Reach, stream: str, inputs: tuple[str, ...]) -> None:
        """The step that sets the held object down: on a block's top examples/stacking's
        `stack ?o ?p ?g ?q ?t ?r ?b ?pb`, else `place`, with its surface `?r` where the domain's
        place names one (the stacking domain's; the kitchen's does not)."""
        if stream == "sample-pose-on":
            self._hand_step("stack", reach, inputs[1:])
            return
        place = next(a for a in self.task.domain.actions if a.name == "place")
        self._hand_step("place", reach, inputs[1:len(place.params) - 4])

    def _hand_step(self, action: str, reach: _Reach, more: tuple[str, ...] = ()) -> None:
        self._step(action, (reach.obj, reach.pose, reach.grasp, reach.conf, reach.approach, *more), 1)
        if action == "pick":
            del self.poses[reach.obj]
            self.held = (reach.obj, reach.grasp)
            self.carried = self.values[reach.approach].attachment
        else:
            self.poses[reach.obj] = reach.pose
            self.held = self.carried = None
        self.can_move = True

    def _move(self, target: str) -> None:
        if not self._try_move(target):
            raise SkillFailure(f"no collision-free motion to {target} found")

    def _timed_motion_free(self, motion, poses: dict) -> bool:
        """The motion misses everything as tamp validate walks it: its timed samples, carrying
        its own attachment (the pick's: `_try_move`)."""
        from ...geometry.checks import first_collision

        world = self.geometry.world
        with world.placed(poses=poses, park_others=True):
            return first_collision(world, motion) is None

    def _try_move(self, target: str) -> bool:
        """Move the arm to `target` (one motion between two hand actions, as the domain says: a
        move right after a move replaces it); False, and nothing changed, when no motion is found."""
        if target == self.conf:
            return True
        undone = None
        if not self.can_move:
            undone = self.steps.pop()
            self.conf, self.can_move = undone.args[0], True
        g = self.geometry
        poses = {o: self.values[p] for o, p in self.poses.items()}
        fluents = [("at-pose", o, pose) for o, pose in poses.items()]
        q1, q2 = self.values[self.conf], self.values[target]
        for _ in range(MOTIONS_TRIED):
            if self.held is None:
                stream, inputs = "plan-free-motion", (self.conf, target)
                motions = g.plan_free_motion(q1, q2, fluents)
            else:
                obj, grasp = self.held
                stream, inputs = "plan-holding-motion", (self.conf, target, obj, grasp)
                motions = g.plan_holding_motion(q1, q2, obj, self.values[grasp], fluents)
            motion = next((m for m in motions if m is not None), None)
            if motion is None:
                break
            if self.carried is not None:
                # the object hangs as the pick closed on it: the motion checked, recorded and walked by
                # tamp validate carries that one attachment, not the motion stream's from the grasp alone
                motion = replace(motion, attachment=self.carried)
            if not self._timed_motion_free(motion, poses):
                continue
            (trajectory,) = self._made(stream, inputs, (motion,), "t")
            if self.held is None:
                self._step("move-free", (self.conf, trajectory, target), g.distance(q1, q2))
            else:
                self._step("move-holding", (self.conf, trajectory, target, *self.held), g.distance(q1, q2))
            self.conf, self.can_move = target, False
            return True
        if undone is not None:
            self.steps.append(undone)
            self.conf, self.can_move = undone.args[2], False
        return False
