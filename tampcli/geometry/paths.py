"""Joint-space paths: straight segments between waypoints, checked at a resolution.

One definition of "the motion between two configurations is free" for the planner, the
stream tests and the validator: every configuration at most `resolution` apart (Euclidean
distance in joint space, as OMPL measures it) along each segment, both ends included.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from itertools import pairwise

Conf = tuple[float, ...]
DEFAULT_RESOLUTION = 0.02      # rad (joint-space distance between checked configurations)


def distance(a: Sequence[float], b: Sequence[float]) -> float:
    return math.dist(a, b)


def segment(a: Sequence[float], b: Sequence[float], resolution: float = DEFAULT_RESOLUTION) -> Iterator[Conf]:
    """a, the configurations between at most `resolution` apart, and b."""
    steps = max(1, math.ceil(math.dist(a, b) / resolution))
    yield tuple(a)
    for i in range(1, steps):
        t = i / steps
        yield tuple(x + (y - x) * t for x, y in zip(a, b))
    yield tuple(b)


def interpolate(path: Sequence[Sequence[float]], resolution: float = DEFAULT_RESOLUTION) -> Iterator[Conf]:
    """Every configuration a path passes at the resolution, each waypoint once."""
    if not path:
        return
    yield tuple(path[0])
    for a, b in pairwise(path):
        it = segment(a, b, resolution)
        next(it)
        yield from it


def first_collision(free: Callable[[Sequence[float]], bool], path: Sequence[Sequence[float]],
                    resolution: float = DEFAULT_RESOLUTION) -> Conf | None:
    """The first configuration along the path that is not free, or None."""
    for q in interpolate(path, resolution):
        if not free(q):
            return q
    return None


def segment_free(free: Callable[[Sequence[float]], bool], a, b, resolution: float = DEFAULT_RESOLUTION) -> bool:
    """Whether the straight motion a -> b is free; the middle is tried first (bisection order),
    because a collision is likelier far from two ends that were checked already."""
    samples = list(segment(a, b, resolution))
    order = _bisection_order(len(samples))
    return all(free(samples[i]) for i in order)


def _bisection_order(n: int) -> list[int]:
    if n <= 2:
        return list(range(n))
    out, seen, queue = [0, n - 1], {0, n - 1}, [(0, n - 1)]
    while queue:
        lo, hi = queue.pop(0)
        mid = (lo + hi) // 2
        if mid not in seen:
            seen.add(mid)
            out.append(mid)
            queue.extend(((lo, mid), (mid, hi)))
    return out


def shortcut(free: Callable[[Sequence[float]], bool], path: Sequence[Sequence[float]],
             resolution: float = DEFAULT_RESOLUTION) -> list[Conf]:
    """The path with every waypoint skipped that a straight free segment can jump over.

    Greedy: from each kept waypoint, go straight to the farthest later waypoint reachable. It
    costs a few segment checks per waypoint, far fewer than OMPL's full simplifier, whose
    B-spline smoothing alone made a typical query five times slower."""
    path = [tuple(q) for q in path]
    out, i = [path[0]], 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not segment_free(free, path[i], path[j], resolution):
            j -= 1
        out.append(path[j])
        i = j
    return out


def path_length(path: Sequence[Sequence[float]]) -> float:
    return sum(math.dist(a, b) for a, b in pairwise(path))
