"""Time-parameterised joint trajectories, the form a run file records.

`time_parameterize` turns a path (joint-space waypoints) into a Trajectory that stops at each
waypoint and follows each straight segment with a trapezoidal velocity profile, one profile for
all joints so that they start and finish together and the motion stays on the segment. The
profile's speed and acceleration are the largest that keep every joint within its limits, so
joint j moves at most max_velocity[j] and accelerates at most max_acceleration[j].

Samples are `sample_period` apart within a segment, so a consumer that interpolates linearly
between samples (validate, replay, Foxglove) stays on the path and within the limits.

`time_optimal` is the other timing: TOPP-RA (topp.py) runs a cubic spline through the waypoints
as fast as the limits allow, without stopping at each. On the dense, smooth paths
the optimisers make that is far shorter; on a sampling planner's few sharp corners the spline
swings wide of the checked segments. `best_timing` makes both and keeps the shorter one that
keeps the limits and whose samples are collision-free (docs/motion.md has the measurements).
"""
from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from itertools import pairwise

from . import paths
from .world import Attachment

SAMPLE_PERIOD = 0.05          # seconds between samples within a segment


@dataclass(frozen=True, slots=True)
class Trajectory:
    joint_names: tuple[str, ...]
    positions: tuple[tuple[float, ...], ...]   # one row per sample, one column per joint
    times: tuple[float, ...]                   # seconds from the trajectory's start, increasing
    attachment: Attachment | None = None       # the object carried along, if any
    # how it was made: planner, optimiser, iterations, costs, min_clearance, timing (for run files)
    motion: dict | None = field(default=None, compare=False)
    robot: str | None = None                   # the robot that moves, in a scene of several; None: the only one

    def __post_init__(self):
        if len(self.positions) != len(self.times):
            raise ValueError(f"{len(self.positions)} positions for {len(self.times)} times")
        if any(len(row) != len(self.joint_names) for row in self.positions):
            raise ValueError("every row of positions needs one value per joint")
        if any(b < a for a, b in pairwise(self.times)):
            raise ValueError("times must not decrease")

    @property
    def duration(self) -> float:
        return self.times[-1] - self.times[0] if self.times else 0.0

    @property
    def start(self) -> tuple[float, ...]:
        return self.positions[0]

    @property
    def end(self) -> tuple[float, ...]:
        return self.positions[-1]

    def at(self, t: float) -> tuple[float, ...]:
        """The configuration at time t (linear between samples, held before and after)."""
        times = self.times
        if t <= times[0]:
            return self.positions[0]
        if t >= times[-1]:
            return self.positions[-1]
        k = bisect.bisect_right(times, t)
        t0, t1 = times[k - 1], times[k]
        a, b = self.positions[k - 1], self.positions[k]
        u = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
        return tuple(x + (y - x) * u for x, y in zip(a, b))

    def reversed(self) -> Trajectory:
        end = self.times[-1]
        return Trajectory(self.joint_names, self.positions[::-1], tuple(end - t for t in self.times[::-1]),
                          self.attachment, self.motion, self.robot)

    def to_json(self) -> dict:
        out = {"joint_names": list(self.joint_names), "positions": [list(row) for row in self.positions],
               "times": list(self.times)}
        if self.attachment is not None:
            out["attachment"] = self.attachment.to_json()
        if self.motion is not None:
            out["motion"] = self.motion
        if self.robot is not None:
            out["robot"] = self.robot
        return out

    @staticmethod
    def from_json(data: dict) -> Trajectory:
        attachment = data.get("attachment")
        names = data["joint_names"]
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise ValueError("'joint_names' is not a list of names")
        rows = data["positions"]
        if not isinstance(rows, list) or not all(isinstance(row, list) and len(row) == len(names) for row in rows):
            raise ValueError(f"'positions' is not a list of rows of {len(names)} numbers")
        robot = data.get("robot")
        if robot is not None and not isinstance(robot, str):
            raise ValueError("'robot' is not a robot's name")
        return Trajectory(tuple(names), tuple(tuple(_finite(v, "positions") for v in row) for row in rows),
                          tuple(_finite(t, "times") for t in data["times"]),
                          Attachment.from_json(attachment) if attachment else None,
                          data["motion"] if isinstance(data.get("motion"), dict) else None, robot)


