"""Motion planners against trajectory optimisers on the robot examples' queries and a cluttered shelf.

    python benchmarks/bench_motion.py [--seeds N] [--shelf-seeds N] [--time-limit S]
                                      [--optimisers chomp,stomp,trajopt] [--shuffle SEED]

Queries:
* examples: each robot example (kitchen, blocked, clean-and-cook) is planned for every seed with
  the default planner, and every motion query that the straight segment could not answer is
  kept with the world as it was (the objects' poses, what the hand held);
* shelf: a Panda before a two-level shelf with 4 to 8 boxes on its boards (seed-dependent), the
  hand reaching into the compartments from the front; queries between those configurations and
  the start whose straight segment collides.

Methods, on every query: RRTConnect with shortcutting (the default planner); CHOMP, STOMP and
TrajOpt from the straight segment; the three as smoothers of that same RRTConnect path (their
time is RRTConnect's plus theirs, and the ratios also give theirs alone, "own time"; a smoother
that cannot free its result keeps the sampled path, which still counts as solved but not smoothed). Times are this process's CPU time (the machine's
cores are shared), the optimisers' without the reported figures they compute after solving.

Figures per method and query set: success rate, planning time (median, p95), joint-space path
length, summed squared acceleration (the path resampled to 64 points equally spaced in
joint-space length and run in unit time: costs.summed_squared_acceleration), the least
clearance, the share of queries keeping 1 cm of clearance (or the ends' own clearance where an
end is closer, since the ends are given), and the time-parameterised duration (the timing the
streams use: the shorter valid of trapezoid and TOPP-RA) with each timing's median. Then the
ratios to RRTConnect and issue 22's targets. Results also go to bench-results/motion.tsv.

OMPL's random generator runs on from one query to the next within a process, so every
RRTConnect path (the smoothers' start) depends on the queries planned before it; `--shuffle SEED`
measures the same queries in another order, which draws other paths: the smoothing ratios' spread.
"""
from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tampcli import streams  # noqa: E402
from tampcli.commands.stream_plan import configure_geometry  # noqa: E402
from tampcli.geometry import paths  # noqa: E402
from tampcli.geometry.ik import InverseKinematics  # noqa: E402
from tampcli.geometry.motion import MotionPlanner, MotionSettings  # noqa: E402
from tampcli.geometry.optimise import DESCRIPTIONS, make_optimiser  # noqa: E402
from tampcli.geometry.optimise.costs import CostModel, summed_squared_acceleration  # noqa: E402
from tampcli.geometry.poses import Pose  # noqa: E402
from tampcli.geometry.scene_file import parse_scene  # noqa: E402
from tampcli.geometry.trajectory import best_timing, time_optimal, timed  # noqa: E402
from tampcli.geometry.world import World  # noqa: E402
from bench_robot import EXAMPLES, percentile  # noqa: E402

OPTIMISERS = tuple(sorted(DESCRIPTIONS))
CLEARANCE = 0.01          # m: issue 22's clearance target
FORWARD = (0.0, 0.7071067811865476, 0.0, 0.7071067811865476)   # the tool's z along +x: into the shelf


@dataclass
class Query:
    family: str
    scene_text: str               # the scene file's text (a world is built per scene, not per query)
    snapshot: object              # world.Snapshot: the arm, the objects, what is held
    start: tuple
    goal: tuple


# --------------------------------------------------------------------------- the queries

def example_queries(example: str, seeds: int, time_limit: float) -> list[Query]:
    folder = ROOT / "examples" / example
    text = (folder / "scene.json").read_text()
    out = []
    for seed in range(seeds):
        task = streams.load_task(folder / "domain.pddl", folder / "problem.pddl")
        configure_geometry(task, {}, seed)
        geometry = task.code.module.GEOMETRY
        planner = geometry.planner
        plan = planner.plan

        def recording(q1, q2, resolution=None, *, plan=plan, world=geometry.world):
            free = world.checker.compile()
            with world.saved():
                needs_planning = free(q1) and free(q2) and not paths.segment_free(free, q1, q2)
            if needs_planning:
                out.append(Query(example, text, world.snapshot(), tuple(q1), tuple(q2)))
            return plan(q1, q2, resolution)

        planner.plan = recording          # this benchmark's own tap on the streams' queries
        try:
            streams.solve_task(task, seed=seed, time_limit=time_limit)
        finally:
            geometry.close()
    return out


