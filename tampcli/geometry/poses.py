"""Rigid transforms: a position and a unit quaternion (x, y, z, w), pybullet's and Foxglove's order.

Pure Python so that scenes, grasps and trajectories can be built and compared without a
physics client. `a * b` composes (b expressed in a's frame), as pybullet's multiplyTransforms.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]

IDENTITY_QUAT: Quat = (0.0, 0.0, 0.0, 1.0)


def quat_multiply(a: Quat, b: Quat) -> Quat:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def quat_conjugate(q: Quat) -> Quat:
    return (-q[0], -q[1], -q[2], q[3])


def quat_rotate(q: Quat, v: Vec3) -> Vec3:
    """v rotated by q (q v q*), written out to avoid building intermediate quaternions."""
    x, y, z, w = q
    vx, vy, vz = v
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (vx + w * tx + y * tz - z * ty,
            vy + w * ty + z * tx - x * tz,
            vz + w * tz + x * ty - y * tx)


def quat_normalize(q) -> Quat:
    n = math.sqrt(sum(c * c for c in q))
    if n == 0.0:
        raise ValueError("a zero quaternion is not a rotation")
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def quat_from_rpy(roll: float, pitch: float, yaw: float) -> Quat:
    """Fixed-axis roll (x), pitch (y), yaw (z): R = Rz(yaw) Ry(pitch) Rx(roll), as URDF and pybullet."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def quat_yaw(q: Quat) -> float:
    """The yaw of q (radians, -pi..pi): quat_from_rpy's third angle, the turn about z."""
    qx, qy, qz, qw = q
    return math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))


def quat_from_axis_angle(axis: Vec3, angle: float) -> Quat:
    n = math.sqrt(axis[0] ** 2 + axis[1] ** 2 + axis[2] ** 2)
    s = math.sin(angle / 2) / n
    return (axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2))


def quat_angle(a: Quat, b: Quat) -> float:
    """The rotation angle (radians, 0..pi) that takes a to b."""
    dot = abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3])
    return 2.0 * math.acos(min(1.0, dot))


@dataclass(frozen=True, slots=True)
class Pose:
    position: Vec3 = (0.0, 0.0, 0.0)
    orientation: Quat = IDENTITY_QUAT

    @staticmethod
    def of(position=(0.0, 0.0, 0.0), orientation=IDENTITY_QUAT) -> Pose:
        """From any sequences (pybullet returns tuples, JSON lists)."""
        return Pose(tuple(float(c) for c in position), quat_normalize(tuple(float(c) for c in orientation)))

    @staticmethod
    def from_rpy(position=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> Pose:
        return Pose(tuple(float(c) for c in position), quat_from_rpy(*rpy))

    @staticmethod
    def translation(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Pose:
        return Pose((float(x), float(y), float(z)))

    def __mul__(self, other: Pose) -> Pose:
        px, py, pz = quat_rotate(self.orientation, other.position)
        x, y, z = self.position
        return Pose((x + px, y + py, z + pz), quat_multiply(self.orientation, other.orientation))

    def inverse(self) -> Pose:
        inv = quat_conjugate(self.orientation)
        px, py, pz = quat_rotate(inv, self.position)
        return Pose((-px, -py, -pz), inv)

    def apply(self, point: Vec3) -> Vec3:
        """A point given in this pose's frame, in the parent frame."""
        px, py, pz = quat_rotate(self.orientation, point)
        return (self.position[0] + px, self.position[1] + py, self.position[2] + pz)

    def distance(self, other: Pose) -> tuple[float, float]:
        """(translation in metres, rotation in radians) between two poses."""
        return math.dist(self.position, other.position), quat_angle(self.orientation, other.orientation)

    def to_json(self) -> dict:
        return {"xyz": list(self.position), "quat": list(self.orientation)}

    @staticmethod
    def from_json(data: dict) -> Pose:
        return Pose.of(data["xyz"], data.get("quat", IDENTITY_QUAT))
