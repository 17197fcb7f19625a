"""The llm planner against a model that makes mistakes, on the shared classical problems.

    python benchmarks/bench_llm.py                            # every problem lama-first solves in 60 s
    python benchmarks/bench_llm.py --domains gripper,blocks --time-limit 20
    TAMP_SHARED=/work/shared python benchmarks/bench_llm.py      # from a worktree

The model is scripted in-process (a ChatModel: the loop is the one `tamp plan -p llm` runs, without
HTTP): its "right" plan is lama-first's. Two measures (docs/llm.md quotes them):

  sweep     every proposal is the right plan with one random mistake (a step dropped, two swapped,
            a hallucinated object or action, a wrong arity, malformed JSON, a random ground action
            in place of a step); `llm(fallback=lama-first)`, 3 rounds. Counted: plans returned that
            tamp's validator refuses (must be 0), proposals accepted, plans finished by search.
  k-wrong   the right plan with k = 1, 2, 3 steps replaced by random ground actions, 1 round (the
            model never improves): states expanded by `llm(fallback=lama-first)` against lama-first
            alone, on the problems lama-first needs more than 1,000 expansions for.

Results: stdout and bench-results/llm.tsv."""
from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from shared_folder import shared_benchmarks  # noqa: E402

BENCHMARKS = shared_benchmarks("classical")
RESULTS = ROOT / "bench-results"
HARD = 1_000            # lama-first expansions above which a problem counts for k-wrong

from tampcli.ground import ground  # noqa: E402
from tampcli.lang import load_task  # noqa: E402
from tampcli.llm.chat import Exchange  # noqa: E402
from tampcli.llm.planner import plan_with_model  # noqa: E402
from tampcli.plan import grounded_plan  # noqa: E402
from tampcli.search import solve  # noqa: E402
from tampcli.validate import validate_plan  # noqa: E402


class ScriptedModel:
    """A ChatModel answering `answer(round)` (round 1 first)."""

    def __init__(self, answer):
        self.answer = answer
        self.exchanges: list[Exchange] = []

    def ask(self, messages, schema, purpose):
        exchange = Exchange(purpose, tuple(messages), schema, self.answer(len(self.exchanges) + 1), "scripted")
        self.exchanges.append(exchange)
        return exchange


def as_json(domain, steps) -> str:
    params = {a.name: [p.name.lstrip("?") for p in a.params] for a in domain.actions}
    out = []
    for name, args in steps:
        names = params.get(name)
        out.append({"action": name, "args": dict(zip(names, args)) if names and len(names) == len(args)
                    else list(args)})
    return json.dumps({"steps": out})


MISTAKES = ("drop a step", "swap two steps", "hallucinated object", "hallucinated action", "wrong arity",
            "malformed JSON", "random action")


def one_mistake(domain, task, right, rng: random.Random) -> tuple[str, str]:
    """(what the mistake is, the answer): the right plan with one mistake."""
    steps = [list(s) for s in right]
    kind = rng.choice(MISTAKES)
    if not steps and kind != "malformed JSON":
        kind = "random action"
    i = rng.randrange(len(steps)) if steps else 0
    if kind == "drop a step":
        del steps[i]
    elif kind == "swap two steps" and len(steps) > 1:
        j = min(i + 1, len(steps) - 1) if i + 1 < len(steps) else i - 1
        steps[i], steps[j] = steps[j], steps[i]
    elif kind == "hallucinated object" and steps[i][1]:
        args = list(steps[i][1])
        args[rng.randrange(len(args))] = "thing-that-is-not-there"
        steps[i][1] = tuple(args)
    elif kind == "hallucinated action":
        steps[i][0] = "teleport"
    elif kind == "wrong arity":
        steps[i][1] = tuple(steps[i][1]) + ("extra",)
    elif kind == "malformed JSON":
        return kind, as_json(domain, steps)[:-3]
    else:
        a = rng.choice(task.actions)
        steps.insert(i, [a.name, a.args]) if not steps else steps.__setitem__(i, [a.name, a.args])
    return kind, as_json(domain, steps)


def k_wrong(task, right, k: int, rng: random.Random) -> list:
    steps = [list(s) for s in right]
    for i in rng.sample(range(len(steps)), min(k, len(steps))):
        a = rng.choice(task.actions)
        steps[i] = [a.name, a.args]
    return steps


