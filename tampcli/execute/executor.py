"""The executor: plan on what the robot sees, run each step in physics, monitor, replan.

One trial: a fresh physics world (the replay engine's `Session`) holds the truth; the robot sees
it through the noise models (noise.py) and plans on what it sees with the same planner and
options as `tamp plan`, with geometric streams of the trial's own (`planning_world`: the stream
module's GEOMETRY is never changed). Each step's motions run in physics (a look the domain
declares, looks.py, sees instead); then the monitor (monitor.py) compares what should hold
with what the simulator shows, and the strategy (strategies.py) decides whether to replan from
the state as seen (belief.py), up to `max_replans` times. A trial succeeds when the goal holds
in the simulator at the end and every object stands upright on a surface.
"""
from __future__ import annotations

import itertools
import math
import random
import time
from dataclasses import dataclass, field, replace

from ..plan import Plan
from . import monitor
from ..geometry.poses import Pose
from .budget import cpu_limit
from .belief import GEOMETRIC, START_POSE, Belief, Knowledge, after, supports, task_from_belief
from .fusion import Track
from .looks import LOOK_ACTION, look_action, renamed
from .noise import NoiseModel, disturbed_pose, grasp_offset, observe, slips, turned
from .strategies import DEFAULT_STRATEGY, STRATEGIES

# Under noise an object lands up to a few sigmas from where it was put: the planner places
# objects this many sigmas in from the surfaces' borders (at most a quarter of a surface's width),
# or they end overhanging (off the surface).
PLACEMENT_SIGMAS = 2.0
SIGHTING_TRIES = 20         # draws of the pose noise before a sighting with objects overlapping is taken
STEP_SETTLE = 0.25          # s the world is left to settle after a step, before the robot looks
END_SETTLE = 1.0            # s after the last step, before the verdict
DEFAULT_MAX_REPLANS = 5
CENTRE_TOLERANCE = 0.001    # m: a grasp planned this close to the object's estimate goes as planned
# A place is moved this many sigmas (of the others' estimates) clear of the other objects: the
# plan placed it clear of where they were seen, a sighting that may be a centimetre off.
CLEARANCE_SIGMAS = 2.0
ACROSS_PADS = (0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5))     # a quarter turn about the tool's z: its y to x
# N: a contact this strong between the robot and an object while the hand goes down to a grasp,
# its fingers open, stops the hand (a guarded approach: a Panda senses a few newtons at its joints)
GUARD_FORCE = 5.0
GRASP_TRIES = 8             # grasps of a tipped-over object tried for an IK answer before it counts as ungraspable


@dataclass(frozen=True)
class ExecuteOptions:
    strategy: str = DEFAULT_STRATEGY
    max_replans: int = DEFAULT_MAX_REPLANS
    noise: NoiseModel = NoiseModel()
    planner: dict = field(default_factory=dict)     # solve_task's options: algorithm, planner, time_limit ...
    first_plan: Plan | None = None                  # run this one first (a recorded plan) instead of planning


@dataclass
class Replan:
    step: int                   # executed steps before it
    time: float                 # on the execution's clock
    reason: str
    seconds: float              # planning time on the wall clock
    status: str                 # the planner's (solved, unsolvable, ...)
    plan: list[str]             # its steps' labels
    reused: list[tuple]         # certified facts taken over from earlier plans
    retired: list[str]          # names no longer used: what they stood for moved
    cpu_seconds: float = 0.0    # the planning's CPU time, which its limit counts (budget.py)

    def to_json(self) -> dict:
        return {"step": self.step, "time": self.time, "reason": self.reason, "seconds": self.seconds,
                "cpu_seconds": self.cpu_seconds, "status": self.status, "plan": self.plan,
                "reused_facts": len(self.reused), "retired": self.retired}


@dataclass
class ExecutedStep:
    index: int                  # over all plans, 1-based
    plan: int                   # which plan it came from (0: the first)
    label: str
    start: float
    end: float
    poses: dict                 # object -> the true pose as the step began (free objects)
    holding: str | None         # what the hand truly held as it began

    def to_json(self) -> dict:
        return {"step": self.index, "plan": self.plan, "action": self.label, "start": self.start, "end": self.end,
                "poses": {k: v.to_json() for k, v in self.poses.items()}, "holding": self.holding}


