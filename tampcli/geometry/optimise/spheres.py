"""Spheres fitted to the arm's links (and the held object): obstacle distances for many
configurations at once, in numpy, for the optimisers' costs (costs.py, `distance=spheres`).

* Fit, once per world and link: the link's collision vertices (pybullet's getMeshData, or the
  corners of its primitive shape) and points of its surface between them (pybullet's nearest
  points to a probe just outside), in the link frame, in k-means clusters, each covered by the
  sphere about its bounding box; without the surface points the spheres leave gaps between far
  vertices. The held object is fitted the same way from its scene shape and rides on the
  end-effector link. The links that never move (the base) are fitted in the world's frame, for
  self-collision pairs only.
* Forward kinematics: each link's frame is its parent's times a constant and its joint's motion;
  the constants are read off pybullet's link frames at the configuration the model is built in
  (so the joints that do not plan, the fingers, stay as they are then).
* Obstacles: boxes and cylinders by their analytic signed distance; a body loaded from a URDF by
  its links' axis-aligned bounding boxes. Self-collision pairs by sphere-sphere distances.
* Gradients: the distance's direction at the sphere's nearest point through the geometric
  Jacobian of the joints above it (z x (p - o) for a revolute joint, z for a prismatic one).

A pair's distance is the least over its spheres, as pybullet's closest points give one distance
per (link, body) pair. The model only steers: the exact check (CostModel.collision_free) decides.
"""
from __future__ import annotations

import math
import weakref

import numpy as np

from ..scene import Box, Cylinder

HELD = -2                    # as in costs.py: a pair's first member when it is the held object
SELF = -100
_FITS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()   # world -> {link: (centres, radii)}
SPHERES_PER_LINK = 6
KMEANS_ROUNDS = 10
UNCOVERED = 0.005            # m: how far a link's surface may stand out of its spheres (test_spheres.py holds them to it)
PROBES = 200                 # surface points per link asked of pybullet beside its vertices


def fit_spheres(points: np.ndarray, count: int = SPHERES_PER_LINK) -> tuple[np.ndarray, np.ndarray]:
    """`count` spheres (centres (k, 3), radii (k,)) covering the points: k-means clusters from the
    farthest-point seeds, each covered by the sphere about its bounding box."""
    points = np.unique(np.asarray(points, float), axis=0)
    count = min(count, len(points))
    seeds = [int(np.argmax(np.linalg.norm(points - points.mean(axis=0), axis=1)))]
    nearest = np.linalg.norm(points - points[seeds[0]], axis=1)
    for _ in range(count - 1):
        seeds.append(int(np.argmax(nearest)))
        nearest = np.minimum(nearest, np.linalg.norm(points - points[seeds[-1]], axis=1))
    centres = points[seeds].copy()
    for _ in range(KMEANS_ROUNDS + 1):
        label = np.argmin(np.linalg.norm(points[:, None] - centres[None], axis=2), axis=1)
        for j in range(count):
            member = points[label == j]
            if len(member):
                centres[j] = (member.min(axis=0) + member.max(axis=0)) / 2
    label = np.argmin(np.linalg.norm(points[:, None] - centres[None], axis=2), axis=1)
    radii = np.array([np.max(np.linalg.norm(points[label == j] - centres[j], axis=1), initial=0.0)
                      for j in range(count)])
    keep = radii > 0
    return centres[keep], radii[keep]


def _rotation(quaternion) -> np.ndarray:
    x, y, z, w = quaternion
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _box_points(half) -> np.ndarray:
    """A box's corners, edge midpoints and face centres (its half extents)."""
    grid = np.array([(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)], float)
    return grid[np.any(grid != 0, axis=1)] * np.asarray(half, float)


def _cylinder_points(radius: float, half_height: float, around: int = 16) -> np.ndarray:
    angles = np.linspace(0.0, 2 * math.pi, around, endpoint=False)
    ring = np.column_stack([radius * np.cos(angles), radius * np.sin(angles)])
    return np.vstack([np.column_stack([ring, np.full(around, z)]) for z in (-half_height, 0.0, half_height)])


