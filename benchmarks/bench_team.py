"""Two arms at once: the team planner on crossing queries, and examples/handover-direct over seeds.

    python benchmarks/bench_team.py [--seeds N] [--example] [--time-limit S]

Crossing queries (seed k): two Pandas 1.2 m apart over a table, the left hand sweeping across the
middle (y from +w to -w at x 0.6, w drawn from 0.25..0.35) while the right hand comes in along
y = 0 (x 0.85 -> e, e from 0.56..0.62). Per query: whether the two straight motions, each free
alone with the other arm at its start, collide made at once (`first_team_collision`); the team
planner's CPU time, its planner, waypoints and joint-space length; the motion's duration timed by
the trapezoid and by `TeamSpace.timed` given the check (TOPP-RA when shorter and free); and the cost of one
configuration check of the team space against one of an arm alone (the other standing).

With --example, examples/handover-direct is planned, validated and replayed with physics for each
seed through the command line (`tamp plan --seed k --time-limit S`): status, planning time, steps,
team motions, validate's verdict, the replay's verdict and the bar's end offset.
Everything is printed as a markdown table (docs/performance.md, session 14).
"""
from __future__ import annotations

import argparse
import json
import math
import random
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

SCENE = {
    "robots": [{"name": "left", "model": "panda", "base": [0, 0, 0.7]},
               {"name": "right", "model": "panda", "base": {"xyz": [1.2, 0, 0.7], "rpy_deg": [0, 0, 180]}}],
    "fixed": [{"name": "table", "box": [0.8, 0.6, 0.7], "pose": [0.6, 0, 0.35]}]}


def crossing(seeds: int, time_limit: float) -> None:
    from tampcli.geometry import paths
    from tampcli.geometry.ik import InverseKinematics
    from tampcli.geometry.poses import Pose, quat_from_rpy
    from tampcli.geometry.scene_file import parse_scene
    from tampcli.geometry.team import TeamChecker, TeamSpace, first_team_collision
    from tampcli.geometry.team_motion import TeamMotionPlanner
    from tampcli.geometry.world import World

    w = World(parse_scene(json.dumps(SCENE), "scene.json"))
    left, right = w.arm("left"), w.arm("right")
    space = TeamSpace([left, right])

    def reach(arm, x, y):
        return InverseKinematics(arm).solve(Pose((x, y, 1.0), quat_from_rpy(math.pi, 0, 0)), random.Random(0),
                                            collision_free=False)

    planner = TeamMotionPlanner(space, seed=0)
    print("| seed | straight at once | team planner | CPU s | waypoints | joint length (rad) | trapezoid s | timed s | "
          "team check µs | one-arm check µs |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for seed in range(seeds):
        rng = random.Random(seed)
        width, end = rng.uniform(0.25, 0.35), rng.uniform(0.56, 0.62)
        la, lb, ra, rb = reach(left, 0.6, width), reach(left, 0.6, -width), reach(right, 0.85, 0.0), reach(right, end, 0.0)
        start, goal = space.join([la, ra]), space.join([lb, rb])
        straight = first_team_collision(w, space.timed([start, goal]))
        with w.saved():
            checker = TeamChecker(space)
            free = checker.compile()
            planner.setup(free, start, goal)
            began = time.process_time()
            status = planner.solve(time_limit)
            spent = time.process_time() - began
            path = planner.path
            durations = "| |"
            if path is not None:
                trapezoid, best = space.timed(path), space.timed(path, free)
                durations = f"{trapezoid.duration:.2f} | {best.duration:.2f} ({best.motion['timing']}) |"
            samples = [tuple(rng.uniform(lo, hi) for lo, hi in zip(space.lower, space.upper)) for _ in range(300)]
            began = time.process_time()
            for q in samples:
                free(q)
            team_us = (time.process_time() - began) / len(samples) * 1e6
            one = left.checker.compile()
            began = time.process_time()
            for q in samples:
                one(q[:7])
            arm_us = (time.process_time() - began) / len(samples) * 1e6
        ok = status == "exact" and first_team_collision(w, space.timed(path)) is None
        print(f"| {seed} | {'collide' if straight else 'free'} | {planner.planner if ok else status} | {spent:.3f} | "
              f"{len(path) if path else '-'} | {paths.path_length(path) if path else float('nan'):.2f} | {durations} "
              f"{team_us:.0f} | {arm_us:.0f} |")
        planner.clear()
    w.close()


def example(seeds: int, time_limit: float) -> None:
    folder = ROOT / "examples" / "handover-direct"
    tamp = [sys.executable, "-m", "tampcli"]
    print("| seed | status | time s (planning, stream code) | steps | team motions | validate | replay | bar off (cm) |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(seeds):
            run = Path(tmp) / f"seed{seed}.mcap"
            planned = subprocess.run([*tamp, "plan", folder / "domain.pddl", folder / "problem.pddl", "--seed", str(seed),
                                      "--time-limit", str(time_limit), "-o", run], capture_output=True, text=True,
                                     cwd=ROOT)
            out = planned.stdout + planned.stderr     # the plan, then the statistics
            status = re.search(r"^status +(.+)$", out, re.M)
            times = re.search(r"^time +([0-9.]+) s \(planning ([0-9.]+) s, stream code ([0-9.]+) s\)", out, re.M)
            steps = len(re.findall(r"^\(", out, re.M))
            team = len(re.findall(r"^\(move-together ", out, re.M))
            if not run.exists():
                print(f"| {seed} | {status.group(1) if status else '?'} | | | | | | |")
                continue
            valid = subprocess.run([*tamp, "validate", run], capture_output=True, text=True, cwd=ROOT).returncode == 0
            replay = subprocess.run([*tamp, "replay", run, "--json"], capture_output=True, text=True, cwd=ROOT)
            report = json.loads(replay.stdout) if replay.stdout.strip().startswith("{") else {}
            sim = report.get("simulation", report)
            off = sim.get("objects", {}).get("bar", {}).get("offset")
            verdict = "works" if replay.returncode == 0 else "FAILED"
            print(f"| {seed} | {status.group(1)} | {times.group(1)} ({times.group(2)}, {times.group(3)}) | {steps} | "
                  f"{team} | {'valid' if valid else 'INVALID'} | {verdict} | "
                  f"{'' if off is None else f'{off * 100:.1f}'} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--time-limit", type=float, default=10.0, help="s per team query; per plan with --example: 12x")
    parser.add_argument("--example", action="store_true", help="also plan, validate and replay examples/handover-direct")
    args = parser.parse_args()
    crossing(args.seeds, args.time_limit)
    if args.example:
        print()
        example(args.seeds, 12 * args.time_limit)


if __name__ == "__main__":
    main()