@dataclass
class Trial:
    seed: int
    strategy: str
    success: bool = False
    outcome: str = ""
    seconds: float = 0.0
    cpu_seconds: float = 0.0    # this process's, for the whole trial: what a loaded machine does not inflate
    plans: list[Plan] = field(default_factory=list)
    replans: list[Replan] = field(default_factory=list)
    divergences: list = field(default_factory=list)
    observations: list[dict] = field(default_factory=list)
    steps: list[ExecutedStep] = field(default_factory=list)
    executed: list = field(default_factory=list)       # the PlanSteps run, in order
    frames: list = field(default_factory=list)
    segments: list = field(default_factory=list)
    events: list = field(default_factory=list)         # the physics' own (falls, missed grasps, contacts)
    belief: Belief | None = None                       # the last one

    def to_json(self) -> dict:
        return {"seed": self.seed, "strategy": self.strategy, "success": self.success, "outcome": self.outcome,
                "seconds": self.seconds, "cpu_seconds": self.cpu_seconds, "steps": len(self.executed), "replans": len(self.replans),
                "divergences": [d.to_json() for d in self.divergences]}


class Executor:
    """Trials of one loaded robot task (a StreamTask whose stream module has GEOMETRY)."""

    def __init__(self, task, options: ExecuteOptions = ExecuteOptions()):
        self.task, self.options = task, options
        self.geometry = task.code.module.GEOMETRY
        self.scene = self.geometry.scene
        self.strategy = STRATEGIES[options.strategy]
        self.look = look_action(task.domain)            # the domain's own look, if it declares one

    def trial(self, seed: int) -> Trial:
        from ..replay.simulation import Session

        started, cpu_started = time.perf_counter(), time.process_time()
        result = Trial(seed, self.strategy.name)
        task, geometry = self.planning_world(seed)
        session = Session(self.scene)
        try:
            _TrialRun(self, task, geometry, session, random.Random(seed), seed, result).run()
            session.run([], settle=END_SETTLE)
            result.success, result.outcome = self._verdict(session, result)
            result.frames, result.segments, result.events = session.frames, session.segments, session.events()
        finally:
            session.close()
            geometry.close()
        result.seconds, result.cpu_seconds = time.perf_counter() - started, time.process_time() - cpu_started
        return result

    def planning_world(self, seed: int):
        """(task, geometric streams) for one trial's planner: streams of their own, seeded by the
        trial, on the planning scene, with the task's code bound to them; the stream module's
        GEOMETRY is left as it is. Code that is not GEOMETRY's own method (a wrapper, a function
        of the module) runs as it is."""
        from ..geometry.streams import GeometricStreams

        geometry = GeometricStreams(self._planning_scene(), replace(self.geometry.settings, seed=seed))
        return replace(self.task, code=rebound(self.task.code, self.geometry, geometry)), geometry

    def _planning_scene(self):
        """The scene the planner samples placements in: the surfaces shrunk by the noise's margin."""
        noise = self.options.noise
        return self.shrunk_scene(PLACEMENT_SIGMAS * math.hypot(noise.pose_sigma, noise.grasp_sigma))

    def shrunk_scene(self, margin: float):
        """The scene with its surfaces shrunk by `margin` a side (see `_planning_scene`)."""
        from ..geometry.placements import footprint

        if not margin:
            return self.scene
        widest = max((2 * max(footprint(b, 0.0)) for b in self.scene.bodies if b.movable), default=0.0)

        def shrunk(surface):    # by at most a quarter of its width a side (a small stove keeps room),
            # and never below the widest movable object (a block's top keeps room for the block on it)
            inset = min(margin, min(surface.size) / 4, max(0.0, (min(surface.size) - widest) / 2))
            return replace(surface, size=tuple(extent - 2 * inset for extent in surface.size))
        return replace(self.scene, surfaces=tuple(map(shrunk, self.scene.surfaces)),
                       regions=tuple(map(shrunk, self.scene.regions)))

    def _verdict(self, session, result: Trial) -> tuple[bool, str]:
        world = session.world
        free = {n: world.pose(n) for n in world.movable if n != session.holding}
        for name, pose in free.items():
            if monitor.tilt(pose) > monitor.TIP_ANGLE:
                return False, f"{name} tipped over"
            if not supports(self.scene, name, pose, free):
                return False, f"{name} is on no surface"
        last = result.belief
        truth = Belief({n: (f"true-{n}", world.pose(n)) for n in world.movable if n != session.holding},
                       last.held if last is not None and session.holding is not None else None,
                       last.conf if last is not None else ("q0", tuple(world.start_conf)),
                       last.symbolic if last is not None else frozenset())
        if not goal_holds(task_from_belief(self.task, truth, Knowledge(), self.scene)[0]):
            return False, "the goal does not hold in the simulator" + (f" ({result.outcome})" if result.outcome else "")
        return True, "the goal holds in the simulator"


def rebound(code, shared, own):
    """`code` (a task's CodeBindings) with every method of `shared` replaced by the same method of `own`."""
    def table(bindings: dict) -> dict:
        return {name: replace(c, target=getattr(own, c.target.__name__))
                if getattr(c.target, "__self__", None) is shared else c for name, c in bindings.items()}
    return replace(code, streams=table(code.streams), functions=table(code.functions),
                   predicates=table(code.predicates))


