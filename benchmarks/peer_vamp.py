"""VAMP's RRTConnect (vector-accelerated, the speed reference for sampling-based motion) on
bench_motion.py's queries: a benchmark peer only.

    VAMP_PYTHON benchmarks/peer_vamp.py QUERIES.json RESULTS.json

Run with a Python that has `vamp` (the `vamp-planner` package; its build fetches C++ sources over
the network, docs/motion.md says how to build it without: tamp never depends on it). It takes the
queries peer_drake.py takes. VAMP plans the Panda only, on its own sphere model of the arm, in the
robot's base frame: each box becomes a VAMP cuboid (the one the base stands on cut 5 cm short) and each cylinder a capsule over its axis (a
little larger than the cylinder), all moved into the base frame; a held object becomes spheres
attached to VAMP's end-effector frame where the object sits at the query's start. Each answer is
VAMP's simplified path (its shortcutting and B-spline smoothing); bench_motion.py checks it with
tamp's own collision checker, so a path VAMP's model passes and tamp's exact one does not is a
failure.
"""
from __future__ import annotations

import math
import sys
import time

import numpy as np
from peer_io import answer_queries
import vamp

# VAMP's spheres of the Panda's base link reach 3 cm below the base: the box the base stands on is
# cut this much short under it, or every configuration would collide with it
MOUNT_CUT = 0.05


def _matrix(pose: dict) -> np.ndarray:
    x, y, z, w = pose["quat"]
    out = np.eye(4)
    out[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                   [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                   [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    out[:3, 3] = pose["xyz"]
    return out


def _euler_xyz(rotation: np.ndarray) -> list[float]:
    """VAMP's angles (rho, theta, phi): rotation = Rz(phi) Ry(theta) Rx(rho)."""
    theta = -math.asin(max(-1.0, min(1.0, rotation[2, 0])))
    return [math.atan2(rotation[2, 1], rotation[2, 2]), theta, math.atan2(rotation[1, 0], rotation[0, 0])]


def _add(env, body: dict, in_base: np.ndarray) -> None:
    centre = in_base[:3, 3].tolist()
    if "box" in body:
        half = [s / 2 for s in body["box"]]
        if _mount(half, in_base):
            half[2] -= MOUNT_CUT / 2
            centre[2] -= MOUNT_CUT / 2
        env.add_cuboid(vamp.Cuboid(centre, _euler_xyz(in_base[:3, :3]), half))
        return
    radius, height = body["cylinder"]["radius"], body["cylinder"]["height"]
    axis = in_base[:3, 2] * height / 2
    env.add_capsule(vamp.Cylinder((in_base[:3, 3] + axis).tolist(), (in_base[:3, 3] - axis).tolist(), radius))


def _mount(half: list[float], in_base: np.ndarray) -> bool:
    """An upright box whose top the base stands on (the arm's stand or table)."""
    x, y, z = in_base[:3, 3]
    upright = abs(in_base[2, 2]) > 0.999
    return upright and abs(z + half[2]) < 0.01 and abs(x) <= half[0] and abs(y) <= half[1]


def _held_spheres(held: dict) -> list:
    """Spheres covering the held object in its own frame: a grid along its two longer sides (or a
    cylinder's axis), each of the radius that reaches its corners across the short side."""
    if "box" in held:
        half = np.array(held["box"]) / 2
    else:
        r, h = held["cylinder"]["radius"], held["cylinder"]["height"]
        half = np.array([r, r, h / 2])
    short = int(np.argmin(half))
    step = max(float(half[short]), 0.01)
    axes = [np.linspace(-half[k] + step, half[k] - step, max(1, math.ceil(2 * half[k] / step)))
            if k != short and half[k] > step else np.array([0.0]) for k in range(3)]
    radius = math.sqrt(half[short] ** 2 + 2 * (step / 2) ** 2)
    return [vamp.Sphere([float(x), float(y), float(z)], radius) for x in axes[0] for y in axes[1] for z in axes[2]]


def solve(query: dict) -> dict:
    begin = time.process_time()
    if list(query["joint_names"]) != list(vamp.panda.joint_names()):
        return {"solved": False, "seconds": 0.0, "path": None, "error": "VAMP plans the Panda only"}
    base_inverse = np.linalg.inv(_matrix(query["base"]))
    env = vamp.Environment()
    for body in query["bodies"]:
        _add(env, body, base_inverse @ _matrix(body["pose"]))
    start, goal = [float(v) for v in query["start"]], [float(v) for v in query["goal"]]
    held = query.get("held")
    if held is not None:
        object_in_base = base_inverse @ _matrix(held["start_pose"])
        relative = np.linalg.inv(np.asarray(vamp.panda.eefk(start), dtype=float)) @ object_in_base
        attachment = vamp.Attachment(np.asfortranarray(relative, dtype=np.float32))
        attachment.add_spheres(_held_spheres(held))
        env.attach(attachment)
    if not vamp.panda.validate(start, env) or not vamp.panda.validate(goal, env):
        return {"solved": False, "seconds": time.process_time() - begin, "path": None,
                "error": "the start or the goal collides in VAMP's sphere model"}
    settings = vamp.RRTCSettings()
    settings.range = vamp.ROBOT_RRT_RANGES["panda"]
    rng = vamp.panda.halton()
    planned = vamp.panda.rrtc(start, goal, env, settings, rng)
    if not planned.solved:
        return {"solved": False, "seconds": time.process_time() - begin, "path": None, "error": "no path"}
    simple = vamp.panda.simplify(planned.path, env, vamp.SimplifySettings(), rng)
    seconds = time.process_time() - begin
    rows = simple.path.numpy().astype(float).tolist()
    rows[0], rows[-1] = list(query["start"]), list(query["goal"])
    return {"solved": True, "seconds": seconds, "path": rows,
            "vamp_ns": int(planned.nanoseconds) + int(simple.nanoseconds)}


def main() -> int:
    return answer_queries(solve)


if __name__ == "__main__":
    sys.exit(main())