def shelf_scene(seed: int) -> str:
    rng = random.Random(seed)
    fixed = [
        {"name": "pedestal", "box": [0.2, 0.2, 0.7], "pose": [0, 0, 0.35]},
        {"name": "cabinet", "box": [0.35, 0.9, 0.7], "pose": [0.62, 0, 0.35]},          # the bottom board's stand
        {"name": "back", "box": [0.02, 0.9, 0.62], "pose": [0.8, 0, 1.01]},
        {"name": "side-left", "box": [0.35, 0.02, 0.62], "pose": [0.62, 0.45, 1.01]},
        {"name": "side-right", "box": [0.35, 0.02, 0.62], "pose": [0.62, -0.45, 1.01]},
        {"name": "shelf", "box": [0.35, 0.9, 0.02], "pose": [0.62, 0, 1.0]},
        {"name": "top", "box": [0.35, 0.9, 0.02], "pose": [0.62, 0, 1.32]},
    ]
    for k in range(4 + seed % 5):
        level = rng.choice((0.7, 1.01))
        size = [rng.uniform(0.05, 0.09), rng.uniform(0.05, 0.12), rng.uniform(0.08, 0.2)]
        fixed.append({"name": f"box{k}", "box": size,
                      "pose": [rng.uniform(0.55, 0.75), rng.uniform(-0.38, 0.38), level + size[2] / 2]})
    return json.dumps({"version": 1, "name": f"shelf-{seed}",
                       "robot": {"urdf": "franka_panda/panda.urdf", "base": [0, 0, 0.7]}, "fixed": fixed})


def shelf_queries(seed: int, per_seed: int = 6) -> list[Query]:
    text = shelf_scene(seed)
    world = World(parse_scene(text, "shelf.json"))
    rng = random.Random(seed)
    try:
        ik = InverseKinematics(world)
        free = world.checker.compile()
        confs = [world.start_conf]
        for _ in range(60):
            if len(confs) >= 5:
                break
            target = Pose((rng.uniform(0.42, 0.55), rng.uniform(-0.3, 0.3), rng.choice((0.8, 0.88, 1.1, 1.18))), FORWARD)
            q = ik.solve(target, rng)
            if q is not None:
                confs.append(tuple(q))
        out = []
        pairs = [(a, b) for i, a in enumerate(confs) for b in confs[i + 1:]]
        rng.shuffle(pairs)
        with world.saved():
            for a, b in pairs:
                if len(out) >= per_seed:
                    break
                if free(a) and free(b) and not paths.segment_free(free, a, b):
                    out.append(Query("shelf", text, world.snapshot(), a, b))
        return out
    finally:
        world.close()


# --------------------------------------------------------------------------- the methods

def measure(world, query: Query, time_limit: float, seed: int, optimisers=OPTIMISERS) -> dict[str, dict]:
    """Every method on one query: name -> {solved, seconds, path}."""
    out = {}
    world.restore(query.snapshot)
    rrt = MotionPlanner(world, MotionSettings(planner="rrtconnect", time_limit=time_limit), seed=seed)
    begin = time.process_time()
    sampled = rrt.plan(query.start, query.goal)
    rrt_seconds = time.process_time() - begin
    out["rrtconnect"] = {"solved": sampled is not None, "seconds": rrt_seconds, "path": sampled}
    for name in optimisers:
        world.restore(query.snapshot)
        planner = MotionPlanner(world, MotionSettings(planner=name, time_limit=time_limit), seed=seed)
        begin = time.process_time()
        path = planner.plan(query.start, query.goal)
        out[name] = {"solved": path is not None, "seconds": time.process_time() - begin, "path": path}
        world.restore(query.snapshot)
        smoothed, seconds, changed = sampled, rrt_seconds, False
        if sampled is not None:
            with world.saved():
                free = world.checker.compile()
                model = CostModel(world, free, query.start, query.goal)
                optimiser = make_optimiser(name, seed)
                begin = time.process_time()
                optimiser.setup(model, model.resample(sampled))       # the sphere model is built here
                seconds += time.process_time() - begin
                result = optimiser.solve(time_limit)
                seconds += result.cpu_seconds
                if result.solved:
                    smoothed, changed = result.path, True
        out[f"rrtconnect+{name}"] = {"solved": sampled is not None, "seconds": seconds, "path": smoothed,
                                     "smoothed": changed, "own": seconds - rrt_seconds}
    add_figures(world, query, out)
    return out