def _shape_points(p, body: int, link: int, cid: int) -> np.ndarray | None:
    """A link's collision vertices in its centre-of-mass frame (where pybullet gives them)."""
    count, vertices = p.getMeshData(body, link, physicsClientId=cid)[:2]
    if count:
        return np.asarray(vertices, float)
    out = []
    for shape in p.getCollisionShapeData(body, link, physicsClientId=cid):
        kind, dims, position, orientation = shape[2], shape[3], shape[5], shape[6]
        if kind == p.GEOM_BOX:
            local = _box_points(np.asarray(dims) / 2)
        elif kind == p.GEOM_SPHERE:
            local = _box_points([dims[0]] * 3)
        elif kind in (p.GEOM_CYLINDER, p.GEOM_CAPSULE):
            local = _cylinder_points(dims[1], dims[0] / 2 + (dims[1] if kind == p.GEOM_CAPSULE else 0.0))
        else:
            continue
        out.append(local @ _rotation(orientation).T + np.asarray(position))
    return np.vstack(out) if out else None


def _surface(p, body: int, link: int, cid: int, vertices: np.ndarray, rng) -> np.ndarray:
    """Points on a link's surface between its vertices (world frame): pybullet's nearest points of
    the link to a small probe placed just outside random vertex pairs' midpoints."""
    centre = vertices.mean(axis=0)
    pairs = rng.integers(0, len(vertices), (PROBES, 2))
    middle = vertices[pairs].mean(axis=1)
    outward = middle - centre
    probes = middle + 0.02 * outward / np.maximum(np.linalg.norm(outward, axis=1, keepdims=True), 1e-9)
    shape = p.createCollisionShape(p.GEOM_SPHERE, radius=1e-3, physicsClientId=cid)
    probe = p.createMultiBody(0, shape, -1, probes[0].tolist(), physicsClientId=cid)
    out = []
    try:
        for position in probes:
            p.resetBasePositionAndOrientation(probe, position.tolist(), (0, 0, 0, 1), physicsClientId=cid)
            found = p.getClosestPoints(body, probe, 1.0, linkIndexA=link, physicsClientId=cid)
            if found:
                out.append(min(found, key=lambda c: c[8])[5])
    finally:
        p.removeBody(probe, physicsClientId=cid)
    return np.asarray(out, float).reshape(-1, 3)


def _link_fits(world) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Each link's spheres: a moving link's in its link frame, a link that never moves (the base)
    in the world's (cached per world: the robot does not change)."""
    fits = _FITS.get(world)
    if fits is not None:
        return fits
    p, rid, cid = world.p, world.robot_id, world.client
    fits = {}
    rng = np.random.default_rng(0)
    for link in sorted(world.link_names):
        points = _shape_points(p, rid, link, cid)
        if points is None or len(points) == 0:
            continue
        if link < 0:
            com = p.getBasePositionAndOrientation(rid, physicsClientId=cid)
            frame = ((0, 0, 0), (0, 0, 0, 1))
        else:
            s = p.getLinkState(rid, link, computeForwardKinematics=1, physicsClientId=cid)
            com, frame = s[:2], s[4:6]
        if world.rigid_part[link] == -1:
            frame = ((0, 0, 0), (0, 0, 0, 1))
        in_world = points @ _rotation(com[1]).T + np.asarray(com[0])
        in_world = np.vstack([in_world, _surface(p, rid, link, cid, in_world, rng)])
        fits[link] = fit_spheres((in_world - np.asarray(frame[0])) @ _rotation(frame[1]))
    _FITS[world] = fits
    return fits


