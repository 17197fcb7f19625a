"""The rearrangement family: n boxes among k regions of a table, with fixed posts in the way.

    python examples/rearrange/generate.py N K SEED OUT          # n boxes, k regions, seeded
    python examples/rearrange/generate.py --stay M N K SEED OUT # the first m boxes' goal: where they stand
    python examples/rearrange/generate.py --two-obstacles OUT   # the target between two obstacles

writes OUT/scene.json and OUT/problem.pddl, with the robot domain of examples/kitchen and the
stream file beside this script (domain.pddl, stream.pddl, streams.py) next to them, so `tamp plan OUT/domain.pddl OUT/problem.pddl`
needs no other option. A Panda on a pedestal faces a table whose back half is cut into k
regions side by side; each box starts in one region and must end in another (the seed picks
which, and where in its region each box starts); k - 1 fixed posts stand at the front edge
between the regions. Every box may be put in every region: which placements matter is the
planner's to find. The same (n, k, seed) writes the same files. The problem does not say which
region a box starts in: the stream file's `supported` predicate decides it from the scene, so
with `--stay M` the first m boxes' goals (the region each stands in) hold from the start.

`--two-obstacles` is the blocked example made harder: the target box stands on the table with
an obstacle 8 mm from each of its broad faces, so no finger fits in on either side and both
obstacles must be moved before the target can go to the counter.
"""
from __future__ import annotations

import argparse
import json
import random
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROBOT_DOMAIN = HERE.parent / "kitchen"
STREAM_MODULE = '''"""The stream code of a generated rearrangement scene: tamp's pybullet/OMPL streams on scene.json."""
from tampcli.geometry.streams import GeometricStreams

GEOMETRY = GeometricStreams.next_to(__file__)
# the collision tests are cheap: decided as soon as their inputs are real, a skeleton only ever
# relies on pairs known to be free
STREAMS = GEOMETRY.streams(eager=("test-cfree-pose-pose", "test-cfree-approach-pose", "test-cfree-traj-pose"))
values = GEOMETRY.values
from_json = GEOMETRY.from_json
'''

ROBOT = {"urdf": "franka_panda/panda.urdf", "base": [0, 0, 0.7]}
PEDESTAL = {"name": "pedestal", "box": [0.2, 0.2, 0.7], "pose": [0, 0, 0.35], "color": [0.3, 0.3, 0.35]}
TABLE_X, TABLE_DEPTH, TABLE_WIDTH, TABLE_TOP = 0.5, 0.4, 0.9, 0.7
REGION_X, REGION_DEPTH = 0.56, 0.2          # the regions' centre line and depth along x (the table's back half)
# every box fits the gripper (7 cm) every way round, and is too flat for a side grasp (the Panda's
# side grasps of a 10 cm box at table height found no IK solution: each was a failed skeleton)
BOX = (0.04, 0.04, 0.05)
GAP = 0.025                                 # the least gap between two boxes' footprints at the start
POST_RADIUS, POST_HEIGHT = 0.015, 0.2
COLORS = ([0.9, 0.2, 0.2], [0.2, 0.4, 0.9], [0.2, 0.7, 0.3], [0.9, 0.7, 0.1],
          [0.6, 0.3, 0.8], [0.1, 0.7, 0.8], [0.9, 0.5, 0.2], [0.5, 0.5, 0.5])


def _region_rects(k: int) -> list[tuple[float, float, float, float]]:
    """(centre x, centre y, size x, size y) of each region, in world coordinates."""
    margin = 0.02
    width = (TABLE_WIDTH - 2 * margin) / k
    return [(REGION_X, -TABLE_WIDTH / 2 + margin + width * (i + 0.5), REGION_DEPTH, width - margin)
            for i in range(k)]


def _start_spot(rng: random.Random, rect, taken: list[tuple[float, float]]) -> tuple[float, float] | None:
    cx, cy, sx, sy = rect
    reach = BOX[0] / 2 * 2 ** 0.5            # the footprint's half diagonal: any turn stays inside
    for _ in range(200):
        x = rng.uniform(cx - sx / 2 + reach, cx + sx / 2 - reach)
        y = rng.uniform(cy - sy / 2 + reach, cy + sy / 2 - reach)
        if all(abs(x - a) > BOX[0] + GAP or abs(y - b) > BOX[1] + GAP for a, b in taken):
            return x, y
    return None


