"""Collision queries on a World: the hot validity check, named contacts, object-pose tests.

How it stays fast: pybullet's own filters do the pruning, so one performCollisionDetection plus
one getContactPoints answers "is this configuration free?" and the list it returns is empty
in the common case.

* Collision groups: the robot's links are ROBOT, fixed bodies and resting movables OBSTACLE,
  the held object HELD. Obstacles do not collide with obstacles (a cup resting on the table is
  never computed), everything else does.
* Robot pairs that cannot or always collide are switched off once: links joined by a fixed
  joint are one rigid part, a part never collides with its parent part, and pairs touching in
  every one of a few random configurations (overlapping meshes of a URDF) are ignored.
* The robot's base part and the fixed bodies are never checked against each other (it stands
  on them and neither moves).
* While an object is held, it does not collide with the hand's links (it is between the fingers).
* At the grasp configuration the hand touches the object it closes on (a suction face lies on
  it, fingers press on it): a check asked for one object (`touching`) ignores the hand's
  contacts with that object, and nothing else.

A contact counts when the bodies overlap by more than `tolerance` (1 mm): an object resting on a
surface touches it at depth 0 and is not a collision. The planner's check (`compile`) allows the
arm no overlap at all with a standing movable object: physics would push it.
"""
from __future__ import annotations

import itertools
import random
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from .poses import Pose, Vec3

ROBOT, OBSTACLE, HELD = 1, 2, 4
TOLERANCE = 1e-3
ALWAYS_SAMPLES = 32


@dataclass(frozen=True, slots=True)
class Contact:
    a: str                        # "table", or "robot/panda_link5" for a robot link
    b: str
    depth: float                  # how far they overlap (m, > 0)
    point: Vec3                   # on a, in the world frame

    def __str__(self) -> str:
        return f"{self.a} and {self.b} overlap by {self.depth * 1000:.1f} mm"


