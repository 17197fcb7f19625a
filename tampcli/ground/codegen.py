"""Helpers for the generated Python the grounder compiles (see datalog.py and instantiate.py)."""
from __future__ import annotations


class Source:
    """Lines of Python source with their indentation."""

    def __init__(self):
        self.lines: list[str] = []

    def add(self, depth: int, line: str):
        self.lines.append("    " * depth + line)

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"


def tuple_expr(items: list[str]) -> str:
    """A tuple display, also for one item or none."""
    if len(items) == 1:
        return f"({items[0]},)"
    return f"({', '.join(items)})"


def key_expr(items: list[str]) -> str:
    """A scalar for one item, else a tuple: how index keys and values are stored."""
    return items[0] if len(items) == 1 else tuple_expr(items)


def execute(source: str, filename: str, namespace: dict):
    """Run generated module-level `source` in `namespace` (the objects it refers to by name) and
    return what it assigns to RESULT.

    The generated functions read those objects as globals: CPython 3.11 specialises global
    loads, so they cost what closure cells would, and the source compiles twice as fast as
    the same functions nested in a factory (no cell analysis)."""
    exec(compile(source, filename, "exec"), namespace)
    return namespace["RESULT"]
