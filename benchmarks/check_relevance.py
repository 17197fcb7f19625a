"""Cross-check the relevance pass (tampcli/ground/relevance.py) on Fast Downward's plans for the
shared classical problems; exit non-zero on a failure.

    python benchmarks/check_relevance.py [CLASSICAL_DIR]     (default: ../shared/benchmarks/classical)

For every plan in <domain>/plans-fd/: the plan replays on the whole grounded task; without the
actions the pass took out it still replays on the pruned task and reaches the goal (leaving out
an action with no useful effect keeps a plan a plan); and for an optimal plan (.opt.plan) nothing
of positive cost was taken out (else a cheaper plan would exist).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tampcli.ground import ground  # noqa: E402
from tampcli.lang import load_task  # noqa: E402
from tampcli.planfile import read_plan_file  # noqa: E402
from shared_folder import shared_benchmarks  # noqa: E402

DEFAULT_DIR = shared_benchmarks("classical")


def _replay(task, labels):
    """Cost of the plan (action labels; several ground actions may share one: the variants of a
    disjunctive precondition, so each step takes one that applies), or an error message."""
    by_label: dict[str, list] = {}
    for a in task.actions:
        by_label.setdefault(a.label.lower(), []).append(a)
    state, cost = task.init, 0
    for step, label in enumerate(labels, 1):
        action = next((a for a in by_label.get(label, ()) if a.applicable(state)), None)
        if action is None:
            return None, f"step {step}: {label} does not apply"
        state = task.successor(state, action)
        cost += action.cost
    if not task.is_goal(state):
        return None, "the goal does not hold at the end"
    return cost, ""


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    root = Path(argv[0]) if argv else DEFAULT_DIR
    if not root.is_dir():
        print(f"no benchmarks at {root}")
        return 2
    start = time.perf_counter()
    checked = failed = dropped_steps = 0
    for plan_path in sorted(root.glob("*/plans-fd/*.plan")):
        folder = plan_path.parent.parent
        name = plan_path.name.split(".")[0]
        domain = folder / f"domain-{name}.pddl"
        if not domain.exists():
            domain = folder / "domain.pddl"
        domain_model, problem_model, _ = load_task(domain, folder / f"{name}.pddl")
        whole = ground(domain_model, problem_model, keep_irrelevant=True)
        task = ground(domain_model, problem_model)
        labels = [s.label.lower() for s in read_plan_file(str(plan_path)).plan.steps]
        kept = {a.label.lower() for a in task.actions}
        left = [label for label in labels if label in kept]
        whole_cost, error = _replay(whole, labels)
        cost, error2 = _replay(task, left)
        checked += 1
        dropped_steps += len(labels) - len(left)
        problem = None
        if whole_cost is None:
            problem = f"does not replay on the whole task: {error}"
        elif cost is None:
            problem = f"without the {len(labels) - len(left)} left-out steps: {error2}"
        elif plan_path.name.endswith(".opt.plan") and cost < whole_cost:
            problem = f"optimal plan of cost {whole_cost}, but {cost} without the left-out steps"
        if problem:
            failed += 1
            print(f"FAIL {plan_path.relative_to(root)}: {problem}")
    print(f"{checked} plans checked, {failed} failed; {dropped_steps} plan steps were actions the pass "
          f"took out ({time.perf_counter() - start:.1f} s)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