def add_figures(world, query: Query, out: dict[str, dict]) -> None:
    """Each solved row's length, smoothness, clearance and durations, measured the same way."""
    world.restore(query.snapshot)
    with world.saved():
        free = world.checker.compile()
        model = CostModel(world, free, query.start, query.goal)
        ends = min(model.min_clearance([query.start]), model.min_clearance([query.goal]))
        for row in out.values():
            path = row["path"]
            if path is None:
                continue
            if row.pop("check", False):       # a peer's answer: tamp's checker has the last word
                row["solved"] = (row["solved"] and paths.first_collision(free, path) is None
                                 and all(world.within_limits(q, 1e-6) for q in path))
                if not row["solved"]:
                    continue
            row["length"] = paths.path_length(path)
            row["ssa"] = summed_squared_acceleration(path)
            row["clearance"] = model.min_clearance(path)
            row["clear_ok"] = row["clearance"] >= min(CLEARANCE, ends - 1e-4)
            chosen = best_timing(world, free, path, world.attachment)
            row["duration"], row["timing"] = chosen.duration, chosen.motion["timing"]
            row["trapezoid"] = timed(world, path).duration
            optimal = time_optimal(path, world.joint_names, [j.max_velocity for j in world.joints],
                                   [j.max_acceleration for j in world.joints]) if len(path) > 2 else None
            row["topp-ra"] = optimal.duration if optimal is not None else row["trapezoid"]


# --------------------------------------------------------------------------- Drake, a peer

def peer_query(world, query: Query) -> dict:
    """What a peer (peer_drake.py, peer_vamp.py) needs of a query: the robot, every obstacle where it stands, what is held."""
    from tampcli.geometry.scene import Box, Cylinder
    from tampcli.geometry.world import PARKING

    def shape(body) -> dict:
        if isinstance(body.shape, Box):
            return {"box": list(body.shape.size)}
        if isinstance(body.shape, Cylinder):
            return {"cylinder": {"radius": body.shape.radius, "height": body.shape.height}}
        raise ValueError(f"{body.name}: a mesh body, which the Drake peer does not rebuild")

    world.restore(query.snapshot)
    held = world.attachment
    bodies = []
    for body in world.scene.bodies:
        pose = world.pose(body.name)
        if (held is not None and body.name == held.body) or abs(pose.position[2]) > PARKING / 2:
            continue
        bodies.append({**shape(body), "pose": pose.to_json()})
    with world.saved():
        model = CostModel(world, world.checker.compile(), query.start, query.goal)
        ends = min(model.min_clearance([query.start]), model.min_clearance([query.goal]))
    robot = world.scene.robot
    out = {"min_distance": max(5e-4, min(CLEARANCE, ends - 1e-3)), "urdf": str(robot.urdf), "urdf_dir": str(Path(robot.urdf).parent), "base_link": world.link_names[-1],
           "base": robot.base.to_json(), "bodies": bodies, "joint_names": list(world.joint_names),
           "fixed_joints": dict(zip(robot.gripper.joints, robot.gripper.open)),
           "start": list(query.start), "goal": list(query.goal), "held": None}
    if held is not None:
        out["held"] = {**shape(world.scene.body(held.body)), "link": held.link, "pose": held.object_in_link.to_json(),
                       "start_pose": (world.link_pose(world.ee_link, query.start) * held.object_in_link).to_json()}
    return out


def run_peer(script: str, python: str, worlds: dict, queries: list[Query]) -> list[dict]:
    """A peer's answers to the queries: `python benchmarks/SCRIPT QUERIES.json RESULTS.json`, in a
    Python of its own (peer_drake.py, peer_vamp.py)."""
    import subprocess
    import tempfile
    with tempfile.TemporaryDirectory() as folder:
        asked, answered = Path(folder) / "queries.json", Path(folder) / "results.json"
        asked.write_text(json.dumps([peer_query(worlds[q.scene_text], q) for q in queries]))
        subprocess.run([python, str(ROOT / "benchmarks" / script), str(asked), str(answered)], check=True)
        return json.loads(answered.read_text())


