"""Paths and helpers of the stream tests (a module of its own: conftest.py is not importable by name)."""
from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
DATA = Path(__file__).resolve().parent / "data"
ALGORITHMS = ("incremental", "focused", "binding", "adaptive")


def example_files(name: str) -> tuple[Path, Path]:
    folder = EXAMPLES / name if (EXAMPLES / name).is_dir() else DATA / name
    return folder / "domain.pddl", folder / "problem.pddl"


def solve_example(name: str, streams_code=None, **options):
    """(task, solution) for an example, from a freshly loaded task."""
    from tampcli import streams

    domain, problem = example_files(name)
    task = streams.load_task(domain, problem, streams=streams_code)
    return task, streams.solve_task(task, **options)