def rearrange(n: int, k: int, seed: int, stay: int = 0) -> tuple[dict, str]:
    """(scene, problem text) of n boxes among k regions, deterministic for (n, k, seed); the
    first `stay` boxes must end in the region they start in (the scene is the same whatever `stay`)."""
    if n < 1 or k < 2:
        raise ValueError("the family needs at least one box and two regions")
    if not 0 <= stay <= n:
        raise ValueError(f"--stay {stay}: between 0 and the number of boxes ({n})")
    rng = random.Random(f"rearrange-{n}-{k}-{seed}")
    rects = _region_rects(k)
    regions = [f"r{i + 1}" for i in range(k)]
    taken: dict[int, list] = {i: [] for i in range(k)}
    movable, goals = [], []
    for b in range(n):
        name = f"b{b + 1}"
        for _ in range(100):
            start = rng.randrange(k)
            spot = _start_spot(rng, rects[start], taken[start])
            if spot is not None:
                break
        else:
            raise ValueError(f"{n} boxes do not fit in {k} regions")
        taken[start].append(spot)
        goal = rng.choice([r for r in range(k) if r != start])
        yaw = rng.uniform(-45, 45)
        movable.append({"name": name, "box": list(BOX), "mass": 0.1, "color": COLORS[b % len(COLORS)],
                        "pose": {"xyz": [round(spot[0], 4), round(spot[1], 4), TABLE_TOP + BOX[2] / 2],
                                 "rpy_deg": [0, 0, round(yaw, 1)]}})
        goals.append((name, regions[start], regions[start if b < stay else goal]))
    posts = [{"name": f"post{i + 1}", "cylinder": {"radius": POST_RADIUS, "height": POST_HEIGHT},
              "pose": [TABLE_X - TABLE_DEPTH / 2 + 0.06, (rects[i][1] + rects[i + 1][1]) / 2,
                       TABLE_TOP + POST_HEIGHT / 2], "color": [0.4, 0.4, 0.4]}
             for i in range(k - 1)]
    scene = {
        "version": 1, "name": f"rearrange-n{n}-k{k}-s{seed}", "robot": ROBOT,
        "fixed": [PEDESTAL, {"name": "table", "box": [TABLE_DEPTH, TABLE_WIDTH, TABLE_TOP],
                             "pose": [TABLE_X, 0, TABLE_TOP / 2], "color": [0.6, 0.45, 0.3]}] + posts,
        "movable": movable,
        "surfaces": [{"name": "table"}],
        "regions": [{"name": r, "surface": "table", "center": [round(cx - TABLE_X, 4), round(cy, 4)],
                     "size": [round(sx, 4), round(sy, 4)]} for r, (cx, cy, sx, sy) in zip(regions, rects)],
    }
    init = ["(conf q0) (at-conf q0) (hand-empty) (can-move)"]
    for name, _, _ in goals:
        init.append(f"(graspable {name}) " + " ".join(f"(stackable {name} {r})" for r in regions))
        init.append(f"(pose {name} p0-{name}) (at-pose {name} p0-{name})")
    objects = [g[0] for g in goals] + regions + ["q0"] + [f"p0-{g[0]}" for g in goals]
    goal = " ".join(f"(on {name} {region})" for name, _, region in goals)
    return scene, _problem(scene["name"], objects, init, goal)


def two_obstacles() -> tuple[dict, str]:
    """The target with an obstacle 8 mm from each broad face; it must go to the counter."""
    target_x, gap = 0.5, 0.008
    target = (0.05, 0.09, 0.12)            # too wide along y for the fingers: held across x
    obstacle = (0.08, 0.05, 0.12)          # too deep along x: held across y
    offset = target[0] / 2 + gap + obstacle[0] / 2
    z = TABLE_TOP + 0.06
    scene = {
        "version": 1, "name": "two-obstacles", "robot": ROBOT,
        "fixed": [PEDESTAL,
                  {"name": "table", "box": [0.4, 0.7, TABLE_TOP], "pose": [0.5, -0.1, TABLE_TOP / 2],
                   "color": [0.6, 0.45, 0.3]},
                  {"name": "counter", "box": [0.25, 0.25, 0.75], "pose": [0.15, 0.45, 0.375],
                   "color": [0.8, 0.8, 0.8]}],
        "movable": [
            {"name": "target", "box": list(target), "mass": 0.2, "pose": [target_x, -0.1, z], "color": COLORS[1]},
            {"name": "front", "box": list(obstacle), "mass": 0.2, "pose": [round(target_x - offset, 4), -0.1, z],
             "color": COLORS[0]},
            {"name": "back", "box": list(obstacle), "mass": 0.2, "pose": [round(target_x + offset, 4), -0.1, z],
             "color": COLORS[3]}],
        "surfaces": [{"name": "table"}, {"name": "counter"}],
    }
    init = ["(conf q0) (at-conf q0) (hand-empty) (can-move)",
            "(graspable target) (graspable front) (graspable back)",
            "(stackable target counter) (stackable front table) (stackable back table)"]
    for name in ("target", "front", "back"):
        init.append(f"(pose {name} p0-{name}) (at-pose {name} p0-{name}) (supported {name} p0-{name} table)")
    objects = ["target", "front", "back", "table", "counter", "q0", "p0-target", "p0-front", "p0-back"]
    return scene, _problem("two-obstacles", objects, init, "(on target counter)")


def _problem(name: str, objects: list[str], init: list[str], goal: str) -> str:
    lines = [f"; generated by examples/rearrange/generate.py: {name}",
             f"(define (problem {name})", "  (:domain robot-pick-place)",
             f"  (:objects {' '.join(objects)})", "  (:init"]
    lines += [f"    {line}" for line in init] + ["    (= (total-cost) 0))",
                                                 f"  (:goal (and {goal}))", "  (:metric minimize (total-cost)))"]
    return "\n".join(lines) + "\n"


def write(folder: str | Path, scene: dict, problem: str) -> Path:
    """The scene, the problem and the robot domain's files in `folder`; the folder."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "scene.json").write_text(json.dumps(scene, indent=1) + "\n")
    (folder / "problem.pddl").write_text(problem)
    shutil.copyfile(ROBOT_DOMAIN / "domain.pddl", folder / "domain.pddl")
    shutil.copyfile(HERE / "stream.pddl", folder / "stream.pddl")
    (folder / "streams.py").write_text(STREAM_MODULE)
    return folder


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--two-obstacles", action="store_true", help="the target between two obstacles")
    parser.add_argument("--stay", type=int, default=0, metavar="M",
                        help="the first M boxes must end in the region they start in")
    parser.add_argument("numbers", nargs="*", type=int, help="N K SEED")
    parser.add_argument("out")
    args = parser.parse_args(argv)
    if args.two_obstacles:
        scene, problem = two_obstacles()
    elif len(args.numbers) == 3:
        scene, problem = rearrange(*args.numbers, stay=args.stay)
    else:
        parser.error("give N K SEED, or --two-obstacles")
    print(write(args.out, scene, problem))
    return 0


if __name__ == "__main__":
    sys.exit(main())
