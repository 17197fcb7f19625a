"""TrajOpt (Schulman et al., 2013): sequential convex optimisation with a trust region and penalties.

The objective is the model's smoothness (exactly quadratic) plus `penalty` times the hinge
max(0, margin + overshoot - d) of every link-obstacle distance d. Each outer step linearises the distances
at the current trajectory, d(x + dx) ~ d + g'dx, not only at the waypoints but along every
segment between them (sampled `continuous_step` apart, the term shared by the segment's two ends
as (1 - u) and u): a trajectory whose waypoints are clear but whose segments cut a corner is
still penalised, as TrajOpt's swept-volume check does it. The convex subproblem

    min  smoothness(x + dx) + penalty * sum t     s.t.  t >= 0,  t >= margin - d - g'dx,
         |dx| <= trust region,  lower <= x + dx <= upper

is a QP, solved by OSQP. A step is kept when the true merit falls by at least `accept` of what
the model predicted (the region then grows), otherwise the region shrinks and the QP is solved
again. When the steps stop improving, a trajectory still in collision gets a `penalty_growth`
times larger penalty, up to `penalty_rounds` times.

Why OSQP: a sparse QP solver with no other dependency than numpy and scipy, maintained, with
wheels for every platform, and first-order, so a loosely solved subproblem is cheap, which is
all a trust-region step needs (Clarabel, an interior-point solver, is more accurate per solve
but gains nothing here).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .base import Optimiser


@dataclass(frozen=True, slots=True)
class TrajOptSettings:
    iterations: int = 40           # QP solves at most
    penalty: float = 20.0          # the hinge's first weight
    penalty_growth: float = 10.0
    penalty_rounds: int = 3
    trust_region: float = 0.4      # rad: the first bound on any joint's move per step
    min_trust_region: float = 1e-3
    accept: float = 0.1            # the fraction of the predicted improvement a step must achieve
    continuous_step: float = 0.05  # rad between the distance samples along a segment
    tolerance: float = 1e-4        # a predicted improvement below this (relative) ends a round
    # OSQP's iterations per subproblem: most stop at the cap (the hinges' slacks make it LP-like,
    # where OSQP converges slowly), and a looser step is judged by the true merit anyway
    qp_iterations: int = 200
    # m beyond the margin that the hinge aims at: the linearised distance falls a little short of
    # the true one on curved links, and this keeps the result outside the margin
    overshoot: float = 0.003
    distance: str = "spheres"      # obstacle distances: spheres (spheres.py) or exact (pybullet)


OSQP_SETTINGS = dict(eps_abs=1e-3, eps_rel=1e-3, polishing=False)


def _osqp():
    try:
        import osqp
        from scipy import sparse
    except ImportError:
        from ...lang.errors import UnsupportedError
        raise UnsupportedError("the trajopt optimiser needs OSQP: pip install 'tamp[optimise]' (or osqp)") from None
    return osqp, sparse


class TrajOpt(Optimiser):
    name = "trajopt"
    Settings = TrajOptSettings
    ranges = {"iterations": (1, 100000), "penalty": (0.0, 1e9, True), "penalty_growth": (1.0, 1e6),
              "penalty_rounds": (0, 100), "trust_region": (0.0, math.pi, True),
              "min_trust_region": (0.0, math.pi, True), "accept": (0.0, 1.0, True),
              "continuous_step": (0.001, 1.0), "tolerance": (0.0, 1.0), "qp_iterations": (10, 100000), "overshoot": (0.0, 0.1)}

    def _run(self, deadline: float):
        m, s = self.model, self.settings
        osqp, sparse = _osqp()
        x = self.initial.copy()
        penalty, region = s.penalty, s.trust_region
        hessian = sparse.kron(sparse.csc_matrix(m.A), sparse.identity(m.dof), format="csc")
        solves = 0
        for _ in range(s.penalty_rounds + 1):
            while solves < s.iterations:
                if time.perf_counter() > deadline:
                    return x, solves, "time limit"
                terms = m.hinge_terms(x, s.continuous_step)
                merit = self._merit(x, penalty, terms)
                self.history.append(merit)
                improved = False
                while region >= s.min_trust_region and solves < s.iterations:
                    solves += 1
                    dx, predicted = self._subproblem(osqp, sparse, hessian, x, terms, penalty, region)
                    if dx is None or merit - predicted <= s.tolerance * max(abs(merit), 1.0):
                        break                  # the model sees nothing better: this round has converged
                    candidate = m.clip(x + dx)
                    actual = self._merit(candidate, penalty, m.hinge_terms(candidate, s.continuous_step))
                    if merit - actual >= s.accept * (merit - predicted):
                        x, improved, region = candidate, True, min(region * 1.5, s.trust_region)
                        break
                    region *= 0.5
                if not improved:
                    break
            if m.collision_free(x):
                return x, solves, "converged"
            penalty *= s.penalty_growth
            region = s.trust_region
        return x, solves, "penalty rounds spent"

    def _merit(self, x, penalty, terms) -> float:
        m = self.model
        target = m.margin + self.settings.overshoot
        hinge = sum(max(0.0, target - d) for _, _, d, _ in terms)
        return m.smoothness(x) + m.limits(x)[0] + penalty * hinge

    def _subproblem(self, osqp, sparse, hessian, x, terms, penalty, region):
        """The QP in (dx, t); its optimum and the model merit there, or (None, inf) if OSQP fails."""
        m = self.model
        n, d = m.n, m.dof
        size = n * d
        count = len(terms)
        segment = np.array([t[0] for t in terms], int)
        along = np.array([t[1] for t in terms], float)
        lower = m.margin + self.settings.overshoot - np.array([t[2] for t in terms], float)
        gradient_rows = np.array([t[3].gradient for t in terms], float).reshape(count, d)
        rows, cols, vals = [np.arange(count)], [size + np.arange(count)], [np.ones(count)]
        # the segment full[i] -> full[i+1]: full index i is waypoint i - 1 (0 and n + 1 are the ends)
        for index, share in ((segment - 1, 1.0 - along), (segment, along)):
            used = (index >= 0) & (index < n) & (share > 0)
            k = np.nonzero(used)[0]
            rows.append(np.repeat(k, d))
            cols.append((index[k, None] * d + np.arange(d)).reshape(-1))
            vals.append((share[k, None] * gradient_rows[k]).reshape(-1))
        rows, cols, vals = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
        hinge = sparse.csc_matrix((vals, (rows, cols)), shape=(count, size + count))
        box = sparse.identity(size + count, format="csc")
        constraints = sparse.vstack([hinge, box], format="csc")
        flat = x.reshape(-1)
        low = np.maximum(np.repeat(m.lower[None], n, 0).reshape(-1) - flat, -region)
        high = np.minimum(np.repeat(m.upper[None], n, 0).reshape(-1) - flat, region)
        l = np.concatenate([lower, low, np.zeros(count)])
        u = np.concatenate([np.full(count, np.inf), high, np.full(count, np.inf)])
        P = sparse.block_diag([hessian, sparse.csc_matrix((count, count))], format="csc")
        gradient = (m.smoothness_gradient(x) + m.limits(x)[1]).reshape(-1)
        q = np.concatenate([gradient, np.full(count, penalty)])
        solver = osqp.OSQP()
        solver.setup(P=sparse.triu(P, format="csc"), q=q, A=constraints, l=l, u=u, verbose=False,
                     max_iter=self.settings.qp_iterations, **OSQP_SETTINGS)
        out = solver.solve(raise_error=False)
        # solved, solved inaccurately, or stopped at the iteration cap: the step is judged by the
        # true merit anyway, so an approximate optimum is as good as an exact one
        if out.info.status_val not in (1, 2, 7) or out.x is None or not np.all(np.isfinite(out.x)):
            return None, np.inf
        dx = out.x[:size].reshape(n, d)
        t = np.maximum(out.x[size:], 0.0)
        predicted = (m.smoothness(x + dx) + m.limits(x)[0] + float(m.limits(x)[1].reshape(-1) @ dx.reshape(-1))
                     + penalty * float(np.sum(t)))
        return dx, predicted