class CollisionChecker:
    def __init__(self, world, tolerance: float = TOLERANCE):
        self.world = world
        self.p = world.p
        self.tolerance = tolerance
        self.checks = 0            # configuration checks made through `conf_free` / `compile()` closures
        links = sorted(world.link_names)
        self._links = links
        p, cid, rid = self.p, world.client, world.robot_id
        for link in links:
            p.setCollisionFilterGroupMask(rid, link, ROBOT, ROBOT | OBSTACLE | HELD, physicsClientId=cid)
        robots = {arm.robot_id for arm in world.arms.values()}    # the others collide with this one as robots
        for bid in world.body_ids.values():
            if bid not in robots:
                self._set_group(bid, OBSTACLE, ROBOT | HELD)
        self.base_links = [link for link in links if world.rigid_part[link] == -1]
        self.disabled_self_pairs = self._disable_self_pairs() if world.robot.self_collision else frozenset()
        self._ignore_mount()

    # ----------------------------------------------------------------------- set-up

    def _set_group(self, body: int, group: int, mask: int):
        p, cid = self.p, self.world.client
        for link in range(-1, p.getNumJoints(body, physicsClientId=cid)):
            p.setCollisionFilterGroupMask(body, link, group, mask, physicsClientId=cid)

    def _disable_self_pairs(self) -> frozenset[tuple[int, int]]:
        w, p, cid, rid = self.world, self.p, self.world.client, self.world.robot_id
        part = w.rigid_part
        parent_part = {link: (part[w.parent_link[link]] if link >= 0 else None) for link in self._links}
        disabled = set()
        for a, b in itertools.combinations(self._links, 2):
            pa, pb = part[a], part[b]
            if pa == pb or parent_part[pa] == pb or parent_part[pb] == pa:
                disabled.add((a, b))
        always = None
        rng = random.Random(0)
        with w.saved():
            for _ in range(ALWAYS_SAMPLES):
                w.set_conf([rng.uniform(j.lower, j.upper) for j in w.joints])
                p.performCollisionDetection(physicsClientId=cid)
                touching = {tuple(sorted((c[3], c[4]))) for c in p.getContactPoints(rid, rid, physicsClientId=cid)
                            if c[8] < -self.tolerance}
                always = touching if always is None else always & touching
        disabled |= (always or set()) - disabled
        for a, b in disabled:
            p.setCollisionFilterPair(rid, rid, a, b, 0, physicsClientId=cid)
        return frozenset(disabled)

    def _ignore_mount(self):
        """The robot's base part never moves, so its contacts with fixed bodies (the table it is
        bolted to) say nothing about a motion: they are switched off."""
        w, p, cid, rid = self.world, self.p, self.world.client, self.world.robot_id
        base = self.base_links
        for body in w.scene.fixed:
            bid = w.body_ids[body.name]
            for other in range(-1, p.getNumJoints(bid, physicsClientId=cid)):
                for link in base:
                    p.setCollisionFilterPair(rid, bid, link, other, 0, physicsClientId=cid)

    def hold(self, body: int):
        """`body` is now in the hand: it collides with everything but the hand."""
        p, cid, rid = self.p, self.world.client, self.world.robot_id
        self._set_group(body, HELD, ROBOT | OBSTACLE)
        for link in self.world.hand_links:
            p.setCollisionFilterPair(body, rid, -1, link, 0, physicsClientId=cid)

    def release(self, body: int):
        p, cid, rid = self.p, self.world.client, self.world.robot_id
        w = self.world
        # in a handover both hands hold it a moment: held by the other, it is not an obstacle yet
        if not any(a.attachment is not None and w.body_ids[a.attachment.body] == body for a in w.others):
            self._set_group(body, OBSTACLE, ROBOT | HELD)
        for link in self.world.hand_links:
            p.setCollisionFilterPair(body, rid, -1, link, 1, physicsClientId=cid)

    # ----------------------------------------------------------------------- the hot check

    def compile(self, against: str | None = None, touching: str | None = None,
                clearance: float = 0.0) -> Callable[[Sequence[float]], bool]:
        """A validity check for the world as it is now (what is held, where things are).

        It sets the arm to q (moving the held object along), asks pybullet for contacts, and is
        True when none overlaps by more than the tolerance. Everything it needs is bound as a
        local, so a call does no attribute lookup: this is the motion planner's inner loop.
        It leaves the arm at q; callers that care wrap it in `world.saved()`.

        With `against` (a body's name) only that body's contacts count: the cfree
        trajectory/pose test, by the same contacts and the same rule as the whole check, so
        that a motion free of each object in turn is free of them all in `tamp validate`.
        With `touching`, the hand may touch that object (the grasp configuration, see the module).
        With `clearance` (m), a held object keeps at least that far from every standing object
        (from `against` only, when given): the motion planner's margin, which validation does not
        ask for (physics lags the planned motion, and a carried object grazing past a standing
        one knocks it over).
        """
        w, p = self.world, self.p
        cid, rid, joints = w.client, w.robot_id, list(w.joint_indices)
        reset, detect, contacts = p.resetJointStatesMultiDof, p.performCollisionDetection, p.getContactPoints
        limit = -self.tolerance
        counter = self
        held = w.body_ids[w.attachment.body] if w.attachment is not None else None
        offset = w.attachment.object_in_link if w.attachment is not None else None
        off_pos, off_orn = (offset.position, offset.orientation) if offset else (None, None)
        ee, link_state, compose, place = w.ee_link, p.getLinkState, p.multiplyTransforms, p.resetBasePositionAndOrientation
        closest = p.getClosestPoints
        # The arm may not overlap a standing object at all: an object pushed by a graze of less
        # than the tolerance moves in the physics replay (the tolerance is for resting contacts).
        loose, rejected = self._loose(), _rejected
        only = {} if against is None else {"bodyA": w.body_ids[against]}
        grip = self._grip(touching)
        kept_from = ()
        if clearance > 0.0 and held is not None:
            kept_from = tuple(loose) if against is None else tuple({w.body_ids[against]} & loose)

        def conf_free(q) -> bool:
            counter.checks += 1
            reset(rid, joints, [(v,) for v in q], physicsClientId=cid)
            if held is not None:        # the held object follows the end-effector link
                s = link_state(rid, ee, computeForwardKinematics=1, physicsClientId=cid)
                pos, orn = compose(s[4], s[5], off_pos, off_orn)
                place(held, pos, orn, physicsClientId=cid)
            detect(physicsClientId=cid)
            # pybullet keeps contact manifolds from one detection to the next: a point carried
            # over from the configuration checked before can report a stale depth, so a walk would
            # depend on its direction. A fresh closest-points query of that pair decides.
            for c in contacts(physicsClientId=cid, **only):
                if rejected(c, limit, rid, loose) and not (grip and _gripping(c, rid, *grip)) \
                        and any(rejected(f, limit, rid, loose) for f in
                                closest(c[1], c[2], 0.0, c[3], c[4], physicsClientId=cid)):
                    return False
            for body in kept_from:
                if closest(held, body, clearance, physicsClientId=cid):
                    return False
            return True
        return conf_free

    def conf_free(self, q: Sequence[float]) -> bool:
        """The compiled check once, the world left as it was."""
        with self.world.saved():
            return self.compile()(q)

    # ----------------------------------------------------------------------- diagnosis

    def name_of(self, body: int, link: int) -> str:
        """A body by name, a robot link as "<robot>/<link>"."""
        w = self.world
        name = w.names.get(body, str(body))
        arm = w.arms.get(name)
        return f"{name}/{arm.link_names[link]}" if arm is not None and arm.robot_id == body else name

    def _loose(self) -> frozenset[int]:
        """The standing movable objects: the arm may not overlap them at all (see `compile`)."""
        w = self.world
        held = w.body_ids[w.attachment.body] if w.attachment is not None else None
        return frozenset(w.body_ids[n] for n in w.movable) - {held}

    def _grip(self, touching: str | None) -> tuple[int, frozenset[int]] | None:
        """(the object the hand touches, the hand's links), for `_gripping`."""
        return None if touching is None else (self.world.body_ids[touching], self.world.hand_links)

    def contacts(self, q: Sequence[float] | None = None, touching: str | None = None) -> list[Contact]:
        """Every overlap `compile` rejects, named, at q (or now), deepest first: deeper than the
        tolerance, or between the arm and a standing object at any depth."""
        w, p, cid, rid = self.world, self.p, self.world.client, self.world.robot_id
        loose, grip = self._loose(), self._grip(touching)
        with w.saved():
            if q is not None:
                w.set_conf(q)
            p.performCollisionDetection(physicsClientId=cid)
            found = {}
            for c in p.getContactPoints(physicsClientId=cid):
                if _rejected(c, -self.tolerance, rid, loose) and not (grip and _gripping(c, rid, *grip)):
                    key = (self.name_of(c[1], c[3]), self.name_of(c[2], c[4]))
                    if key not in found or -c[8] > found[key].depth:
                        found[key] = Contact(key[0], key[1], -c[8], tuple(c[5]))
        return sorted(found.values(), key=lambda c: -c.depth)

    # ----------------------------------------------------------------------- object poses

    def overlap(self, a: str, b: str) -> float:
        """How deep two bodies overlap now (m; 0 when apart or only touching).

        A robot counts by its base part only, the one that never moves: an object placement
        must not go through an arm's mount, wherever the arm happens to be."""
        w, p = self.world, self.p
        ia, ib = w.body_ids[a], w.body_ids[b]
        robot = w.arms.get(a if a in w.arms else b)
        if robot is not None:
            other = ib if a in w.arms else ia
            points = [c for link in robot.checker.base_links for c in
                      p.getClosestPoints(other, robot.robot_id, 0.0, linkIndexB=link, physicsClientId=w.client)]
        else:
            points = p.getClosestPoints(ia, ib, 0.0, physicsClientId=w.client)
        return max((-c[8] for c in points), default=0.0)

    def object_free(self, name: str, others: Iterable[str] | None = None) -> bool:
        """Whether a body, where it is now, is clear of the others (default: every other body)."""
        others = [n for n in (others if others is not None else self.world.body_ids) if n != name]
        return all(self.overlap(name, other) <= self.tolerance for other in others)

    def pose_free(self, name: str, pose: Pose, others: Iterable[str] | None = None) -> bool:
        """Whether `name` at `pose` would be clear of the others where they are."""
        with self.world.saved():
            self.world.set_pose(name, pose)
            return self.object_free(name, others)

    def poses_free(self, a: str, pose_a: Pose, b: str, pose_b: Pose) -> bool:
        """cfree pose/pose: a at pose_a and b at pose_b do not overlap."""
        with self.world.saved():
            self.world.set_pose(a, pose_a)
            self.world.set_pose(b, pose_b)
            return self.overlap(a, b) <= self.tolerance


def _rejected(contact, limit: float, robot: int, loose: frozenset[int]) -> bool:
    """The one rule over a pybullet contact point: deeper than the tolerance (`limit` is its
    negative), or the arm into a standing object at any depth (see `CollisionChecker.compile`)."""
    depth = contact[8]
    if depth < limit:
        return True
    a, b = contact[1], contact[2]
    return depth < 0.0 and ((a == robot and b in loose) or (b == robot and a in loose))


def _gripping(contact, robot: int, body: int, hand: frozenset[int]) -> bool:
    """Whether a contact is between a link of the hand and `body`, the object it closes on."""
    a, b = contact[1], contact[2]
    return (a == robot and b == body and contact[3] in hand) or (b == robot and a == body and contact[4] in hand)
