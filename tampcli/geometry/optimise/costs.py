"""The cost model CHOMP, STOMP and TrajOpt share: one query's trajectory, its smoothness, its
distance to the obstacles, its joint limits.

A trajectory is `waypoints` free configurations between the query's fixed start and goal, one
row each (`x`, shape (N, d)); `full(x)` puts the ends back. Time runs from 0 to 1 over the N + 1
equal steps, so the finite differences are velocities and accelerations of that unit-time motion.

* Smoothness: 1/2 x'Ax + b'x + c, the summed squared velocity and acceleration of the unit-time
  motion (weights `velocity` and `acceleration`). A is CHOMP's metric: CHOMP preconditions with
  A^-1, STOMP samples its noise from N(0, A^-1), TrajOpt puts A in its QP.
* Obstacles: signed distances from pybullet's closest points between each moving robot link (and
  the held object) and every obstacle body, within `margin` plus a look-ahead. Their gradient
  is the contact normal through the link's point Jacobian (calculateJacobian). CHOMP and STOMP
  use CHOMP's smoothed hinge of the distance; TrajOpt the hinge itself (`hinge_terms`).
* Joint limits: the squared excursion beyond them (the optimisers also clip to them).
* Self-collision: measuring every pair of the arm's links would cost more than all the rest, so
  a pair is measured only once the final check has found it in contact (`collision_free` learns
  it); TrajOpt's next penalty round then pushes it apart.

* Near pairs: a full distance query asks every obstacle body (a dozen pybullet calls); the
  (link, body) pairs it finds within margin + look-ahead are kept per `slot` (a waypoint). A
  query with `refresh=False` asks only its slot's pairs, one call each, and none at all where no
  pair was near: STOMP's rollouts ask so about the pairs near the mean trajectory, CHOMP between
  its `refresh` steps; the final check at the resolution has the last word on collisions.

* Spheres (`use_distance("spheres")`, the optimisers' default `distance`): the obstacle terms
  above measured on spheres fitted to the arm (spheres.py), every waypoint (rollout, segment
  sample) in one numpy call; `contacts`, the reported clearance and the final check stay
  pybullet's.

* Floor (`floors`, `shortfalls`): the clearance a result must keep, `floor` (1 cm) or near an
  end that stands nearer, that end's clearance rising to it; the optimisers' costs aim at the
  margin, base.Optimiser pushes a free result out to the floor where it falls short.

The links of the first moving part (Panda's link 1) only turn about the mount's axis, so their
distance to the fixed bodies is left out: it cannot change, and the mount touches the table.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .. import paths
from ..world import PARKING
from .spheres import UNCOVERED


@dataclass(frozen=True, slots=True)
class CostWeights:
    velocity: float = 1.0          # summed squared velocity of the unit-time motion
    acceleration: float = 0.01     # summed squared acceleration of the unit-time motion
    obstacle: float = 100.0        # per metre of smoothed hinge, summed over waypoints and link pairs
    limits: float = 1000.0         # per squared rad beyond a joint limit


@dataclass(frozen=True, slots=True)
class Contact:
    """One link (or the held object) near one obstacle at one configuration."""
    distance: float                # signed: negative when they overlap (m)
    gradient: np.ndarray           # d distance / d q over the planning joints
    pair: tuple[int, int]          # (robot link, or -2 for the held object; obstacle body)


@dataclass(frozen=True)
class Result:
    """What one optimisation did: `path` is the start, the waypoints and the goal."""
    optimiser: str
    solved: bool                   # the path is free at the checker's resolution
    status: str
    path: tuple[tuple[float, ...], ...] | None
    iterations: int
    costs: dict[str, float] = field(default_factory=dict)   # the final cost terms
    min_clearance: float | None = None      # m, over the path at the resolution, capped at the look-ahead
    seconds: float = 0.0
    cpu_seconds: float = 0.0                # this process's CPU time over the same span

    def to_json(self) -> dict:
        return {"optimiser": self.optimiser, "iterations": self.iterations,
                "costs": {k: round(v, 6) for k, v in self.costs.items()},
                "min_clearance": None if self.min_clearance is None else round(self.min_clearance, 5)}


HELD = -2           # the pair's first member when it is the held object
SELF = -100         # a self-collision pair's second member: SELF - the other link
DISTANCES = ("spheres", "exact")
FLOOR_RAMP = 0.5        # the share of the path at each end over which the floor rises from the end's clearance
CLEARANCE_SLACK = 1e-4  # m: an end's own clearance, as measured, less this is what its floor starts at


class CostModel:
    """The costs of trajectories between `start` and `goal` in the world as it is now (what is
    held, where the objects stand): the caller keeps the world so while the model is used."""

    def __init__(self, world, free, start: Sequence[float], goal: Sequence[float], waypoints: int = 32,
                 margin: float = 0.03, lookahead: float = 0.05, weights: CostWeights = CostWeights(),
                 resolution: float = paths.DEFAULT_RESOLUTION, floor: float = 0.01):
        self.world, self.free = world, free
        self.floor = min(floor, margin)
        self._end_clearance = None
        self.start, self.goal = np.asarray(start, float), np.asarray(goal, float)
        self.n, self.dof = waypoints, len(start)
        self.margin, self.lookahead, self.weights, self.resolution = margin, lookahead, weights, resolution
        self.lower = np.array(world.lower)
        self.upper = np.array(world.upper)
        self._smoothness_matrices()
        self._distance_setup()

    # ----------------------------------------------------------------------- trajectories

    def full(self, x: np.ndarray) -> np.ndarray:
        return np.vstack([self.start, x, self.goal])

    def line(self) -> np.ndarray:
        u = np.linspace(0.0, 1.0, self.n + 2)[1:-1, None]
        return self.start + u * (self.goal - self.start)

    def resample(self, path: Sequence[Sequence[float]]) -> np.ndarray:
        """N waypoints equally spaced along a polyline (by joint-space length)."""
        pts = np.asarray(path, float)
        lengths = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]
        if lengths[-1] <= 0:
            return self.line()
        targets = np.linspace(0.0, lengths[-1], self.n + 2)[1:-1]
        return np.column_stack([np.interp(targets, lengths, pts[:, j]) for j in range(self.dof)])

    def as_path(self, x: np.ndarray) -> tuple[tuple[float, ...], ...]:
        rows = [tuple(float(v) for v in q) for q in self.full(x)]
        rows[0], rows[-1] = tuple(float(v) for v in self.start), tuple(float(v) for v in self.goal)
        return tuple(rows)

    # ----------------------------------------------------------------------- smoothness

    def _smoothness_matrices(self):
        """A, and B with x'Ax/2 + (B x) . ends the part of the cost that depends on x."""
        n, steps = self.n, self.n + 1
        w = self.weights
        # velocity rows: q[i+1] - q[i] for i = 0..N over the full trajectory (N + 2 points)
        vel = np.zeros((n + 1, n + 2))
        for i in range(n + 1):
            vel[i, i], vel[i, i + 1] = -1.0, 1.0
        acc = np.zeros((n, n + 2))
        for i in range(n):
            acc[i, i], acc[i, i + 1], acc[i, i + 2] = 1.0, -2.0, 1.0
        # unit time: velocity = diff * steps, acceleration = diff2 * steps^2; the sum is a
        # Riemann sum of the integral, so each square is weighted by the step 1 / steps
        full = w.velocity * steps * vel.T @ vel + w.acceleration * steps ** 3 * acc.T @ acc
        self.A = full[1:-1, 1:-1]
        self._a_ends = full[1:-1, [0, -1]]           # couples x to the fixed ends
        self._a_const = full[np.ix_([0, -1], [0, -1])]
        self.A_inv = np.linalg.inv(self.A)
        self._ends = np.vstack([self.start, self.goal])
        self.b = self._a_ends @ self._ends            # (N, d): the linear term

    def smoothness(self, x: np.ndarray) -> float:
        e = self._ends
        return float(0.5 * np.sum(x * (self.A @ x)) + np.sum(x * self.b) + 0.5 * np.sum(e * (self._a_const @ e)))

    def smoothness_gradient(self, x: np.ndarray) -> np.ndarray:
        return self.A @ x + self.b

    def smoothness_per_waypoint(self, x: np.ndarray) -> np.ndarray:
        """Each waypoint's squared acceleration and its outgoing squared velocity (STOMP's state
        cost): x (..., N, d) gives (..., N)."""
        ends = np.broadcast_to(self._ends.reshape(2, *[1] * (x.ndim - 1), self.dof), (2, *x.shape[:-2], 1, self.dof))
        q = np.concatenate([ends[0], x, ends[1]], axis=-2)
        steps = self.n + 1
        acc = (q[..., :-2, :] - 2 * q[..., 1:-1, :] + q[..., 2:, :]) * steps ** 2
        vel = (q[..., 2:, :] - q[..., 1:-1, :]) * steps
        w = self.weights
        return (w.acceleration * np.sum(acc * acc, axis=-1) + w.velocity * np.sum(vel * vel, axis=-1)) / steps

    # ----------------------------------------------------------------------- joint limits

    def limits(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        over = np.maximum(x - self.upper, 0.0) - np.maximum(self.lower - x, 0.0)
        return float(self.weights.limits * np.sum(over * over)), 2 * self.weights.limits * over

    def clip(self, x: np.ndarray) -> np.ndarray:
        return np.clip(x, self.lower, self.upper)

    # ----------------------------------------------------------------------- distances

    def _distance_setup(self):
        w = self.world
        p, rid, cid = w.p, w.robot_id, w.client
        self._p, self._rid, self._cid = p, rid, cid
        first_moving = {link for link, root in w.rigid_part.items()
                        if root >= 0 and w.parent_link.get(root) is not None and w.rigid_part[w.parent_link[root]] == -1}
        self._moving = frozenset(link for link, root in w.rigid_part.items() if root != -1)
        held = w.body_ids[w.attachment.body] if w.attachment is not None else None
        self._held = held
        self._offset = w.attachment.object_in_link if w.attachment is not None else None
        fixed = {w.body_ids[b.name] for b in w.scene.fixed}
        self._obstacles = []
        for name, bid in w.body_ids.items():
            if bid in (rid, held):
                continue
            position = w.pose(name).position
            if abs(position[2]) > PARKING / 2:        # parked out of the query (world.placed)
                continue
            skip = first_moving if bid in fixed else frozenset()
            self._obstacles.append((bid, skip))
        # calculateJacobian wants every moving joint's position; the planning joints' columns are kept
        moving = [j for j in sorted(w.link_names) if j >= 0 and w.joint_info_raw(j)[2] != p.JOINT_FIXED]
        self._dof_joints = moving
        self._columns = [moving.index(j) for j in w.joint_indices]
        self.self_pairs: set[tuple[int, int]] = set()
        self.queries = 0
        self._near: dict = {}          # slot -> the (link, body) pairs its last full query found near
        self.distance = "exact"
        self._spheres = None
        self._verdict = None           # (the last path checked, as bytes; the checker's verdict)

    def use_distance(self, kind: str):
        """Measure the optimisers' obstacle costs exactly (pybullet's closest points) or on the
        spheres fitted to the arm (spheres.py), built now from the world as it is."""
        if kind not in DISTANCES:
            raise ValueError(f"distance {kind!r}: one of {', '.join(DISTANCES)}")
        self.distance = kind
        if kind == "spheres" and self._spheres is None:
            from .spheres import SphereModel
            self._spheres = SphereModel(self.world, self._obstacles, self._held, self._offset)

    def _set(self, q: Sequence[float]):
        p, rid, cid = self._p, self._rid, self._cid
        p.resetJointStatesMultiDof(rid, self.world.joint_indices, [(float(v),) for v in q], physicsClientId=cid)
        if self._held is not None:
            s = p.getLinkState(rid, self.world.ee_link, computeForwardKinematics=1, physicsClientId=cid)
            pos, orn = p.multiplyTransforms(s[4], s[5], self._offset.position, self._offset.orientation)
            p.resetBasePositionAndOrientation(self._held, pos, orn, physicsClientId=cid)

    def contacts(self, q: Sequence[float], gradients: bool = True, reach: float | None = None,
                 slot=None, refresh: bool = True) -> list[Contact]:
        """Every (link, obstacle) pair closer than `reach` (default margin + look-ahead) at q, its
        nearest points only; the world's arm is left at q. With a `slot` and `refresh` False, only
        the pairs that slot's last full query found near are asked (see the module's note), and
        where there were none nothing is asked and the arm is not moved."""
        p, rid, cid = self._p, self._rid, self._cid
        near_reach = self.margin + self.lookahead
        reach = near_reach if reach is None else reach
        pairs = None if refresh or slot is None else self._near.get(slot)
        if pairs is not None and not pairs and not self.self_pairs:
            return []                  # nothing was near this slot: no query at all
        self.queries += 1
        self._set(q)
        nearest: dict[tuple[int, int], tuple] = {}

        def keep(key, c):
            if key not in nearest or c[8] < nearest[key][8]:
                nearest[key] = c

        if pairs is None:
            asked = max(reach, near_reach) if slot is not None else reach
            for bid, skip in self._obstacles:
                for c in p.getClosestPoints(rid, bid, asked, physicsClientId=cid):
                    link = c[3]
                    if link in self._moving and link not in skip:
                        keep((link, bid), c)
                if self._held is not None:
                    for c in p.getClosestPoints(self._held, bid, asked, physicsClientId=cid):
                        keep((HELD, bid), c)
            if slot is not None:
                self._near[slot] = frozenset(key for key, c in nearest.items() if c[8] < near_reach)
                nearest = {key: c for key, c in nearest.items() if c[8] < reach}
        else:
            for link, bid in pairs:
                if link == HELD:
                    found = p.getClosestPoints(self._held, bid, reach, physicsClientId=cid)
                else:
                    found = p.getClosestPoints(rid, bid, reach, linkIndexA=link, physicsClientId=cid)
                for c in found:
                    keep((link, bid), c)
        for a, b in self.self_pairs:
            for c in p.getClosestPoints(rid, rid, reach, linkIndexA=a, linkIndexB=b, physicsClientId=cid):
                keep((a, SELF - b), c)
        if not gradients:
            return [Contact(c[8], None, key) for key, c in nearest.items()]
        joint_values = None
        out = []
        for key, c in nearest.items():
            if joint_values is None:
                joint_values = [s[0] for s in p.getJointStates(rid, self._dof_joints, physicsClientId=cid)]
            link = self.world.ee_link if key[0] == HELD else key[0]
            gradient = self._gradient(link, c[5], c[7], joint_values)
            if key[1] <= SELF:                  # both ends move: the other link's point moves against the normal
                gradient = gradient - self._gradient(SELF - key[1], c[6], c[7], joint_values)
            out.append(Contact(c[8], gradient, key))
        return out

    def _gradient(self, link: int, point, normal_on_b, joint_values) -> np.ndarray:
        """d distance / d q: the normal (from the obstacle to the link) through the point's Jacobian."""
        p, rid, cid = self._p, self._rid, self._cid
        if link not in self._moving:
            return np.zeros(self.dof)
        s = p.getLinkState(rid, link, computeForwardKinematics=1, physicsClientId=cid)
        inv_pos, inv_orn = p.invertTransform(s[0], s[1])     # calculateJacobian's frame: the link's centre of mass
        local, _ = p.multiplyTransforms(inv_pos, inv_orn, point, (0, 0, 0, 1))
        zeros = [0.0] * len(joint_values)
        linear, _ = p.calculateJacobian(rid, link, list(local), joint_values, zeros, zeros, physicsClientId=cid)
        jac = np.asarray(linear)[:, self._columns]
        return np.asarray(normal_on_b) @ jac

    # ----------------------------------------------------------------------- obstacle cost

    def hinge(self, d: float) -> tuple[float, float]:
        """CHOMP's smoothed hinge of a distance and its derivative: linear inside, quadratic in the margin."""
        eps = self.margin
        if d < 0.0:
            return eps / 2 - d, -1.0
        if d < eps:
            return (eps - d) ** 2 / (2 * eps), -(eps - d) / eps
        return 0.0, 0.0

    def hinges(self, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """`hinge` of every distance in an array: values and slopes."""
        eps = self.margin
        inside = np.maximum(eps - d, 0.0)
        return (np.where(d < 0.0, eps / 2 - d, inside * inside / (2 * eps)),
                np.where(d < 0.0, -1.0, -inside / eps))

    def obstacle_per_waypoint(self, x: np.ndarray, refresh: bool = True) -> np.ndarray:
        """Each waypoint's (unweighted) obstacle cost, without gradients (STOMP): x (..., N, d)
        gives (..., N)."""
        if self.distance == "spheres":
            return self.hinges(self._spheres.distances(x, self.self_pairs, reach=self.margin))[0].sum(axis=-1)
        if x.ndim > 2:
            return np.array([self.obstacle_per_waypoint(one, refresh) for one in x])
        return np.array([sum(self.hinge(c.distance)[0] for c in self.contacts(q, False, self.margin, i, refresh))
                         for i, q in enumerate(x)])

    def obstacle(self, x: np.ndarray, refresh: bool = True) -> tuple[float, np.ndarray]:
        """The weighted obstacle cost of the waypoints and its gradient (CHOMP)."""
        if self.distance == "spheres":
            d, g = self._spheres.distances(x, self.self_pairs, True, self.margin)
            values, slopes = self.hinges(d)
            return (self.weights.obstacle * float(values.sum()),
                    self.weights.obstacle * np.einsum("np,npd->nd", slopes, g))
        total, grad = 0.0, np.zeros_like(x)
        for i, q in enumerate(x):
            for c in self.contacts(q, True, self.margin, i, refresh):
                value, slope = self.hinge(c.distance)
                total += value
                grad[i] += slope * c.gradient
        return self.weights.obstacle * total, self.weights.obstacle * grad

    def hinge_terms(self, x: np.ndarray, step: float) -> list[tuple[int, float, float, Contact]]:
        """TrajOpt's collision terms, waypoints and between them: (segment i, u, distance, contact)
        for the nearest point of each pair on each segment full(x)[i] -> full(x)[i + 1], sampled
        at most `step` apart (u = where along it). Both segment ends carry the term, (1 - u) and u."""
        q = self.full(x)
        if self.distance == "spheres":
            return self._sphere_hinge_terms(q, step)
        terms = []
        for i in range(len(q) - 1):
            a, b = q[i], q[i + 1]
            samples = max(1, math.ceil(np.linalg.norm(b - a) / step))
            worst: dict[tuple[int, int], tuple[float, float, Contact]] = {}
            for k in range(samples):
                u = k / samples
                if i == 0 and k == 0:
                    continue                 # the fixed start: nothing to move
                for c in self.contacts(a + (b - a) * u):
                    if c.pair not in worst or c.distance < worst[c.pair][1]:
                        worst[c.pair] = (u, c.distance, c)
            terms.extend((i, u, d, c) for u, d, c in worst.values())
        return terms

    def _sphere_hinge_terms(self, q: np.ndarray, step: float) -> list[tuple[int, float, float, Contact]]:
        """hinge_terms on the spheres: every segment's samples measured in one call."""
        segment, along, configurations = segment_samples(q, step)
        reach = self.margin + self.lookahead
        d, g = self._spheres.distances(configurations, self.self_pairs, True, reach)
        keys = self._spheres.pairs(self.self_pairs)
        # per segment and pair the sample of the least distance (the samples run segment by segment)
        first = np.searchsorted(segment, np.unique(segment))
        least = np.minimum.reduceat(d, first, axis=0)                                  # (segments, P)
        hit = (d == least[np.searchsorted(first, np.arange(len(d)), side="right") - 1]) & (d < reach)
        terms, seen = [], set()
        for r, col in zip(*np.nonzero(hit)):
            if (segment[r], col) not in seen:       # ties: the first sample along the segment
                seen.add((segment[r], col))
                terms.append((int(segment[r]), float(along[r]), float(d[r, col]), Contact(float(d[r, col]), g[r, col], keys[col])))
        return terms

    # ----------------------------------------------------------------------- the floor

    def floors(self, t: np.ndarray) -> np.ndarray:
        """The clearance the path must keep at t in [0, 1] along it: `floor`, but near an end whose
        own clearance is less (a grasp, a placement) that clearance, rising to `floor` over the
        first (last) FLOOR_RAMP of the path: the path need not go where its end cannot, and may
        not dip below where its end stands."""
        if self._end_clearance is None:
            self._end_clearance = (self.min_clearance([self.start]), self.min_clearance([self.goal]))
        c0, c1 = (min(c, self.floor) - CLEARANCE_SLACK for c in self._end_clearance)
        t = np.asarray(t, float)
        rise = np.clip(t / FLOOR_RAMP, 0.0, 1.0), np.clip((1.0 - t) / FLOOR_RAMP, 0.0, 1.0)
        return np.minimum(c0 + (self.floor - c0) * rise[0], c1 + (self.floor - c1) * rise[1])

    def shortfalls(self, x: np.ndarray, step: float) -> list[tuple[int, float, float, Contact]]:
        """The obstacle contacts below the floor along the path, sampled at most `step` apart:
        (segment i, u, how far below, contact), the nearest of each pair per segment as in
        hinge_terms, pybullet's distances. The spheres screen the samples first: they stand out of
        the links but for gaps of UNCOVERED at most, so where they keep the floor plus that,
        pybullet keeps the floor."""
        q = self.full(x)
        segment, along, configurations = segment_samples(q, step)
        floors = self.floors((segment + along) / (len(q) - 1))
        if self._spheres is not None:
            screen = floors + UNCOVERED
            near = self._spheres.distances(configurations, (), False, self.floor + UNCOVERED).min(
                axis=-1, initial=np.inf) < screen
        else:
            near = np.ones(len(segment), bool)
        worst: dict[tuple[int, tuple[int, int]], tuple[float, float, Contact]] = {}
        for r in np.nonzero(near)[0]:
            for c in self.contacts(configurations[r], True, self.floor):
                below = floors[r] - c.distance
                key = (int(segment[r]), c.pair)
                if c.pair[1] > SELF and below > 0 and (key not in worst or below > worst[key][1]):
                    worst[key] = (float(along[r]), below, c)
        return [(i, u, below, c) for (i, _), (u, below, c) in worst.items()]

    # ----------------------------------------------------------------------- the whole

    def terms(self, x: np.ndarray) -> dict[str, float]:
        """The cost terms of a trajectory (the obstacle term weighted, without its gradient)."""
        obstacle = float(self.weights.obstacle * np.sum(self.obstacle_per_waypoint(x)))
        return {"smoothness": self.smoothness(x), "obstacle": obstacle, "limits": self.limits(x)[0]}

    def collision_free(self, x: np.ndarray) -> bool:
        """The checker's verdict on the whole path; a self-collision it finds is measured from now on.
        The last verdict is kept: an optimiser's own final check and solve()'s ask of the same path."""
        key = x.tobytes()
        if self._verdict is not None and self._verdict[0] == key:
            return self._verdict[1]
        free = self._collision_free(x)
        self._verdict = (key, free)
        return free

    def _collision_free(self, x: np.ndarray) -> bool:
        q = paths.first_collision(self.free, self.as_path(x), self.resolution)
        if q is None:
            return True
        p, rid, cid = self._p, self._rid, self._cid
        self._set(q)
        p.performCollisionDetection(physicsClientId=cid)
        for c in p.getContactPoints(rid, rid, physicsClientId=cid):
            if c[8] < -self.world.checker.tolerance:
                self.self_pairs.add((c[3], c[4]))
        return False

    def margin_clear(self, x: np.ndarray) -> bool:
        """pybullet finds no pair within the margin at any waypoint (what the exact obstacle term
        being 0 says), whichever distance the optimiser measures."""
        return not any(self.contacts(q, False, self.margin) for q in x)

    def min_clearance(self, path: Sequence[Sequence[float]]) -> float:
        """The smallest signed distance to an obstacle along the path at the resolution, capped at
    margin + look-ahead."""
        reach = self.margin + self.lookahead
        out = reach
        for q in paths.interpolate(path, self.resolution):
            for c in self.contacts(q, False, reach):
                if c.pair[1] > SELF:          # obstacles only: the arm's own links are not clearance
                    out = min(out, c.distance)
        return out

    def result(self, optimiser: str, x: np.ndarray | None, solved: bool, status: str, iterations: int,
               seconds: float, cpu_seconds: float = 0.0) -> Result:
        if x is None:
            return Result(optimiser, False, status, None, iterations, seconds=seconds, cpu_seconds=cpu_seconds)
        path = self.as_path(x)
        return Result(optimiser, solved, status, path, iterations, self.terms(x), self.min_clearance(path), seconds,
                      cpu_seconds)


def segment_samples(q: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points along each segment q[i] -> q[i + 1] at most `step` apart, the fixed start left out:
    their segment i, where along it (u in [0, 1)) and the configurations."""
    segment, along, configurations = [], [], []
    for i in range(len(q) - 1):
        a, b = q[i], q[i + 1]
        samples = max(1, math.ceil(np.linalg.norm(b - a) / step))
        for k in range(1 if i == 0 else 0, samples):
            segment.append(i), along.append(k / samples), configurations.append(a + (b - a) * (k / samples))
    return np.array(segment), np.array(along), np.array(configurations)


def summed_squared_acceleration(path: Sequence[Sequence[float]], samples: int = 64) -> float:
    """The benchmark's smoothness figure: the path resampled to `samples` points equally spaced in
    joint-space length, run in unit time, its squared acceleration summed (a Riemann sum)."""
    pts = np.asarray(path, float)
    if len(pts) < 2:
        return 0.0
    lengths = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]
    if lengths[-1] <= 0:
        return 0.0
    targets = np.linspace(0.0, lengths[-1], samples)
    q = np.column_stack([np.interp(targets, lengths, pts[:, j]) for j in range(pts.shape[1])])
    steps = samples - 1
    acc = (q[:-2] - 2 * q[1:-1] + q[2:]) * steps ** 2
    return float(np.sum(acc * acc) / steps)