def _finite(value, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{field!r} holds {value!r}, not a finite number")
    return float(value)


def _profile(velocity: float, acceleration: float) -> tuple[float, float, float]:
    """A rest-to-rest trapezoid over a unit distance: (total time, ramp time, cruise speed)."""
    if velocity * velocity / acceleration >= 1.0:        # never reaches cruise speed: a triangle
        ramp = math.sqrt(1.0 / acceleration)
        return 2 * ramp, ramp, acceleration * ramp
    ramp = velocity / acceleration
    return ramp + 1.0 / velocity, ramp, velocity


def _progress(t: float, total: float, ramp: float, speed: float) -> float:
    """How far along the unit segment the trapezoid is at time t."""
    accel = speed / ramp
    if t <= ramp:
        return 0.5 * accel * t * t
    if t >= total - ramp:
        r = total - t
        return 1.0 - 0.5 * accel * r * r
    return 0.5 * accel * ramp * ramp + speed * (t - ramp)


def time_parameterize(path: Sequence[Sequence[float]], joint_names: Sequence[str],
                      max_velocity: Sequence[float], max_acceleration: Sequence[float],
                      sample_period: float = SAMPLE_PERIOD, attachment: Attachment | None = None) -> Trajectory:
    """The trajectory through the waypoints, at rest at each, within the limits (see the module)."""
    if not path:
        raise ValueError("a path needs at least one waypoint")
    positions = [tuple(float(v) for v in path[0])]
    times = [0.0]
    for a, b in pairwise(path):
        deltas = [y - x for x, y in zip(a, b)]
        # Progress s runs 0..1; joint j moves deltas[j] * s, so s' and s'' are capped per joint.
        velocity = min((v / abs(d) for v, d in zip(max_velocity, deltas) if d), default=math.inf)
        acceleration = min((c / abs(d) for c, d in zip(max_acceleration, deltas) if d), default=math.inf)
        if math.isinf(velocity):
            continue                                      # a repeated waypoint
        total, ramp, speed = _profile(velocity, acceleration)
        steps = max(2, math.ceil(total / sample_period))
        t0 = times[-1]
        for k in range(1, steps + 1):
            t = total * k / steps
            if k == steps:                                # the waypoint itself: x + (y - x) may round off y
                positions.append(tuple(float(v) for v in b))
            else:
                s = _progress(t, total, ramp, speed)
                positions.append(tuple(x + d * s for x, d in zip(a, deltas)))
            times.append(t0 + t)
    return Trajectory(tuple(joint_names), tuple(positions), tuple(times), attachment)


def timed(world, path: Sequence[Sequence[float]], attachment: Attachment | None = None) -> Trajectory:
    """`time_parameterize` with the world's planning joints and their limits (and its robot's
    name, in a scene of several)."""
    return replace(time_parameterize(path, world.joint_names, [j.max_velocity for j in world.joints],
                                     [j.max_acceleration for j in world.joints], attachment=attachment),
                   robot=robot_of(world))


def robot_of(world) -> str | None:
    """What a trajectory of this world's arm records as its `robot`: None when it is the only one."""
    return world.robot.name if len(world.arms) > 1 else None


def time_optimal(path: Sequence[Sequence[float]], joint_names: Sequence[str], max_velocity: Sequence[float],
                 max_acceleration: Sequence[float], sample_period: float = SAMPLE_PERIOD,
                 attachment: Attachment | None = None, scale: float = 0.95,
                 shorter_than: float = math.inf) -> Trajectory | None:
    """The time-optimal timing (topp.py, TOPP-RA) of a clamped cubic spline through the waypoints
    (knots at their joint-space length), within `scale` of the limits; None without numpy, if there
    is none, or if it takes `shorter_than` seconds or more (a spline that all but stops at a sharp
    turn would be sampled for nothing)."""
    try:
        from . import topp
    except ImportError:
        return None
    points = [tuple(float(v) for v in path[0])]
    points += [tuple(float(v) for v in q) for q in path[1:] if math.dist(q, points[-1]) > 1e-9]
    if len(points) < 2:
        return None
    velocity, acceleration = [scale * v for v in max_velocity], [scale * a for a in max_acceleration]
    solved = topp.parameterize(points, velocity, acceleration, grid_points=max(100, 4 * len(points)))
    if solved is None:
        return None
    spline, grid, speed, total = solved
    if total >= shorter_than:
        return None
    steps = max(2, math.ceil(total / sample_period))
    times = [total * k / steps for k in range(steps + 1)]
    rows = [tuple(float(x) for x in row) for row in topp.sample(spline, grid, speed, times)]
    rows[0], rows[-1] = points[0], points[-1]
    return Trajectory(tuple(joint_names), tuple(rows), tuple(times), attachment)


def best_timing(world, free, path: Sequence[Sequence[float]], attachment: Attachment | None = None,
                resolution: float = paths.DEFAULT_RESOLUTION, walk_kept: bool = False) -> Trajectory | None:
    """The trapezoid's or the time-optimal timing, whichever is shorter and valid (see the module);
    `motion["timing"]` says which. `free`: the world's compiled check, as the path was planned.
    With `walk_kept`, the trapezoid's samples are walked too, as the time-optimal ones always are (the walk of
    `checks.first_collision`, `tamp validate`'s): None when the kept timing's samples collide."""
    trapezoid = timed(world, path, attachment)
    chosen, how = trapezoid, "trapezoid"
    if len(path) > 2:
        v, a = [j.max_velocity for j in world.joints], [j.max_acceleration for j in world.joints]
        optimal = time_optimal(path, world.joint_names, v, a, attachment=attachment, shorter_than=trapezoid.duration)
        optimal = None if optimal is None else replace(optimal, robot=trapezoid.robot)
        if (optimal is not None and check_limits(optimal, v, a) is None
                and all(world.within_limits(q) for q in optimal.positions)
                and paths.first_collision(free, optimal.positions, resolution) is None):
            chosen, how = optimal, "topp-ra"
    if walk_kept and how == "trapezoid" and paths.first_collision(free, trapezoid.positions, resolution) is not None:
        return None
    return replace(chosen, motion={"timing": how})


def check_limits(trajectory: Trajectory, max_velocity: Sequence[float], max_acceleration: Sequence[float] | None = None,
                 slack: float = 1e-6) -> str | None:
    """A description of the first limit the samples break (finite differences), or None."""
    pos, times = trajectory.positions, trajectory.times
    names = trajectory.joint_names
    velocities = []
    for k in range(1, len(pos)):
        dt = times[k] - times[k - 1]
        if dt <= 0:
            if pos[k] != pos[k - 1]:
                return f"a jump at t = {times[k]:.3f} s (two samples at one time)"
            velocities.append((times[k], [0.0] * len(names)))
            continue
        v = [(y - x) / dt for x, y in zip(pos[k - 1], pos[k])]
        for j, vj in enumerate(v):
            if abs(vj) > max_velocity[j] * (1 + slack):
                return f"joint {names[j]} moves at {abs(vj):.3f} at t = {times[k]:.3f} s, beyond its limit {max_velocity[j]:g}"
        velocities.append(((times[k] + times[k - 1]) / 2, v))
    if max_acceleration is None:
        return None
    for (t0, v0), (t1, v1) in pairwise(velocities):
        if t1 <= t0:
            continue
        for j in range(len(names)):
            a = abs(v1[j] - v0[j]) / (t1 - t0)
            if a > max_acceleration[j] * (1 + slack) + 1e-9:
                return f"joint {names[j]} accelerates at {a:.3f} at t = {t1:.3f} s, beyond its limit {max_acceleration[j]:g}"
    return None