def goal_holds(task) -> bool:
    """Whether the goal of `task` holds in its initial state."""
    from ..streams.engine import Run, StreamOptions

    run = Run(task, StreamOptions(algorithm="execute"))
    evaluator = run.real_evaluator()
    return evaluator.holds(evaluator.nnf_of(task.problem.goal), {}, evaluator.state(run.initial_basic))


class _TrialRun:
    """The state of one trial while it runs."""

    def __init__(self, executor: Executor, task, geometry, session, rng: random.Random, seed: int, result: Trial):
        self.ex, self.session, self.rng, self.seed, self.result = executor, session, rng, seed, result
        self.task, self.geometry = task, geometry       # the trial's own (Executor.planning_world)
        self.noise = executor.options.noise
        self.knowledge = Knowledge()
        self.values: dict = {}
        self.sightings = 0           # numbers the names of poses seen anew
        self.sighted: dict[str, float] = {}     # pose name -> the sigma it was seen with
        self.tracks: dict[str, Track] = {}      # object -> its sightings under its belief's name
        self.ik = None                          # for centring grasps, on the trial's planning world
        self.held_sigma = self.noise.pose_sigma     # m: how far off the held object may sit in the hand
        self.touch = None       # (object, robot link, N, time, segment): what the guard felt (_guard)
        self.bad_grasp = None   # (object, m off the pads' middle, m allowed, time): what the grasp check saw
        self.checked = None     # the start of the last grasp the check looked at (once a grasp)
        session.sim.on_grasp = self._grasp

    # ------------------------------------------------------------------ the world through the noise
    def _grasp(self, name: str) -> bool:
        if slips(self.noise, self.rng):
            return False
        world = self.session.world
        world.set_pose(name, grasp_offset(world.pose(name), self.noise, self.rng))
        return True

    def _seen(self) -> dict:
        """What the robot sees of the free objects: a sighting that puts two objects into each
        other is no sighting a perception system reports; it is drawn again (SIGHTING_TRIES)."""
        world = self.session.world
        free = [n for n in world.movable if n != self.session.holding]
        for _ in range(SIGHTING_TRIES):
            seen = {n: observe(world.pose(n), self.noise, self.rng) for n in free}
            if all(self.geometry.test_cfree_pose_pose(a, seen[a], b, seen[b])
                   for i, a in enumerate(free) for b in free[i + 1:]):
                break
        return seen

    def _fresh(self, obj: str, sigma: float) -> str:
        """A new name for a pose of `obj` seen with standard deviation `sigma`."""
        self.sightings += 1
        name = f"seen{self.sightings}-{obj}"
        self.sighted[name] = sigma
        return name

    # ------------------------------------------------------------------ the loop
    def run(self) -> None:
        ex, result = self.ex, self.result
        base = self.task
        world = self.session.world
        seen = self._seen()
        symbolic = frozenset((a.predicate, *a.args) for a in base.problem.init
                             if a.predicate in base.fluent_predicates and a.predicate not in GEOMETRIC)
        self.sighted.update({START_POSE + n: self.noise.pose_sigma for n in world.movable})
        belief = Belief({n: (START_POSE + n, seen[n]) for n in world.movable}, None,
                        ("q0", tuple(world.start_conf)), symbolic)
        self._observation("initial", seen, belief)
        plan = self._plan(belief, "the first plan", 0, ex.options.first_plan)
        if plan is None and not ex.strategy.on_failure:
            result.outcome = "no first plan"
            return
        belief, plan, replans = self._looking_again(belief, plan, 0, "no first plan")
        if plan is None:
            return
        disturb_at = self.rng.randint(1, len(plan.steps)) if self.noise.disturb and plan.steps else None
        while True:
            belief, divergences = self._execute(plan, belief, disturb_at)
            result.belief = belief
            if not divergences:
                return
            result.divergences += divergences
            if not ex.strategy.replans(divergences):    # the plan has ended: what failed stays failed
                result.outcome = "; ".join(d.reason for d in divergences if d.failure)
                return
            lost = self._lost(divergences)
            if lost is not None:        # no plan can help: the verdict wants every object on a surface
                result.outcome = f"{lost} fell off every surface"
                return
            lying = self._ungraspable()
            if lying is not None:       # nor here: the verdict wants every object upright
                result.outcome = f"{lying} tipped over, and no grasp takes it where it lies"
                return
            if replans >= ex.options.max_replans:
                result.outcome = f"out of replans ({ex.options.max_replans})"
                return
            replans += 1
            belief = self._resensed(belief, divergences)
            result.belief = belief
            plan = self._plan(belief, "; ".join(d.reason for d in divergences), len(result.plans) + replans)
            belief, plan, replans = self._looking_again(belief, plan, replans, "no plan from the state as seen")
            result.belief = belief
            if plan is None:
                return

    def _lost(self, divergences) -> str | None:
        """An object that fell below every surface (heights are seen exactly), or None."""
        world = self.session.world
        lowest = min(s.pose.position[2] for s in self.ex.scene.surfaces)
        return next((d.body for d in divergences if d.kind == monitor.FELL
                     and world.pose(d.body).position[2] < lowest - monitor.FALL_DROP), None)

    def _ungraspable(self) -> str | None:
        """A free object tipped over (tilt is seen exactly) that the arm reaches in none of
        GRASP_TRIES grasps where it lies (the grasp stream's, against the fixed bodies): no
        plan can stand it up again. None when there is none."""
        world = self.session.world
        rng = random.Random(self.seed)      # the trial's own stream of draws is left as it was
        for name in sorted(world.movable):
            pose = world.pose(name)
            if name == self.session.holding or monitor.tilt(pose) <= monitor.TIP_ANGLE:
                continue
            grasps = itertools.islice(self.geometry.sample_grasp(name, rng), GRASP_TRIES)
            if not any(next(self.geometry.inverse_kinematics(name, pose, g, rng), None) is not None for g in grasps):
                return name
        return None

    def _looking_again(self, belief: Belief, plan: Plan | None, replans: int, outcome: str):
        """What was seen may be what no plan fits: while there is no plan, look again and plan, each
        time as a replan; (belief, plan or None when out of replans, replans so far)."""
        result = self.result
        while plan is None:
            if replans >= self.ex.options.max_replans:
                result.outcome = outcome
                break
            replans += 1
            belief = self._resensed(belief, [], everything=True)
            plan = self._plan(belief, f"{outcome}: looking again", len(result.plans) + replans)
        return belief, plan, replans

    def _execute(self, plan: Plan, belief: Belief, disturb_at):
        """Run `plan` step by step until a divergence the strategy acts on, or to its end;
        (belief, the divergences that ended it: none when the goal is seen to hold)."""
        from ..geometry.execution import execution

        ex, session, result = self.ex, self.session, self.result
        world = session.world
        segments = execution(plan, belief.held[0] if belief.held else None)
        piece = len(result.plans) - 1
        for k, step in enumerate(plan.steps, 1):
            index = len(result.executed) + 1
            if disturb_at == index:
                self._disturb(index)
            mine = [replace(s, step=index) for s in segments if s.step == k]
            if step.action == "pick" and ex.strategy.centre:
                centred = self._centred(step, belief, index)
                if isinstance(centred, tuple) and isinstance(centred[1], list):   # a look no grasp follows
                    return centred
                if centred is not None:
                    step, belief = centred
                    mine = [replace(s, step=index) for s in execution(Plan((step,)))]
            elif step.action == "place" and ex.strategy.centre:
                cleared = self._cleared(step, belief, index)
                if cleared is not None:
                    step, belief = cleared
                    mine = [replace(s, step=index) for s in execution(Plan((step,)), session.holding)]
            start = session.clock
            poses = {n: world.pose(n) for n in world.movable if n != session.holding}
            result.steps.append(ExecutedStep(index, piece, step.label, start, start, poses, session.holding))
            self.touch = self.bad_grasp = None
            if session.run(mine, settle=STEP_SETTLE, until=self._guard if ex.strategy.guard else None) is not None:
                result.steps.pop()      # the step was not executed: the hand backs off (_backed_off)
                return self._backed_off(belief, index)
            result.steps[-1].end = session.clock
            result.executed.append(step)
            belief = after(belief, self.task.domain, step.action, step.args, self.values.__getitem__)
            if step.action == "place" and ex.strategy.centre:
                self._placed(step.args[0], belief)
            if ex.look is not None and step.action == LOOK_ACTION:
                looked = self._look(step.args[0], belief, index)
                if looked is not None:
                    belief, divergences = looked
                    if ex.strategy.replans(divergences):
                        return belief, divergences
                    result.divergences += divergences
            seen = self._seen()
            self._observation(f"after step {index}", seen, belief)
            self._remember(belief, seen, self.noise.pose_sigma)
            picking = any(s.grasped is not None for s in mine)
            divergences = monitor.check(belief, world, session.holding, seen, self.noise, index, session.clock,
                                        picking)
            if divergences and (ex.strategy.replans(divergences) or k == len(plan.steps)):
                return belief, divergences
            if divergences:
                result.divergences += divergences
        if goal_holds(self._task_seen(belief, self._seen())):
            return belief, []
        return belief, [monitor.Divergence(len(result.executed), session.clock, monitor.GOAL, None,
                                           "the plan has ended, and the goal is not seen to hold")]

    # ------------------------------------------------------------------ the guarded approach
    def _guard(self, segment, t: float) -> bool:
        """Whether the hand, on its way down to a grasp with the fingers open (a pick's first
        half), touches a free object with more than GUARD_FORCE, or, closed on it, fails the
        grasp check (`_grasp_is_bad`): what it sensed is kept for `_backed_off`."""
        from ..geometry.execution import PICK

        if segment is None or segment.kind != PICK:
            return False
        if segment.grasped is not None:
            return self._grasp_is_bad(segment, t)
        session = self.session
        touches = session.touching()
        body_ids = session.world.body_ids
        for name in session.world.movable:
            if name == session.holding:
                continue
            link, force = touches.get(body_ids[name], (None, 0.0))
            if force > GUARD_FORCE:
                self.touch = (name, link, force, t, segment)
                return True
        return False

    def _grasp_is_bad(self, segment, t: float) -> bool:
        """The grasp check: once the fingers have closed on a box (just before they squeeze, a
        pick's second half), a wrist camera sees it in the hand (with the look noise): a box
        whose face, across the closing axis, leaves a pad overhanging its edge by more than one
        look sigma is not squeezed (the squeeze would throw it out): True, kept for `_backed_off`."""
        from ..geometry.approach import GRIP_SECONDS
        from ..geometry.grasps import closing_width
        from ..geometry.scene import Box

        session = self.session
        name = segment.grasped[0]
        squeeze = segment.start_time + GRIP_SECONDS / 2     # replay.simulation's squeeze_from
        if session.holding != name or self.checked == segment.start_time or t < squeeze - 1.5 / session.sim.rate:
            return False
        self.checked = segment.start_time
        shape = self.ex.scene.body(name).shape
        gripper = session.world.robot.gripper
        if not isinstance(shape, Box) or gripper is None or not gripper.pad_width:
            return False
        world, look = session.world, self.noise.looking()
        seen = observe(world.pose(name), look, self.rng)
        in_tool = world.tool_pose().inverse() * seen
        across = abs(in_tool.position[0])           # the fingers close along the tool's y
        face = closing_width(shape, in_tool.inverse() * Pose.of((0.0, 0.0, 0.0), ACROSS_PADS))
        allowed = (face - gripper.pad_width) / 2 - look.pose_sigma
        self.result.observations.append({"event": "observation", "when": f"checking the grasp of {name}", "time": t,
                                         "object": name, "pose": seen, "in_hand": in_tool, "across": across,
                                         "allowed": allowed, "symbolic": frozenset(), "held": None})
        if across <= allowed:
            return False
        self.bad_grasp = (name, across, allowed, t)
        return True

    def _backed_off(self, belief: Belief, index: int):
        """After the guard stopped the hand (self.touch, or self.bad_grasp: then the fingers open
        first): it backs up the way it came down, to where the approach began (where the plan's
        last motion left it), and looks closer at the object: the touch or the grasp says it is
        not where it was believed. (belief with the look's pose under a new name, [the touch or
        the bad grasp, and whatever else is seen to differ])."""
        from ..geometry.approach import GRIP_SECONDS
        from ..geometry.execution import MOVE, Segment
        from ..geometry.trajectory import Trajectory, timed

        session, result = self.session, self.result
        world = session.world
        here = world.conf()
        if self.bad_grasp is not None:
            name, across, allowed, t = self.bad_grasp
            down, stood = session.segments[-2:]     # the approach down, and the wait at the grasp as cut
            back = timed(world, [here, *down.trajectory.positions[-2::-1]])
            opening = Trajectory(back.joint_names, (here, here), (0.0, GRIP_SECONDS / 2))
            session.run([Segment(index, stood.action, MOVE, opening, 0.0, None, released=(name, world.pose(name))),
                         Segment(index, stood.action, MOVE, back, GRIP_SECONDS / 2, None)], settle=STEP_SETTLE)
            kind = monitor.BAD_GRASP
            what = (f"the fingers closed on {name} {across * 100:.1f} cm off the pads' middle (more than "
                    f"{allowed * 100:.1f} cm: a pad overhangs its face), before they squeezed: the hand opened "
                    "and backed off")
        else:
            name, link, force, t, segment = self.touch
            went = session.segments[-1].trajectory      # the approach as far as it went (Session.run's cut)
            above = math.dist(world.tool_pose(here).position, world.tool_pose(segment.trajectory.end).position)
            back = timed(world, [here, *went.positions[-2::-1]])
            session.run([Segment(index, segment.action, MOVE, back, 0.0, None)], settle=STEP_SETTLE)
            kind = monitor.TOUCHED
            what = (f"the hand ({link}) touched {name} with {force:.0f} N {above * 100:.1f} cm above "
                    "the grasp, before the fingers closed: it backed off")
        new = belief
        words = ""
        if name in belief.poses:
            looked = self._closer_look(name, belief, index - 1)
            old, believed = belief.poses[name]
            self.knowledge.retire(old)
            new = belief.copy()
            fresh = self._fresh(name, self.noise.looking().pose_sigma)
            new.poses[name] = (fresh, looked)
            new.symbolic = renamed(belief.symbolic, old, fresh)
            words = f"; a closer look sees it {math.dist(looked.position[:2], believed.position[:2]) * 100:.1f} cm " \
                    "from where it was believed"
        touched = monitor.Divergence(index - 1, t, kind, name, what + words)
        seen = self._seen()
        self._observation(f"after backing off from {name}", seen, new)
        return new, [touched, *monitor.check(new, world, session.holding, seen, self.noise, index - 1,
                                              session.clock, False)]

    def _task_seen(self, belief: Belief, seen: dict):
        now = Belief({n: (f"now-{n}", p) for n, p in seen.items()}, belief.held, belief.conf, belief.symbolic)
        return task_from_belief(self.task, now, Knowledge(), self.ex.scene)[0]

    def _closer_look(self, obj: str, belief: Belief, step: int) -> Pose:
        """What a closer look (with the look noise) at `obj` sees after `step` executed steps."""
        looked = observe(self.session.world.pose(obj), self.noise.looking(), self.rng)
        _, believed = belief.poses[obj]
        self.result.observations.append({"event": "look", "time": self.session.clock, "object": obj, "after_step": step,
                                         "pose": looked, "believed": believed,
                                         "offset": math.dist(looked.position[:2], believed.position[:2]),
                                         "symbolic": belief.symbolic, "held": belief.held})
        self._remember(belief, {obj: looked}, self.noise.looking().pose_sigma)
        return looked

    def _look(self, obj: str, belief: Belief, step: int, looked: Pose | None = None):
        """A closer look at `obj` after `step` executed steps (the domain's look, or `looked`, the
        resense strategy's that no centred grasp follows): a belief that it contradicts is
        replaced; (belief, [divergence]) or None."""
        if obj not in belief.poses or obj == self.session.holding:
            return None
        if looked is None:
            looked = self._closer_look(obj, belief, step)
        name, believed = belief.poses[obj]
        d = math.dist(looked.position[:2], believed.position[:2])
        if d <= monitor.LOOK_TOLERANCE:
            return None
        self.knowledge.retire(name)
        new = belief.copy()
        fresh = self._fresh(obj, self.noise.looking().pose_sigma)
        new.poses[obj] = (fresh, looked)
        new.symbolic = renamed(belief.symbolic, name, fresh)     # what a look found holds of what it sees
        return new, [monitor.Divergence(step, self.session.clock, monitor.LOOKED, obj,
                                        f"a closer look sees {obj} {d * 100:.1f} cm from where it was believed")]

    # ------------------------------------------------------------------ centring the grasp
    def _remember(self, belief: Belief, seen: dict, sigma: float) -> None:
        """Add sightings (of standard deviation `sigma`) to the tracks of the objects they see
        where the belief has them (within the monitor's gate: else the object moved)."""
        for obj, pose in seen.items():
            if obj not in belief.poses:
                continue
            name, believed = belief.poses[obj]
            track = self.tracks.get(obj)
            if track is None or track.name != name:
                track = self.tracks[obj] = Track(name)
                if name in self.sighted:        # the belief's pose is a sighting itself
                    track.add(believed, self.sighted[name])
            if not monitor.apart(self.ex.scene, obj, pose, believed, self.noise)[2]:
                track.add(pose, sigma)

    def _centred(self, step, belief: Belief, index: int):
        """The pick `step` with its grasp centred on where the object is best seen: the mean of
        its sightings (fusion.py), after a closer look for the resense strategy. (step, belief)
        with the object's pose under a new name and the approach moved there; None to run the
        step as planned; (belief, [divergence]) for a look that no centred grasp can follow."""
        obj = step.args[0]
        if obj not in belief.poses or obj == self.session.holding:
            return None
        looked = self._closer_look(obj, belief, index - 1) if self.ex.strategy.look else None
        name, _ = belief.poses[obj]
        estimate, sigma, sightings = self._estimate(obj, belief)
        self.held_sigma = sigma         # where the object will sit in the hand, for its place (_cleared)
        approach_name, planned = self._approach_of(step)
        moved = None
        if planned is not None and sightings:
            if monitor.round_body(self.ex.scene, obj):      # a cylinder's turn is not seen: keep the grasp's heading
                estimate = Pose.of(estimate.position, planned.pose.orientation)
            if math.dist(estimate.position[:2], planned.pose.position[:2]) <= CENTRE_TOLERANCE:
                return None
            moved = self._recentred(planned, estimate, {n: p for n, (_, p) in belief.poses.items() if n != obj})
        if moved is None:       # the grasp goes where the plan saw the object
            self.held_sigma = self.sighted.get(name, self.noise.pose_sigma)
            return self._look(obj, belief, index - 1, looked) if looked is not None else None
        pose_name = self._fresh(obj, sigma)
        self.result.observations.append({"event": "observation", "when": f"centring the grasp of {obj}",
                                         "time": self.session.clock, "object": obj, "before_step": index,
                                         "pose": estimate, "planned": planned.pose, "sightings": sightings,
                                         "sigma": sigma, "symbolic": belief.symbolic, "held": belief.held})
        new = belief.copy()
        new.poses[obj] = (pose_name, estimate)
        new.symbolic = renamed(belief.symbolic, name, pose_name)
        return self._moved_step(step, name, pose_name, approach_name, moved), new

    def _placed(self, obj: str, belief: Belief) -> None:
        """A placed object stands where the hand put it, off by as much as it sat off in the hand:
        the place is a sighting of that sigma, the first of the object's track under its name.
        Without it, a re-pick soon after a place is centred on the mean of one or two sightings."""
        if obj in belief.poses:
            self.sighted[belief.poses[obj][0]] = math.hypot(self.held_sigma, self.noise.grasp_sigma)

    def _cleared(self, step, belief: Belief, index: int):
        """The place `step` moved clear of the other objects by CLEARANCE_SIGMAS of their
        estimates' uncertainty (the plan placed it clear of where they were first seen, which
        may be a centimetre off); None to run it as planned."""
        approach_name, planned = self._approach_of(step)
        if planned is None:
            return None
        obj, target = planned.object, planned.pose
        others = {n: self._estimate(n, belief)[:2] for n in belief.poses if n != obj}
        push = [0.0, 0.0]
        for other, (pose, sigma) in others.items():
            need = CLEARANCE_SIGMAS * sigma
            gap = self._gap(obj, target, other, pose, need)
            if gap >= need:
                continue
            dx, dy = (a - b for a, b in zip(target.position[:2], pose.position[:2]))
            norm = math.hypot(dx, dy) or 1.0
            push[0] += (need - gap + CENTRE_TOLERANCE) * dx / norm
            push[1] += (need - gap + CENTRE_TOLERANCE) * dy / norm
        if push == [0.0, 0.0]:
            return None
        there = turned(target, push[0], push[1], 0.0)
        poses = {n: pose for n, (pose, _) in others.items()}
        # pushed to a border, it would overhang: it stays CLEARANCE_SIGMAS of where it sits in the hand inside
        inside = self.ex.shrunk_scene(CLEARANCE_SIGMAS * math.hypot(self.held_sigma, self.noise.grasp_sigma))
        if sorted(supports(inside, obj, there, poses)) != sorted(supports(self.ex.scene, obj, target, poses)):
            return None
        if any(self._gap(obj, there, n, pose, CLEARANCE_SIGMAS * sigma) < CLEARANCE_SIGMAS * sigma
               for n, (pose, sigma) in others.items()):
            return None
        moved = self._recentred(planned, there, poses)
        pose_name = next((a for a in step.args if isinstance(self.values.get(a), Pose)
                          and math.dist(self.values[a].position, target.position) < 1e-9), None)
        if moved is None or pose_name is None:
            return None
        self.sightings += 1
        cleared = f"cleared{self.sightings}-{obj}"
        self.result.observations.append({"event": "observation", "when": f"clearing the place of {obj}",
                                         "time": self.session.clock, "object": obj, "before_step": index,
                                         "pose": there, "planned": target, "symbolic": belief.symbolic,
                                         "held": belief.held})
        return self._moved_step(step, pose_name, cleared, approach_name, moved), belief

    def _estimate(self, obj: str, belief: Belief) -> tuple[Pose, float, int]:
        """(pose, sigma, sightings) of where `obj` is best seen: its track's, or the belief's
        pose (at the pose noise) when it has none."""
        name, believed = belief.poses[obj]
        track = self.tracks.get(obj)
        if track is None or track.name != name or not track.sightings:
            return believed, self.sighted.get(name, self.noise.pose_sigma), 0
        return track.estimate(), track.sigma, len(track.sightings)

    def _approach_of(self, step):
        """(name, Approach) of a pick's or place's approach argument, or (None, None)."""
        from ..geometry.approach import Approach
        from ..geometry.execution import motion_value

        for a in step.args:
            motion = motion_value(self.values.get(a))
            if isinstance(motion, Approach):
                return a, motion
        return None, None

    def _recentred(self, planned, pose: Pose, others: dict):
        """`planned`'s approach moved to its object at `pose`, with the other objects at `others`."""
        from ..geometry.approach import recentred
        from ..geometry.ik import InverseKinematics

        world = self.geometry.world
        if self.ik is None:
            self.ik = InverseKinematics(world, self.geometry.settings.ik)
        with world.placed(poses=others):
            return recentred(world, self.ik, planned, pose, self.rng, self.geometry.settings.motion.resolution)

    def _gap(self, a: str, pa: Pose, b: str, pb: Pose, within: float) -> float:
        """The distance between objects a at pa and b at pb, up to `within` (more: `within`)."""
        world = self.geometry.world
        with world.placed(poses={a: pa, b: pb}):
            points = world.p.getClosestPoints(world.body_ids[a], world.body_ids[b], within,
                                              physicsClientId=world.client)
        return min((point[8] for point in points), default=within)

    def _moved_step(self, step, pose_name: str, new_pose: str, approach_name: str, moved):
        """`step` with its pose and approach replaced by `moved`'s, under new names."""
        approach_new = f"{new_pose.split('-')[0]}-{approach_name}"
        self.knowledge.retire(pose_name)
        args = tuple({pose_name: new_pose, approach_name: approach_new}.get(a, a) for a in step.args)
        values = dict(step.values or {})
        values[new_pose] = {"value": moved.pose.to_json()}
        values[approach_new] = {"value": moved.to_json()}
        self.values[new_pose], self.values[approach_new] = moved.pose, moved
        return replace(step, args=args, values=values)

    def _disturb(self, index: int) -> None:
        session = self.session
        world = session.world
        free = sorted(n for n in world.movable if n != session.holding)
        if not free:
            return
        name = self.rng.choice(free)
        poses = {n: world.pose(n) for n in free}
        pose = disturbed_pose(self.ex.scene, name, poses, self.rng)
        if pose is None:
            return
        session.move(name, pose)
        self.result.observations.append({"event": "disturbance", "time": session.clock, "object": name,
                                         "from": poses[name], "pose": pose, "before_step": index,
                                         "symbolic": frozenset(), "held": None})

    def _resensed(self, belief: Belief, divergences, everything: bool = False) -> Belief:
        """The belief to replan from: objects seen beyond the gate, or named by a divergence, get
        what is seen now (under new names); the rest keep theirs, with what was made from them.
        `everything`: every object gets what is seen now."""
        session = self.session
        world = session.world
        # what a closer look has just seen stays as seen (a look, or the look after a touch)
        suspects = {d.body for d in divergences
                    if d.body is not None and d.kind not in (monitor.LOOKED, monitor.TOUCHED, monitor.BAD_GRASP)}
        if everything or any(d.kind == monitor.GOAL for d in divergences):    # which object is off is not known
            suspects |= set(world.movable)
        new = belief.copy()
        if belief.held is not None and session.holding != belief.held[0]:
            new.held = None
        seen = self._seen()
        for name in sorted(seen):
            old = new.poses.get(name)
            if old is not None and name not in suspects:
                if not monitor.apart(self.ex.scene, name, seen[name], old[1], self.noise)[2]:
                    continue
            if old is not None:
                self.knowledge.retire(old[0])
            new.poses[name] = (self._fresh(name, self.noise.pose_sigma), seen[name])
        for name in list(new.poses):
            if name not in seen:
                new.poses.pop(name)
        self._observation("before replanning", seen, new)
        return new

    def _plan(self, belief: Belief, reason: str, piece: int, recorded: Plan | None = None) -> Plan | None:
        """A plan from `belief` (or `recorded`, a plan made before, for it)."""
        from ..search.limits import OutOfTime
        from ..streams import solve_task
        from ..streams.result import OUT_OF_TIME

        ex, result = self.ex, self.result
        retired = sorted(self.knowledge.retired)
        task, reused = task_from_belief(self.task, belief, self.knowledge, ex.scene)
        self.values = {n: v.value for n, v in task.values.by_name.items()}
        if recorded is not None:
            result.plans.append(recorded)
            self.knowledge.learn(recorded, self.geometry.from_json)
            self.values.update(self.knowledge.values)
            return recorded
        options = dict(ex.options.planner)
        limit = options.pop("time_limit", None)
        started, cpu_started = time.perf_counter(), time.process_time()
        solution = None
        try:
            with cpu_limit(limit) as enforced:      # CPU seconds (budget.py); else the wall clock's
                solution = solve_task(task, seed=self.seed + piece, time_limit=None if enforced else limit,
                                      **options)
        except OutOfTime:       # the timer fired as solve_task returned, before its answer was kept
            pass
        seconds, cpu = time.perf_counter() - started, time.process_time() - cpu_started
        plan = solution.plan if solution is not None else None
        status = solution.status if solution is not None else OUT_OF_TIME
        if piece:
            result.replans.append(Replan(len(result.executed), self.session.clock, reason, seconds, status,
                                         [s.label for s in plan.steps] if plan else [], reused, retired, cpu))
        if plan is None:
            return None
        result.plans.append(plan)
        self.knowledge.learn(plan, self.geometry.from_json)
        self.values.update(self.knowledge.values)
        return plan

    def _observation(self, when: str, seen: dict, belief: Belief) -> None:
        self.result.observations.append({"event": "observation", "when": when, "time": self.session.clock,
                                         "seen": seen, "holding": self.session.holding,
                                         "symbolic": belief.symbolic, "held": belief.held})
