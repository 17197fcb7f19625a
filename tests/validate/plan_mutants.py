"""Mutants of a valid plan: drop, swap, change an argument, duplicate, truncate, change the cost.

Step mutants carry no cost line, so their verdict is about the steps and the goal only;
cost mutants keep the steps and claim a wrong (or, as a control, the right) total.
Everything is drawn from a random generator seeded by the plan's name: the same mutants on
every run.
"""
from __future__ import annotations

import random
import zlib
from dataclasses import dataclass

from tampcli.plan import PlanStep


@dataclass(frozen=True)
class Mutant:
    name: str                        # e.g. "swap 3,4"
    steps: tuple[PlanStep, ...]
    claimed_cost: float | None       # None: no cost line

    def text(self) -> str:
        lines = [s.label for s in self.steps]
        if self.claimed_cost is not None:
            cost = self.claimed_cost
            lines.append(f"; cost = {int(cost) if float(cost).is_integer() else cost} (general cost)")
        return "\n".join(lines) + "\n"


def mutants(seed_name: str, steps: tuple[PlanStep, ...], cost: float, objects_like, all_objects) -> list[Mutant]:
    """`objects_like(step, i)`: objects that could stand as argument i of `step` (same type);
    `all_objects`: every object of the problem, for mutants that break the types."""
    rnd = random.Random(zlib.crc32(seed_name.encode()))
    n = len(steps)
    out = [Mutant("original", steps, None), Mutant("original, right cost", steps, cost)]

    def pick(k: int, population) -> list[int]:
        population = list(population)
        return sorted(rnd.sample(population, min(k, len(population))))

    for i in sorted({0, n - 1} | set(pick(2, range(n)))) if n else []:
        out.append(Mutant(f"drop {i + 1}", steps[:i] + steps[i + 1:], None))
    for i in pick(3, range(n - 1)):
        swapped = list(steps)
        swapped[i], swapped[i + 1] = swapped[i + 1], swapped[i]
        out.append(Mutant(f"swap {i + 1},{i + 2}", tuple(swapped), None))
    if n > 2:
        i, j = pick(2, range(n))
        swapped = list(steps)
        swapped[i], swapped[j] = swapped[j], swapped[i]
        out.append(Mutant(f"swap {i + 1},{j + 1}", tuple(swapped), None))
    with_args = [i for i, s in enumerate(steps) if s.args]
    for k, i in enumerate(pick(4, with_args)):
        step = steps[i]
        a = rnd.randrange(len(step.args))
        # mostly an object of the right type (a wrong but type-correct plan), sometimes any object
        pool = objects_like(step, a) if k % 2 == 0 else all_objects
        choices = [o for o in pool if o != step.args[a]]
        if not choices:
            continue
        new = rnd.choice(choices)
        args = step.args[:a] + (new,) + step.args[a + 1:]
        out.append(Mutant(f"step {i + 1} arg {a + 1} -> {new}", steps[:i] + (PlanStep(step.action, args),)
                          + steps[i + 1:], None))
    for i in pick(3, range(n)):
        out.append(Mutant(f"duplicate {i + 1}", steps[:i + 1] + steps[i:], None))
    if n:
        out.append(Mutant("truncate last", steps[:-1], None))
        out.append(Mutant("truncate half", steps[:n // 2], None))
    out.append(Mutant("cost + 1", steps, cost + 1))
    out.append(Mutant("cost - 1", steps, cost - 1))
    return out