def problems(domains):
    for folder in sorted(p for p in BENCHMARKS.iterdir() if p.is_dir()):
        if domains and folder.name not in domains:
            continue
        for problem in sorted(folder.glob("p[0-9]*.pddl")):
            domain = folder / f"domain-{problem.stem}.pddl"
            yield folder.name, problem.stem, domain if domain.exists() else folder / "domain.pddl", problem


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", default=None, help="comma-separated domain folders (default: all)")
    parser.add_argument("--time-limit", type=float, default=60.0, help="seconds per search")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    rows = []
    invalid = accepted = sweeps = 0
    for name, stem, domain_file, problem_file in problems(args.domains.split(",") if args.domains else None):
        try:
            domain, problem, _ = load_task(domain_file, problem_file)
            task = ground(domain, problem)
        except Exception as exc:    # a problem tamp cannot load is not this benchmark's concern
            print(f"{name}/{stem}: skipped ({type(exc).__name__})", flush=True)
            continue
        start = time.perf_counter()
        alone = solve(task, "lama-first", time_limit=args.time_limit)
        if alone.plan is None or alone.status.value != "solved":
            print(f"{name}/{stem}: lama-first: {alone.status.value}; skipped", flush=True)
            continue
        seconds = time.perf_counter() - start
        right = [(task.actions[a].name, task.actions[a].args) for a in alone.plan]
        row = {"problem": f"{name}/{stem}", "lama_first_expanded": alone.statistics.expanded,
               "lama_first_seconds": round(seconds, 3), "plan_length": len(right)}
        # sweep: one random mistake in every proposal
        model = ScriptedModel(lambda _round: one_mistake(domain, task, right, rng)[1])
        outcome = plan_with_model(domain, problem, task, model, rounds=3, fallback="lama-first",
                                  search_options={"time_limit": args.time_limit})
        plan = outcome.result.plan
        valid = plan is not None and validate_plan(domain, problem, grounded_plan(task, plan)).valid
        invalid += not valid
        accepted += outcome.accepted
        sweeps += 1
        row.update(sweep_valid=valid, sweep_finished_by=outcome.finished_by)
        # k wrong steps, one round
        for k in (1, 2, 3):
            wrong = k_wrong(task, right, k, rng)
            model = ScriptedModel(lambda _round, wrong=wrong: as_json(domain, wrong))
            outcome = plan_with_model(domain, problem, task, model, rounds=1, fallback="lama-first",
                                      search_options={"time_limit": args.time_limit})
            plan = outcome.result.plan
            valid = plan is not None and validate_plan(domain, problem, grounded_plan(task, plan)).valid
            invalid += not valid
            row[f"k{k}_expanded"] = outcome.result.statistics.expanded if outcome.result.statistics else None
            row[f"k{k}_valid"] = valid
        rows.append(row)
        print("\t".join(f"{k}={v}" for k, v in row.items()), flush=True)

    RESULTS.mkdir(exist_ok=True)
    if rows:
        header = list(rows[0])
        (RESULTS / "llm.tsv").write_text("\n".join(["\t".join(header)] + [
            "\t".join(str(r.get(h, "")) for h in header) for r in rows]) + "\n")
    print(f"\nsweep: {sweeps} problems, {invalid} invalid plans returned (sweep and k-wrong), "
          f"{accepted} proposals accepted as they stood")
    hard = [r for r in rows if r["lama_first_expanded"] > HARD]
    for k in (1, 2, 3):
        fewer = [r for r in hard if r[f"k{k}_expanded"] is not None and r[f"k{k}_expanded"] < r["lama_first_expanded"]]
        ratios = [r["lama_first_expanded"] / max(1, r[f"k{k}_expanded"]) for r in hard if r[f"k{k}_expanded"] is not None]
        if hard:
            print(f"k={k}: fewer expansions than lama-first on {len(fewer)}/{len(hard)} problems with > {HARD:,} "
                  f"({100 * len(fewer) / len(hard):.0f}%); lama-first / llm expansions: median "
                  f"{statistics.median(ratios):.1f}x, min {min(ratios):.2f}x, max {max(ratios):.0f}x")
    return 1 if invalid else 0


if __name__ == "__main__":
    sys.exit(main())