def _body_points(world, name: str) -> np.ndarray:
    """A scene body's surface points in its base frame (a URDF body's by its bounding box)."""
    shape = world.scene.body(name).shape
    if isinstance(shape, Box):
        return _box_points(np.asarray(shape.size) / 2)
    if isinstance(shape, Cylinder):
        return _cylinder_points(shape.radius, shape.height / 2)
    p, cid, bid = world.p, world.client, world.body_ids[name]
    low, high = (np.asarray(v) for v in p.getAABB(bid, -1, physicsClientId=cid))
    for link in range(p.getNumJoints(bid, physicsClientId=cid)):
        a, b = p.getAABB(bid, link, physicsClientId=cid)
        low, high = np.minimum(low, a), np.maximum(high, b)
    pose = world.pose(name)
    corners = _box_points((high - low) / 2) + (low + high) / 2
    return (corners - np.asarray(pose.position)) @ _rotation(pose.orientation)


class SphereModel:
    """The arm's (and the held object's) spheres against one query's obstacles.

    `obstacles`: (body id, links skipped) as costs.CostModel keeps them; `self_pairs` the link
    pairs measured against each other (costs.py adds them as the final check finds them)."""

    def __init__(self, world, obstacles, held: int | None, held_offset):
        p, rid, cid = world.p, world.robot_id, world.client
        self.dof = len(world.joint_indices)
        self._kinematics(world)
        fits = _link_fits(world)
        # the members measured against obstacles first (moving links, the held object), each
        # one run of spheres; then the links that never move, for self-collision pairs only
        held_spheres = None
        if held is not None:
            c, r = fit_spheres(_body_points(world, world.names[held]))
            held_spheres = (c @ _rotation(held_offset.orientation).T + np.asarray(held_offset.position), r)
        runs = [(link, fit, self._order.index(link)) for link, fit in fits.items() if world.rigid_part[link] != -1]
        runs += [(HELD, held_spheres, self._order.index(world.ee_link))] if held_spheres is not None else []
        runs += [(link, fit, len(self._order)) for link, fit in fits.items() if world.rigid_part[link] == -1]
        members, centres, radii, frame = [], [], [], []
        self._link_spheres = {}
        for member, (c, r), index in runs:
            run = (len(centres), len(centres) + len(r))
            if member != HELD:
                self._link_spheres[member] = run
            if index < len(self._order):
                members.append((member, *run))
            centres.extend(c), radii.extend(r), frame.extend([index] * len(r))
        self.members = members
        self.centres, self.radii = np.array(centres), np.array(radii)
        self.sphere_link = np.array(frame)
        self._obstacles(world, obstacles)
        self._bounds()

    # ----------------------------------------------------------------------- kinematics

    def _kinematics(self, world):
        p, rid, cid = world.p, world.robot_id, world.client
        self._order = [link for link in sorted(world.link_names) if link >= 0 and world.rigid_part[link] != -1]
        planning = {j: k for k, j in enumerate(world.joint_indices)}
        q0 = [s[0] for s in p.getJointStates(rid, list(world.joint_indices), physicsClientId=cid)]
        states = p.getLinkStates(rid, self._order, computeForwardKinematics=1, physicsClientId=cid)
        frames = {link: (_rotation(s[5]), np.asarray(s[4], float)) for link, s in zip(self._order, states)}
        self._chain = []               # per link: (parent's position in _order or -1, C_R, C_t, joint k, axis, prismatic)
        self._joint_link = [0] * self.dof
        for i, link in enumerate(self._order):
            info = world.joint_info_raw(link)
            parent = world.parent_link[link]
            k = planning.get(link, -1)
            axis = np.asarray(info[13], float)
            prismatic = info[2] == p.JOINT_PRISMATIC
            rot, pos = frames[link]
            if k >= 0:                 # undo the joint's motion at q0: the constant is what precedes it
                m_rot, m_pos = self._motion(axis[None], np.array([q0[k]]), prismatic)
                rot = rot @ m_rot[0].T
                pos = pos - rot @ m_pos[0]
                self._joint_link[k] = i
            if parent in frames:
                p_rot, p_pos = frames[parent]
                c_rot, c_pos = p_rot.T @ rot, p_rot.T @ (pos - p_pos)
                self._chain.append((self._order.index(parent), c_rot, c_pos, k, axis, prismatic))
            else:                      # a parent that never moves: the constant is in the world frame
                self._chain.append((-1, rot, pos, k, axis, prismatic))
        # which planning joints move each link
        self._above = np.zeros((len(self._order) + 1, self.dof), bool)
        for i, (parent, _, _, k, _, _) in enumerate(self._chain):
            if parent >= 0:
                self._above[i] = self._above[parent]
            if k >= 0:
                self._above[i, k] = True
        self._prismatic = np.array([self._chain[self._joint_link[k]][5] for k in range(self.dof)], bool)
        # per link, what its frame takes from its parent's rotation R in one product
        # [C | C K | C K^2 | t]' R' (K its unit axis' cross matrix; a prismatic joint's column C a
        # in place of C K, no C K^2; a parent that never moves: the world's frame, R = I)
        self._products = []
        for _, c_rot, c_pos, k, axis, prismatic in self._chain:
            columns = [c_rot]
            if k >= 0:
                a = axis / np.linalg.norm(axis)
                cross = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
                columns += [(c_rot @ a)[:, None]] if prismatic else [c_rot @ cross, c_rot @ cross @ cross]
            self._products.append(np.ascontiguousarray(np.hstack([*columns, c_pos[:, None]]).T))
        axes = np.array([self._chain[i][4] for i in self._joint_link], float).reshape(-1, 3)
        self._axes = axes / np.linalg.norm(axes, axis=1, keepdims=True)     # each in its joint's link frame

    @staticmethod
    def _motion(axis: np.ndarray, value: np.ndarray, prismatic: bool):
        """A joint's motion for values (B,): rotations (B, 3, 3) and translations (B, 3)."""
        b = len(value)
        if prismatic:
            return np.broadcast_to(np.eye(3), (b, 3, 3)), value[:, None] * axis
        a = axis[0] / np.linalg.norm(axis[0])
        k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        s, c = np.sin(value)[:, None, None], np.cos(value)[:, None, None]
        return np.eye(3) + s * k + (1 - c) * (k @ k), np.zeros((b, 3))

    def frames(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every moving link's frame at each configuration, then the world's: rotations
        (B, L + 1, 3, 3), origins (B, L + 1, 3)."""
        q = np.asarray(q, float).reshape(-1, self.dof)
        b, n = len(q), len(self._order)
        # worked column-major, a link's R[b, r, c] at rot[link, c, 3 b + r]: each product with the
        # parent's rotation is one matrix product, and each sum runs over 3B contiguous numbers
        rot, pos = np.empty((n + 1, 3, 3 * b)), np.empty((n + 1, 3 * b))
        rot[n], pos[n] = np.tile(np.eye(3), (1, b)), 0.0      # the world's frame, for the links that never move
        sin, cos = np.repeat(np.sin(q).T, 3, axis=1), np.repeat(1.0 - np.cos(q).T, 3, axis=1)   # (d, 3B)
        for i, (parent, _, _, k, _, prismatic) in enumerate(self._chain):
            p = self._products[i] @ rot[parent]           # parent -1: the world's frame, the last
            pos[i] = p[-1] + pos[parent]
            if k < 0:
                rot[i] = p[:3]
            elif prismatic:
                rot[i] = p[:3]
                pos[i] += p[3] * np.repeat(q[:, k], 3)
            else:                                    # Rodrigues: R C (I + sin K + (1 - cos) K^2)
                rot[i] = p[:3] + sin[k] * p[3:6] + cos[k] * p[6:9]
        return rot.reshape(n + 1, 3, b, 3).transpose(2, 0, 3, 1), pos.reshape(n + 1, b, 3).transpose(1, 0, 2)

    # ----------------------------------------------------------------------- obstacles

    def _obstacles(self, world, obstacles):
        """The obstacles as primitives, in obstacle order: boxes (a URDF body's links' bounding
        boxes) and cylinders, each a rotation, a centre and its half extents (radius, half height)."""
        p, cid = world.p, world.client
        self.bodies = [bid for bid, _ in obstacles]
        self._skip = [skip for _, skip in obstacles]
        rotations, centres, halves, cylinder, owner = [], [], [], [], []
        for o, (bid, _) in enumerate(obstacles):
            name = world.names[bid]
            shape = world.scene.body(name).shape
            pose = world.pose(name)
            if isinstance(shape, (Box, Cylinder)):
                rotations.append(_rotation(pose.orientation))
                centres.append(np.asarray(pose.position, float))
                round_ = isinstance(shape, Cylinder)
                halves.append(np.array([shape.radius, shape.height / 2, 0.0]) if round_
                              else np.asarray(shape.size, float) / 2)
                cylinder.append(round_)
                owner.append(o)
                continue
            for link in range(-1, p.getNumJoints(bid, physicsClientId=cid)):
                low, high = (np.asarray(v, float) for v in p.getAABB(bid, link, physicsClientId=cid))
                rotations.append(np.eye(3)), centres.append((low + high) / 2), halves.append((high - low) / 2)
                cylinder.append(False), owner.append(o)
        self._rot = np.array(rotations).reshape(-1, 3, 3)
        self._centre, self._half = np.array(centres).reshape(-1, 3), np.array(halves).reshape(-1, 3)
        self._cylinder, self._owner = np.array(cylinder, bool), np.array(owner, int)
        self._first = np.searchsorted(self._owner, np.arange(len(self.bodies)))   # each obstacle's first primitive
        # each primitive's axis-aligned bounding box (centre, half extents), for the broad phase
        axis = self._rot[:, :, 2]                # a cylinder's axis in the world
        around = self._half[:, :1] * np.sqrt(np.maximum(1.0 - axis * axis, 0.0))
        self._box_half = np.where(self._cylinder[:, None], np.abs(axis) * self._half[:, 1:2] + around,
                                  np.einsum("kij,kj->ki", np.abs(self._rot), self._half))

    def _primitive_distances(self, points, rot, centre, half, cylinder, normals: bool = False):
        """Signed distances of points (..., 3) to primitives given by arrays that broadcast with
        them (rot (..., 3, 3), centre and half (..., 3), cylinder (...)), and with `normals` the
        direction of growing distance (..., 3) in the world frame. Component by component: numpy
        reduces a last axis of 3 far slower than it adds three arrays."""
        gap = [points[..., j] - centre[..., j] for j in range(3)]
        local = [gap[0] * rot[..., 0, i] + gap[1] * rot[..., 1, i] + gap[2] * rot[..., 2, i] for i in range(3)]
        rho = np.sqrt(local[0] ** 2 + local[1] ** 2)
        # a cylinder is a 2-d box in (distance from its axis, height)
        flat = [np.where(cylinder, rho, local[0]), np.where(cylinder, local[2], local[1]), local[2]]
        q = [np.abs(flat[i]) - half[..., i] for i in range(3)]
        q[2] = np.where(cylinder, -np.inf, q[2])
        parts = [np.maximum(v, 0.0) for v in q]
        outside = np.sqrt(parts[0] ** 2 + parts[1] ** 2 + parts[2] ** 2)
        distance = outside + np.minimum(np.maximum(np.maximum(q[0], q[1]), q[2]), 0.0)
        if not normals:
            return distance
        sign = [np.where(v < 0, -1.0, 1.0) for v in flat]
        largest = np.argmax(np.stack(q, axis=-1), axis=-1)
        is_out = outside > 0
        scale = 1.0 / np.maximum(outside, 1e-12)
        g = [np.where(is_out, parts[i] * scale, largest == i) * sign[i] for i in range(3)]
        radial = [local[i] / np.maximum(rho, 1e-12) for i in range(2)]
        g = [np.where(cylinder, radial[0] * g[0], g[0]), np.where(cylinder, radial[1] * g[0], g[1]),
             np.where(cylinder, g[1], g[2])]
        return np.stack([g[0] * rot[..., j, 0] + g[1] * rot[..., j, 1] + g[2] * rot[..., j, 2] for j in range(3)],
                        axis=-1)

    # ----------------------------------------------------------------------- pairs

    def pairs(self, self_pairs=()) -> list[tuple[int, int]]:
        """The pair keys, in the order `distances` gives them."""
        return [(self.members[m][0], self.bodies[o]) for m, o in zip(*self._pair_index())] + \
            [(a, SELF - b) for a, b in self._self_pairs(self_pairs)]

    def _pair_index(self):
        """The measured (member, obstacle) pairs as two index arrays (a member's skipped bodies left out)."""
        return self._pair_member, self._pair_obstacle

    def _self_pairs(self, self_pairs):
        return [(a, b) for a, b in sorted(self_pairs) if a in self._link_spheres and b in self._link_spheres]

    def _bounds(self):
        """Each member's bounding sphere (centre in its frame, radius) and its spheres padded to one
        length, for the broad phase of `distances`."""
        width = max(b - a for _, a, b in self.members)
        self._member_spheres = np.array([[min(a + i, b - 1) for i in range(width)] for _, a, b in self.members])
        self._member_frame = self.sphere_link[self._member_spheres[:, 0]]
        centres, radii = [], []
        for _, a, b in self.members:
            c = (self.centres[a:b].min(axis=0) + self.centres[a:b].max(axis=0)) / 2
            centres.append(c)
            radii.append(float(np.max(np.linalg.norm(self.centres[a:b] - c, axis=1) + self.radii[a:b])))
        self._member_centre, self._member_radius = np.array(centres), np.array(radii)
        self._allowed = np.array([[link == HELD or link not in skip for skip in self._skip] for link, _, _ in self.members],
                                 bool).reshape(len(self.members), len(self.bodies))
        self._pair_member, self._pair_obstacle = np.nonzero(self._allowed)
        self._column_of = np.full(self._allowed.shape, -1)             # (member, obstacle) -> its pair's column
        self._column_of[self._pair_member, self._pair_obstacle] = np.arange(len(self._pair_member))
        self._allowed_primitive = self._allowed[:, self._owner]                     # (M, K)

    def distances(self, q: np.ndarray, self_pairs=(), gradients: bool = False, reach: float = math.inf):
        """Signed distances of every pair (`pairs`) at configurations q (..., d): (..., P), inf
        where it is `reach` or more; with `gradients` also d distance / d q (..., P, d) where not.
        All configurations (a STOMP iteration's rollouts times waypoints) are measured together.

        Broad phase: a member's bounding sphere against each primitive's axis-aligned bounding
        box; only the (configuration, member, primitive) triples that may come within reach are
        measured sphere by sphere, and only their spheres are placed in the world."""
        q = np.asarray(q, float)
        lead = q.shape[:-1]
        flat = q.reshape(-1, self.dof)
        count = len(flat)
        rows_all = np.arange(count)
        rot, pos = self.frames(flat)
        member, obstacle = self._pair_index()
        pair_distances = np.full((count, len(member)), np.inf)
        chosen = None
        if len(self.bodies) and len(self.members):
            frame = self._member_frame
            hub = pos[:, frame] + np.einsum("bmij,mj->bmi", rot[:, frame], self._member_centre)     # (B, M, 3)
            hub = np.ascontiguousarray(hub.reshape(-1, 3).T)                                       # (3, B M)
            apart = 0.0
            for j in range(3):                       # the squared distance to each box, (K, B M)
                gap = np.maximum(np.abs(hub[j] - self._centre[:, j, None]) - self._box_half[:, j, None], 0.0)
                apart = apart + gap * gap
            k, b = np.nonzero(apart < np.tile((self._member_radius + reach) ** 2, count))
            b, m = np.divmod(b, len(self.members))
            keep = self._allowed_primitive[m, k]
            b, m, k = b[keep], m[keep], k[keep]
            o = self._owner[k]
            spheres = self._member_spheres[m]                                                       # (E, W)
            d = self._primitive_distances(self._placed(rot, pos, b[:, None], spheres), self._rot[k][:, None],
                                          self._centre[k][:, None], self._half[k][:, None],
                                          self._cylinder[k][:, None]) - self.radii[spheres]
            nearest = np.argmin(d, axis=1) if len(b) else np.zeros(0, int)
            d = d[np.arange(len(b)), nearest]
            d = np.where(d < reach, d, np.inf)
            np.minimum.at(pair_distances, (b, self._column_of[m, o]), d)
            chosen = (b, m, o, k, spheres[np.arange(len(b)), nearest], d)
        columns = [pair_distances]
        pairs = self._self_pairs(self_pairs)
        chosen_self = []
        for a_link, b_link in pairs:
            (a0, a1), (b0, b1) = self._link_spheres[a_link], self._link_spheres[b_link]
            gap = (self._placed(rot, pos, rows_all[:, None, None], np.arange(a0, a1)[:, None])
                   - self._placed(rot, pos, rows_all[:, None, None], np.arange(b0, b1)[None]))        # (B, Sa, Sb, 3)
            length = np.linalg.norm(gap, axis=-1)
            d = length - self.radii[a0:a1, None] - self.radii[None, b0:b1]
            i, j = np.unravel_index(np.argmin(d.reshape(count, -1), axis=1), d.shape[1:])
            best = d[rows_all, i, j]
            columns.append(np.where(best < reach, best, np.inf)[:, None])
            direction = gap[rows_all, i, j] / np.maximum(length[rows_all, i, j], 1e-12)[:, None]
            chosen_self.append((a0 + i, direction, b0 + j))
        out = np.concatenate(columns, axis=1)
        if not gradients:
            return out.reshape(*lead, -1)
        grad = np.zeros((count, out.shape[1], self.dof))
        if chosen is not None:
            b, m, o, k, sphere, d = chosen
            finite = np.isfinite(d)
            b, m, o, k, sphere, d = b[finite], m[finite], o[finite], k[finite], sphere[finite], d[finite]
            # per pair the entry of the least distance: written in falling order, the last one stays
            order = np.argsort(-d, kind="stable")
            column_of = self._column_of
            winner = np.full((count, len(member)), -1)
            winner[b[order], column_of[m[order], o[order]]] = order
            rows, cols = np.nonzero(winner >= 0)
            e = winner[rows, cols]
            direction = self._primitive_distances(self._placed(rot, pos, rows, sphere[e]), self._rot[k[e]], self._centre[k[e]],
                                                  self._half[k[e]], self._cylinder[k[e]], normals=True)
            grad[rows, cols] = self._through_jacobian(rot, pos, rows, sphere[e], direction)
        for n, (s1, direction, s2) in enumerate(chosen_self):
            col = len(member) + n
            active = np.nonzero(out[:, col] < reach)[0]
            if len(active):
                grad[active, col] = (self._through_jacobian(rot, pos, active, s1[active], direction[active])
                                     + self._through_jacobian(rot, pos, active, s2[active], -direction[active]))
        return out.reshape(*lead, -1), grad.reshape(*lead, out.shape[1], self.dof)

    def _placed(self, rot, pos, rows, spheres) -> np.ndarray:
        """The centres (..., 3) of spheres at configurations `rows` (index arrays that broadcast)."""
        frame = self.sphere_link[spheres]
        return pos[rows, frame] + np.einsum("...ij,...j->...i", rot[rows, frame], self.centres[spheres])

    def _through_jacobian(self, rot, pos, rows, spheres, direction) -> np.ndarray:
        """direction . d point / d q for the sphere's point nearest the obstacle (E, d)."""
        point = self._placed(rot, pos, rows, spheres) - self.radii[spheres, None] * direction          # (E, 3)
        z = np.einsum("ekij,kj->eki", rot[rows][:, self._joint_link], self._axes)       # (E, d, 3)
        o = pos[rows][:, self._joint_link]                                               # (E, d, 3)
        moving = np.where(self._prismatic[None, :, None], z, np.cross(z, point[:, None] - o))
        above = self._above[self.sphere_link[spheres]]                                   # (E, d)
        return np.einsum("ekj,ej->ek", moving, direction) * above
