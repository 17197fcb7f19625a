"""Learning to rank states (Garrett, Kaelbling and Lozano-Perez 2016): a heuristic for greedy search
only has to order the successors of a state, so fit the order, not the cost left.

For each state s_i along a training plan, the plan's next state s_{i+1} should score lower than the
other successors s' of s_i (its siblings), and lower than s_i itself. With a linear score w . x(s)
over heuristic.py's features, each such pair is a constraint w . (x(s') - x(s_{i+1})) > 0; the
weights minimise the logistic loss of the pairs plus a ridge penalty (a pairwise logistic RankSVM),
by Newton's method on the standardised differences: convex, so the answer depends on the data only.

The score is written in h_FF's units, h(s) = h_FF(s) + sum_j (w_j / w_hff) x_j(s), so the model file
and LearnedHeuristic are the regression's; a fit whose h_FF weight is not positive ranks against
h_FF and is refused (None).
"""
from __future__ import annotations

import random

from ..search.heuristics import DEAD_END
from ..search.successors import SuccessorGenerator
from ..search.heuristics.hff import HFF
from .heuristic import feature_function, plan_states

MAX_SIBLINGS = 20          # per plan state, drawn with the training seed where there are more
RIDGE = 1.0
NEWTON_STEPS = 50
RESOLUTION = 4.0           # h in quarters of h_FF's unit: a ranking's fractions are its point


def rank_pairs(task, plan: list[int], seed: int = 0) -> tuple[list[str], list[list[float]]]:
    """(feature names, differences x(worse) - x(better)) of one solved task's plan: siblings and the
    state before, each against the plan's next state."""
    names, features = feature_function(task)
    hff = HFF(task)
    successors = SuccessorGenerator(task)
    rng = random.Random(seed)
    cache: dict[int, list[float] | None] = {}

    def x(state):
        if state not in cache:
            h = hff.evaluate(state)
            cache[state] = None if h == DEAD_END else features(state, h)
        return cache[state]

    states = [s for s, _ in plan_states(task, plan)]
    pairs = []
    for before, after in zip(states, states[1:]):
        better = x(after)
        if better is None:
            continue
        siblings = {successors.successor(before, a) for a in successors.applicable(before)} - {after, before}
        siblings = sorted(siblings)
        if len(siblings) > MAX_SIBLINGS:
            siblings = rng.sample(siblings, MAX_SIBLINGS)
        for worse in [before, *siblings]:
            row = x(worse)
            if row is not None:         # a dead-end sibling is h_FF's to rank: it is never expanded
                pairs.append([w - b for w, b in zip(row, better)])
    return names, pairs


def fit_weights(differences):
    """w minimising sum log(1 + exp(-w . d)) + RIDGE/2 |w|^2 over the standardised differences d;
    returned on the raw features."""
    import numpy as np

    d = np.asarray(differences, dtype=float)
    scale = np.sqrt((d ** 2).mean(axis=0))
    scale[scale == 0] = 1.0
    z = d / scale
    w = np.zeros(z.shape[1])
    for _ in range(NEWTON_STEPS):
        margin = z @ w
        p = 1.0 / (1.0 + np.exp(np.clip(margin, -50, 50)))        # sigmoid(-margin): how wrong each pair is
        gradient = -(z.T @ p) + RIDGE * w
        hessian = (z.T * (p * (1 - p))) @ z + RIDGE * np.eye(len(w))
        step = np.linalg.solve(hessian, gradient)
        w -= step
        if np.abs(step).max() < 1e-9:
            break
    return w / scale


def fit_rank(pairs_by_problem) -> tuple[list[str], list[float], float] | None:
    """(feature names, weights, accuracy on the pairs) in h_FF's units; None if the fit ranks against
    h_FF (its weight not positive) or there are no pairs."""
    import numpy as np

    names = sorted({n for problem_names, _ in pairs_by_problem for n in problem_names})
    column = {n: i for i, n in enumerate(names)}
    rows = []
    for problem_names, problem_pairs in pairs_by_problem:
        for pair in problem_pairs:
            full = [0.0] * len(names)
            for n, v in zip(problem_names, pair):
                full[column[n]] = v
            rows.append(full)
    if not rows or "hff" not in column:
        return None
    w = fit_weights(rows)
    w_hff = w[column["hff"]]
    if w_hff <= 1e-9:
        return None
    accuracy = float((np.asarray(rows) @ w > 0).mean())
    weights = [0.0 if n == "hff" else float(v / w_hff) for n, v in zip(names, w)]
    return names, weights, accuracy
