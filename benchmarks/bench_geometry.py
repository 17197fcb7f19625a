"""Benchmark the geometry layer: motion queries, collision checks, IK.

    python benchmarks/bench_geometry.py                 # 20 seeds
    python benchmarks/bench_geometry.py --seeds 5 --planner prm

Scenes: tests/geometry/scenes.py's Panda on a table with a box and a cup ("table"), and the same
with a thin wall between the two objects ("wall"), so that many queries need the planner.

* Motion queries, per scene: for each seed, the pre-grasp configurations of the objects' grasps
  (found by the inverse-kinematics stream, as a TAMP run finds them) and the start, then
  queries between them in random order. Reported: median and worst time of all queries, the
  share solved by the straight segment, the median of those OMPL had to solve. Target: median
  motion query under 20 ms.
* Collision checks per second: the compiled validity check on configurations along the
  planned paths and on random ones.
* Validity check against a bare pybullet query: `resetJointStatesMultiDof` +
  `performCollisionDetection` + `getContactPoints` on the same world and configurations,
  alternated in rounds (best round of each), empty-handed and holding. Target: <= 1.5x.
* IK: the share of (object, grasp) pairs reachable with a verified solution, its median time and
  the largest forward-kinematics error of the solutions.

Results go to stdout and, as TSV, to bench-results/geometry.tsv.
"""
from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "geometry"))

from scenes import panda_table

from tampcli.geometry import paths
from tampcli.geometry.motion import MotionSettings
from tampcli.geometry.poses import Pose
from tampcli.geometry.scene_file import parse_scene
from tampcli.geometry.streams import GeometricStreams, StreamSettings

RESULTS = ROOT / "bench-results"
OBJECTS = ("box", "cup")


def pregrasp_confs(geo: GeometricStreams, rng: random.Random, per_object: int = 4):
    """Pre-grasp configurations for each object's grasps, and IK statistics on the way."""
    w, v = geo.world, geo.values()
    confs, tried, times, errors = [w.start_conf], 0, [], []
    for obj in OBJECTS:
        grasps = [g for g, _ in zip(geo.sample_grasp(obj, rng=rng), range(per_object))]
        for grasp in grasps:
            tried += 1
            start = time.perf_counter()
            found = next(geo.inverse_kinematics(obj, v[f"p0-{obj}"], grasp, rng=rng))
            times.append(time.perf_counter() - start)
            if found:
                q, approach = found
                confs.append(q)
                errors.append(w.tool_pose(approach.grasp_conf).distance(grasp.tool_pose(v[f"p0-{obj}"]))[0])
    return confs, tried, times, errors


def motion_benchmark(scene_text: str, seeds: int, planner: str, queries_per_seed: int):
    geo = GeometricStreams(parse_scene(scene_text, "scene.json"),
                           StreamSettings(motion=MotionSettings(planner=planner, time_limit=2.0)))
    ik_tried = ik_found = 0
    ik_times, fk_errors, path_samples = [], [], []
    for seed in range(seeds):
        rng = random.Random(seed)
        confs, tried, times, errors = pregrasp_confs(geo, rng)
        ik_tried, ik_found = ik_tried + tried, ik_found + len(confs) - 1
        ik_times += times
        fk_errors += errors
        pairs = [(a, b) for a in confs for b in confs if a is not b]
        rng.shuffle(pairs)
        for a, b in pairs[:queries_per_seed]:
            path = geo.planner.plan(a, b)
            if path:
                path_samples += list(paths.interpolate(path))
    queries = geo.planner.queries
    return geo, queries, (ik_tried, ik_found, ik_times, fk_errors), path_samples


def checks_per_second(world, confs, rounds: int = 3) -> float:
    free = world.checker.compile()
    best = float("inf")
    with world.saved():
        for _ in range(rounds):
            start = time.perf_counter()
            for q in confs:
                free(q)
            best = min(best, time.perf_counter() - start)
    return len(confs) / best


