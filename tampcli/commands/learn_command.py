"""`tamp learn`: fit a sampler model from run files, or a heuristic model from a domain's problems.

    tamp learn runs/*.mcap -o model.json                   # then: tamp plan ... --sampler model.json
    tamp learn --heuristic DOMAIN_DIR [PROBLEM ...] -o h.json   # then: -H 'learned(model=h.json)'

The model is a JSON file (tampcli/learn/model_file.py, docs/learning.md) to read and version;
training is deterministic for a --seed.
"""
from __future__ import annotations

import click

from ..learn.training import HEURISTIC_METHODS
from .limit_options import Seconds
from .output_path import OutputPath, refuse_overwriting


@click.command("learn")
@click.argument("inputs", nargs=-1, type=click.Path(exists=True, dir_okay=False), metavar="RUN.mcap... | PROBLEM...")
@click.option("--heuristic", "domain_dir", default=None, type=click.Path(exists=True, file_okay=False),
              metavar="DOMAIN_DIR",
              help="Learn a correction to h_FF from this folder's domain.pddl and problems (every other .pddl "
                   "there, or the PROBLEM files given) instead of a sampler from run files.")
@click.option("-o", "--output", "output", type=OutputPath(), required=True, metavar="MODEL.json",
              help="The model file to write.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of training (equal seeds, equal files).")
@click.option("--time-limit", type=Seconds(), default=30.0, show_default=True, metavar="SECONDS",
              help="--heuristic: the search time allowed for each training problem.")
@click.option("--method", type=click.Choice(HEURISTIC_METHODS), default="rank", show_default=True,
              help="--heuristic: fit the order of each plan state's successors (rank), the cost left "
                   "(regression), or choose between them and h_FF by greedy search on the training problem "
                   "of the longest plan (select); hff writes h_FF itself.")
def command(inputs, domain_dir, output, seed, time_limit, method) -> int:
    """Fit a learned sampler (from run files) or a learned heuristic (--heuristic DOMAIN_DIR)."""
    from ..atomic import write_text_atomically
    from ..console import echo
    from ..lang.errors import UsageError
    from ..learn.model_file import model_text
    from ..learn.training import train_heuristic, train_sampler

    refuse_overwriting({"-o": output}, list(inputs))
    if domain_dir is not None:
        model = train_heuristic(domain_dir, inputs, seed, time_limit, method)
        summary = heuristic_summary(model)
    else:
        if not inputs:
            raise UsageError("tamp learn: give run files (RUN.mcap ...) or --heuristic DOMAIN_DIR")
        model = train_sampler(inputs, seed)
        counts = ", ".join(f"{k} {v}" for k, v in sorted(model["trained_on"]["samples"].items()))
        summary = (f"sampler model: {len(model['samplers'])} streams from {model['trained_on']['runs']} runs "
                   f"({counts} samples)")
    write_text_atomically(output, model_text(model))
    echo(f"{summary}; written to {output}")
    return 0


def heuristic_summary(model: dict) -> str:
    solved = len(model["trained_on"]["problems"])
    chosen = model.get("selection", {})
    why = ""
    if "expanded" in chosen:
        counts = ", ".join(f"{m} {'-' if n is None else n}" for m, n in chosen["expanded"].items())
        why = f" (chosen by expansions on {chosen['validated_on']}: {counts})"
    if model["method"] == "hff":
        return f"heuristic model: h_FF itself{why}, {solved} solved problems"
    if model["method"] == "rank":
        fit = f"{model['pairs_ranked_right']:.0%} of the training pairs ranked right"
    else:
        fit = f"mean |h* - h_FF| {model.get('residual_before', 0):g} -> {model.get('residual_after', 0):g}"
    return (f"heuristic model ({model['method']}{why}): {len(model['features'])} features from "
            f"{solved} solved problems; {fit}")
