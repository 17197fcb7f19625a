"""What a results file says, as tables: coverage per domain and configuration, per
configuration its scores and its time against a baseline's, and for generated problems the time
by problem size. Plain data (lists of cells); the
command prints them with rich, plots.py draws and writes them as HTML.

A run counts as solved when its status is "solved" and `tamp validate` did not find the plan
invalid. A problem run with several seeds counts as the fraction of its seeds solved, and its time
is the median over the seeds that solved it.
"""
from __future__ import annotations

import math
import statistics
from collections import defaultdict
from dataclasses import dataclass


def solved(row: dict) -> bool:
    return row["status"] == "solved" and row.get("valid") is not False


@dataclass
class Outcome:
    """One (problem, configuration) over its seeds."""
    domain: str
    runs: int
    solved: float                   # seeds solved / seeds run
    time: float | None              # median wall time of the solved seeds
    cost: float | None              # best plan cost among them
    time_score: float               # mean over the seeds of the IPC time score


def time_score(row: dict) -> float:
    """IPC 2008's (and Lab's) time score: 1 within a second, 0 at the time limit, log-linear between."""
    if not solved(row):
        return 0.0
    limit, t = float(row.get("time_limit") or 300.0), row["wall_time"]
    if t <= 1.0 or limit <= 1.0:
        return 1.0
    return max(0.0, min(1.0, 1.0 - math.log(t) / math.log(limit)))


class Report:
    def __init__(self, rows: list[dict], baseline: str | None = None):
        self.rows = rows
        self.configs = sorted({r["config"] for r in rows})
        if baseline is not None and baseline not in self.configs:
            raise KeyError(baseline)
        self.baseline = baseline or (self.configs[0] if self.configs else None)
        grouped: dict[tuple[str, str], list[dict]] = defaultdict(list)
        for row in rows:
            grouped[(row["problem"], row["config"])].append(row)
        self.outcomes = {k: _outcome(v) for k, v in grouped.items()}
        self.problems = sorted({p for p, _ in self.outcomes})
        self.domain_of = {p: o.domain for (p, _), o in self.outcomes.items()}
        self.domains = sorted(set(self.domain_of.values()))
        self.time_limit = max((float(r.get("time_limit") or 0) for r in rows), default=0.0)

    def coverage_table(self) -> tuple[list[str], list[list[str]]]:
        """Header and rows: each domain (problems in it), then the total; cells 'solved'."""
        header = ["domain", "problems", *self.configs]
        body = []
        for domain in [*self.domains, None]:
            problems = [p for p in self.problems if domain is None or self.domain_of[p] == domain]
            cells = [_number(sum(self._outcome(p, c).solved for p in problems if self._outcome(p, c)))
                     for c in self.configs]
            body.append(["total" if domain is None else domain, str(len(problems)), *cells])
        return header, body

    def summary_table(self) -> tuple[list[str], list[list[str]]]:
        """Per configuration: coverage, time and quality scores, and the geometric mean of its time
        over the baseline's on the problems both solve (with how many)."""
        header = ["config", "coverage", "time score", "quality score", f"time / {self.baseline}", "both solved"]
        best_cost = {p: min((o.cost for c in self.configs if (o := self._outcome(p, c)) and o.cost is not None),
                            default=None) for p in self.problems}
        body = []
        for config in self.configs:
            outcomes = {p: o for p in self.problems if (o := self._outcome(p, config))}
            quality = sum(o.solved * _quality(best_cost[p], o.cost) for p, o in outcomes.items()
                          if o.cost is not None)
            ratios = [o.time / b.time for p, o in outcomes.items()
                      if o.time is not None and (b := self._outcome(p, self.baseline)) and b.time is not None]
            ratio = math.exp(statistics.fmean(math.log(max(r, 1e-9)) for r in ratios)) if ratios else None
            body.append([config, _number(sum(o.solved for o in outcomes.values())),
                         f"{sum(o.time_score for o in outcomes.values()):.2f}", f"{quality:.2f}",
                         "-" if ratio is None else f"{ratio:.2f}", str(len(ratios))])
        return header, body

    def sizes(self) -> list[tuple[str, int]]:
        """(domain, size) of every generated problem, in order; none for problem files."""
        return sorted({(_domain(r), r["size"]) for r in self.rows
                       if r.get("size") is not None})

    def size_table(self) -> tuple[list[str], list[list[str]]]:
        """Per generated (domain, size): for each configuration, the seeds solved and the median and
        worst time of those solved ('-' where none was)."""
        header = ["domain", "size"] + [f"{c} {what}" for c in self.configs
                                       for what in ("solved", "median s", "worst s")]
        body = []
        for domain, size in self.sizes():
            cells = []
            for config in self.configs:
                runs, times = self.by_size(domain, size, config)
                cells += [f"{len(times)}/{runs}",
                          *(f"{f(times):.2f}" if times else "-" for f in (statistics.median, max))]
            body.append([domain, str(size), *cells])
        return header, body

    def by_size(self, domain: str, size: int, config: str) -> tuple[int, list[float]]:
        """The runs of `config` on the generated problem of `domain` and `size`, and the wall times of
        those solved."""
        rows = [r for r in self.rows if r.get("size") == size and r["config"] == config
                and _domain(r) == domain]
        return len(rows), sorted(r["wall_time"] for r in rows if solved(r))

    def times(self, config: str) -> list[float]:
        """Wall times of the solved runs of `config`, every seed, in order (a cactus curve)."""
        return sorted(r["wall_time"] for r in self.rows if r["config"] == config and solved(r))

    def pairs(self, x: str, y: str) -> list[tuple[str, float | None, float | None]]:
        """(problem, time of x, time of y) for every problem either ran; None where it did not solve it."""
        return [(p, getattr(self._outcome(p, x), "time", None), getattr(self._outcome(p, y), "time", None))
                for p in self.problems if self._outcome(p, x) or self._outcome(p, y)]

    def _outcome(self, problem: str, config: str) -> Outcome | None:
        return self.outcomes.get((problem, config))


def _outcome(rows: list[dict]) -> Outcome:
    good = [r for r in rows if solved(r)]
    costs = [r["plan_cost"] for r in good if r.get("plan_cost") is not None]
    return Outcome(domain=_domain(rows[0]), runs=len(rows),
                   solved=len(good) / len(rows),
                   time=statistics.median(r["wall_time"] for r in good) if good else None,
                   cost=min(costs) if costs else None,
                   time_score=statistics.fmean(time_score(r) for r in rows))


def _domain(row: dict) -> str:
    return row.get("domain") or row["problem"].split("/")[0]


def _quality(best: float | None, cost: float) -> float:
    """IPC's satisficing score: the best cost any configuration found over this one's."""
    if best is None or cost <= 0:
        return 1.0
    return best / cost


def _number(x: float) -> str:
    return f"{x:g}" if float(x).is_integer() else f"{x:.2f}"