def bare_query(world):
    p, cid, rid, joints = world.p, world.client, world.robot_id, list(world.joint_indices)
    reset, detect, contacts = p.resetJointStatesMultiDof, p.performCollisionDetection, p.getContactPoints

    def bare(q):
        reset(rid, joints, [(v,) for v in q], physicsClientId=cid)
        detect(physicsClientId=cid)
        return contacts(physicsClientId=cid)
    return bare


def overhead(world, confs, rounds: int = 7) -> float:
    """Best-round time of the validity check over best-round time of the bare pybullet query."""
    ours, bare = world.checker.compile(), bare_query(world)
    best = {"ours": float("inf"), "bare": float("inf")}
    with world.saved():
        for _ in range(rounds):
            for name, fn in (("bare", bare), ("ours", ours)):
                start = time.perf_counter()
                for q in confs:
                    fn(q)
                best[name] = min(best[name], time.perf_counter() - start)
    return best["ours"] / best["bare"]


def ms(seconds: float) -> str:
    return f"{seconds * 1000:.1f}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--planner", default="rrtconnect")
    parser.add_argument("--queries", type=int, default=10, help="motion queries per seed and scene")
    args = parser.parse_args(argv)

    rows = []
    worlds = {}
    for name, text in (("table", panda_table()), ("wall", panda_table(wall=True))):
        geo, queries, (tried, found, ik_times, fk_errors), samples = motion_benchmark(
            text, args.seeds, args.planner, args.queries)
        worlds[name] = (geo, samples)
        times = [q.seconds for q in queries]
        planned = [q.seconds for q in queries if q.planner != "direct"]
        direct = sum(q.planner == "direct" and q.solved for q in queries)
        solved = sum(q.solved for q in queries)
        rows += [
            (name, "motion queries", len(queries), ""),
            (name, "motion queries solved", solved, f"{solved / len(queries):.0%}"),
            (name, "solved by the straight segment", direct, f"{direct / len(queries):.0%}"),
            (name, "median motion query (ms)", ms(statistics.median(times)), "target < 20"),
            (name, "worst motion query (ms)", ms(max(times)), ""),
            (name, "median OMPL query (ms)", ms(statistics.median(planned)) if planned else "-", args.planner),
            (name, "checks per query (median)", statistics.median(q.checks for q in queries), ""),
            (name, "IK success rate", f"{found / tried:.0%}", f"{found}/{tried} (object, grasp) pairs"),
            (name, "median IK + approach (ms)", ms(statistics.median(ik_times)), ""),
            (name, "largest FK error of IK (mm)", f"{max(fk_errors) * 1000:.3f}", "target < 1"),
        ]

    geo, samples = worlds["wall"]
    w = geo.world
    rng = random.Random(0)
    random_confs = [tuple(rng.uniform(j.lower, j.upper) for j in w.joints) for _ in range(3000)]
    on_paths = samples[:: max(1, len(samples) // 3000)][:3000]
    rows += [
        ("wall", "collision checks/s (along paths)", f"{checks_per_second(w, on_paths):.0f}", ""),
        ("wall", "collision checks/s (random)", f"{checks_per_second(w, random_confs):.0f}", ""),
        ("wall", "validity check / bare pybullet", f"{overhead(w, on_paths):.2f}x", "target <= 1.5x"),
    ]
    hanging = Pose((0, 0, 0.05), (1, 0, 0, 0))
    with w.placed(attachment=w.attachment_for("box", hanging)):
        rows.append(("wall", "validity check holding / bare", f"{overhead(w, on_paths):.2f}x",
                     "the held object moved each check"))

    width = max(len(r[1]) for r in rows)
    print(f"geometry benchmark: {args.seeds} seeds, planner {args.planner}")
    for scene, what, value, note in rows:
        print(f"  {scene:6} {what:<{width}}  {value!s:>9}  {note}")
    RESULTS.mkdir(exist_ok=True)
    with open(RESULTS / "geometry.tsv", "w") as out:
        out.write("scene\tmeasure\tvalue\tnote\n")
        out.writelines(f"{s}\t{m}\t{v}\t{n}\n" for s, m, v, n in rows)
    for geo, _ in worlds.values():
        geo.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
