"""Training: the sampler model from run files, the heuristic model from a domain's problems."""
from __future__ import annotations

import math
import tempfile
from pathlib import Path

from ..lang.errors import UnsupportedError, UsageError

TRAINING_PLANNERS = ("astar", "lmcut"), ("lazy-gbfs", "hff")   # optimal plans first, any plan else
HEURISTIC_METHODS = ("rank", "regression", "select", "hff")


def require_numpy() -> None:
    try:
        import numpy  # noqa: F401
    except ImportError:
        raise UnsupportedError("tamp learn fits its models with numpy: pip install 'tamp[learn]'") from None


def train_sampler(run_files, seed: int = 0) -> dict:
    require_numpy()
    from . import sampler_model
    from .samples import read_samples

    samples, summary = read_samples(run_files)
    if not samples:
        raise UsageError("the run files hold no samples of a learnable stream (sample-pose, sample-grasp): "
                         "write them with `tamp plan ... -o RUN.mcap` on a robot problem")
    summary["files"] = sorted(Path(p).name for p in run_files)
    return sampler_model.fit(samples, seed, summary)


def domain_problems(domain_dir: str, problems=()) -> tuple[Path, list[Path]]:
    """The domain file of a folder and its problems: those given, or every other .pddl file there."""
    folder = Path(domain_dir)
    domain = folder / "domain.pddl"
    if not folder.is_dir() or not domain.is_file():
        raise UsageError(f"--heuristic {domain_dir}: expected a folder with a domain.pddl")
    found = [Path(p) for p in problems] or sorted(p for p in folder.glob("*.pddl") if p.name != "domain.pddl")
    if not found:
        raise UsageError(f"--heuristic {domain_dir}: no problem files in it")
    return domain, found


def train_heuristic(domain_dir: str, problems=(), seed: int = 0, time_limit: float = 30.0,
                    method: str = "rank") -> dict:
    """Solve each problem (A* with LM-cut, or greedy h_FF where A* runs out of time), take the states
    along its plan and fit the correction by `method` (heuristic.py, ranking.py). "select" fits each
    method on all but the solved problem with the longest plan, runs greedy search with each (and
    with h_FF alone) on that one, and refits the one that expanded fewest on all of them: a model
    that does not beat h_FF where it can be checked is h_FF. A problem neither planner solves is
    left out."""
    require_numpy()
    from ..ground import ground
    from ..lang import load_task
    from ..search import solve

    if method not in HEURISTIC_METHODS:
        raise UsageError(f"--method {method}: expected one of {', '.join(HEURISTIC_METHODS)}")
    domain, files = domain_problems(domain_dir, problems)
    solved, used, unsolved = [], {}, []
    for path in files:
        domain_model, problem_model, _ = load_task(str(domain), str(path))
        task = ground(domain_model, problem_model)
        for planner, h in TRAINING_PLANNERS:
            result = solve(task, planner, (h,), time_limit=time_limit, seed=seed)
            if result.plan is not None:
                solved.append((path.name, task, result.plan))
                used[path.name] = f"{planner}({h})"     # under a time limit: which one depends on the machine
                break
        else:
            unsolved.append(path.name)
    if not solved:
        raise UsageError(f"--heuristic {domain_dir}: no training problem was solved within {time_limit:g} s each")
    trained_on = {"problems": sorted(used), "solved_by": used, "unsolved": unsolved}
    selection = None
    if method == "select":
        method, selection = select_method(solved, seed, time_limit, domain_model.name)
    model = fit_method(method, solved, seed, trained_on, domain_model.name)
    if model is None:                          # a ranking against h_FF on all of them
        model = fit_method("hff", solved, seed, trained_on, domain_model.name)
    if selection is not None:
        model["selection"] = selection
    return model


def fit_method(method: str, solved, seed: int, trained_on: dict, domain: str) -> dict | None:
    """The model `method` fits to the solved problems' plans; None for a ranking that ranks against h_FF."""
    from . import heuristic, ranking

    if method == "hff":
        return heuristic.model_of("hff", [], [], 0.0, seed, trained_on, domain)
    if method == "regression":
        return heuristic.fit([heuristic.examples(task, plan) for _, task, plan in solved], seed, trained_on, domain)
    fitted = ranking.fit_rank([ranking.rank_pairs(task, plan, seed) for _, task, plan in solved])
    if fitted is None:
        return None
    names, weights, accuracy = fitted
    model = heuristic.model_of("rank", names, weights, 0.0, seed, trained_on, domain, ranking.RESOLUTION)
    model["pairs_ranked_right"] = round(accuracy, 4)
    return model


def select_method(solved, seed: int, time_limit: float, domain: str) -> tuple[str, dict]:
    """(method, what the choice was made on): the method whose model, fitted without the solved problem
    of the longest plan, lets greedy search expand fewest states on it; h_FF on ties."""
    from ..learn.model_file import model_text
    from ..search import solve

    if len(solved) < 2:
        return "regression", {"method": "regression", "why": "one solved problem: nothing to check a model on"}
    held = max(range(len(solved)), key=lambda i: (len(solved[i][2]), i))
    name, task, _ = solved[held]
    rest = solved[:held] + solved[held + 1:]
    expanded = {}
    with tempfile.TemporaryDirectory(prefix="tamp-learn-") as folder:
        for method in ("hff", "regression", "rank"):
            model = fit_method(method, rest, seed, {}, domain)
            if model is None:
                continue
            path = Path(folder) / f"{method}.json"
            path.write_text(model_text(model))
            result = solve(task, "gbfs", (f"learned(model={path})",), time_limit=time_limit, preferred=True)
            expanded[method] = result.statistics.expanded if result.plan is not None else None
    best = min(expanded, key=lambda m: math.inf if expanded[m] is None else expanded[m])   # dicts keep order: hff first
    return best, {"method": best, "validated_on": name, "expanded": expanded}