# --------------------------------------------------------------------------- the report

def _p95(values):
    return percentile(values, 0.95) if values else float("nan")


def summarise(rows: list[dict]) -> dict:
    solved = [r for r in rows if r["solved"]]
    med = (lambda key: statistics.median(r[key] for r in solved) if solved else float("nan"))
    return {"queries": len(rows), "success": len(solved) / len(rows) if rows else float("nan"),
            "time_median": statistics.median(r["seconds"] for r in rows) if rows else float("nan"),
            "time_p95": _p95([r["seconds"] for r in rows]),
            "length": med("length"), "ssa": med("ssa"), "clearance": med("clearance"),
            "clearance_min": min((r["clearance"] for r in solved), default=float("nan")),
            "clear_ok": sum(r["clear_ok"] for r in solved) / len(solved) if solved else float("nan"),
            "duration": med("duration"), "trapezoid": med("trapezoid"), "topp-ra": med("topp-ra"),
            "topp_kept": sum(r["timing"] == "topp-ra" for r in solved) / len(solved) if solved else float("nan"),
            "smoothed": (sum(r.get("smoothed", False) for r in solved) / len(solved)) if solved else float("nan"),
            "own": statistics.median(r["own"] for r in rows) if rows and "own" in rows[0] else float("nan")}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20, help="seeds of each robot example")
    parser.add_argument("--shelf-seeds", type=int, default=10)
    parser.add_argument("--time-limit", type=float, default=2.0, help="seconds per query and method")
    parser.add_argument("--examples", default=",".join(EXAMPLES))
    parser.add_argument("--drake-python", default=None, metavar="PYTHON",
                        help="a Python with `drake` installed: run Drake's KinematicTrajectoryOptimization "
                             "(peer_drake.py) on the same queries")
    parser.add_argument("--vamp-python", default=None, metavar="PYTHON",
                        help="a Python with `vamp` (vamp-planner) installed: run VAMP's RRTConnect "
                             "(peer_vamp.py) on the same queries")
    parser.add_argument("--optimisers", default=",".join(OPTIMISERS),
                        help="the optimisers to run (comma-separated; RRTConnect always runs)")
    parser.add_argument("--shuffle", type=int, default=0, metavar="SEED",
                        help="measure the queries in an order shuffled by SEED (0: as listed)")
    args = parser.parse_args(argv)
    optimisers = tuple(n for n in OPTIMISERS if n in args.optimisers.split(","))
    unknown = set(args.optimisers.split(",")) - set(OPTIMISERS)
    if unknown:
        parser.error(f"--optimisers: no {', '.join(sorted(unknown))}; one of {', '.join(OPTIMISERS)}")

    queries: list[Query] = []
    for example in args.examples.split(","):
        if example:
            queries += example_queries(example, args.seeds, 60.0)
    for seed in range(args.shelf_seeds):
        queries += shelf_queries(seed)
    if args.shuffle:
        random.Random(args.shuffle).shuffle(queries)
    families = sorted({q.family for q in queries})
    print(f"{len(queries)} queries: " + ", ".join(f"{f} {sum(q.family == f for q in queries)}" for f in families))

    results: dict[tuple[str, str], list[dict]] = {}
    worlds: dict[str, World] = {}
    try:
        for k, query in enumerate(queries):
            world = worlds.get(query.scene_text)
            if world is None:
                world = worlds[query.scene_text] = World(parse_scene(query.scene_text, "scene.json"))
            for method, row in measure(world, query, args.time_limit, k, optimisers).items():
                results.setdefault((query.family, method), []).append(row)
        for peer, script, python in (("drake", "peer_drake.py", args.drake_python),
                                     ("vamp", "peer_vamp.py", args.vamp_python)):
            if not python:
                continue
            for query, answer in zip(queries, run_peer(script, python, worlds, queries)):
                row = {"solved": answer["solved"], "seconds": answer["seconds"],
                       "path": [tuple(q) for q in answer["path"]] if answer["path"] else None, "check": True}
                add_figures(worlds[query.scene_text], query, {peer: row})
                results.setdefault((query.family, peer), []).append(row)
    finally:
        for world in worlds.values():
            world.close()

    methods = ["rrtconnect", *optimisers, *(f"rrtconnect+{n}" for n in optimisers)]
    methods += [peer for peer, python in (("drake", args.drake_python), ("vamp", args.vamp_python)) if python]
    groups = [*(("examples" if f != "shelf" else f) for f in families)]
    table = []
    for group in dict.fromkeys(groups):
        for method in methods:
            rows = [r for (f, m), rs in results.items() if m == method and (f == group or (group == "examples" and f != "shelf")) for r in rs]
            table.append((group, method, summarise(rows)))
    header = ("set", "method", "queries", "success", "time med s", "time p95 s", "length rad", "sum acc^2",
              "clearance med m", "clearance min m", ">=1cm", "duration s", "trapezoid s", "topp-ra s", "topp-ra kept")
    print("\t".join(header))
    lines = []
    for group, method, s in table:
        cells = (group, method, s["queries"], f"{s['success']:.0%}", f"{s['time_median']:.3f}", f"{s['time_p95']:.3f}",
                 f"{s['length']:.2f}", f"{s['ssa']:.1f}", f"{s['clearance']:.3f}", f"{s['clearance_min']:.3f}",
                 f"{s['clear_ok']:.0%}", f"{s['duration']:.2f}", f"{s['trapezoid']:.2f}", f"{s['topp-ra']:.2f}",
                 f"{s['topp_kept']:.0%}")
        lines.append("\t".join(str(c) for c in cells))
        print(lines[-1])
    print("\nratios to rrtconnect (per set): sum acc^2 rrt / method, time method / rrt, duration method / rrt")
    met = True
    by = {(g, m): s for g, m, s in table}
    for group in dict.fromkeys(groups):
        base = by[(group, "rrtconnect")]
        for method in methods[1:]:
            s = by[(group, method)]
            print(f"  {group:9s} {method:20s} acc {base['ssa'] / s['ssa'] if s['ssa'] else float('inf'):7.1f}x  "
                  f"time {s['time_median'] / base['time_median']:6.2f}x  duration {s['duration'] / base['duration']:5.2f}x"
                  f"  smoothed {s['smoothed']:.0%}  own time med {s['own']:.3f} s" if "+" in method else
                  f"  {group:9s} {method:20s} acc {base['ssa'] / s['ssa'] if s['ssa'] else float('inf'):7.1f}x  "
                  f"time {s['time_median'] / base['time_median']:6.2f}x  duration {s['duration'] / base['duration']:5.2f}x")
    print("\ntargets (issue 22):")
    for group in dict.fromkeys(groups):
        base = by[(group, "rrtconnect")]
        for name in optimisers:
            s = by[(group, f"rrtconnect+{name}")]
            ok = (base["ssa"] / s["ssa"] >= 5 if s["ssa"] else True) and s["clear_ok"] >= 0.95 \
                and s["time_median"] <= 2 * base["time_median"]
            met &= ok
            print(f"  {group}: smoother {name}: acc {base['ssa'] / s['ssa'] if s['ssa'] else float('inf'):.1f}x (>= 5x), "
                  f">= 1 cm on {s['clear_ok']:.0%} (>= 95%), time {s['time_median'] / base['time_median']:.2f}x (<= 2x): "
                  f"{'met' if ok else 'MISSED'}")
        if group == "examples" and "trajopt" in optimisers:
            s = by[(group, "trajopt")]
            met &= s["success"] >= 0.9
            print(f"  examples: trajopt from the straight segment solves {s['success']:.0%} (>= 90%): "
                  f"{'met' if s['success'] >= 0.9 else 'MISSED'}")
    out = ROOT / "bench-results"
    out.mkdir(exist_ok=True)
    (out / "motion.tsv").write_text("\t".join(header) + "\n" + "\n".join(lines) + "\n")
    return 0 if met else 1


if __name__ == "__main__":
    sys.exit(main())
