"""The click type of every output-file option: refuses, while the command line is read, a path
that could not be written at the end (a missing or read-only folder, a directory), so an hour of
planning is never lost to a typo in `--plan-file`."""
from __future__ import annotations

import click

from .options import output_folder_problem


class OutputPath(click.Path):
    def __init__(self):
        super().__init__(dir_okay=False, writable=True)

    def convert(self, value, param, ctx):
        path = super().convert(value, param, ctx)
        problem = output_folder_problem(path)
        if problem is not None:
            self.fail(problem, param, ctx)
        return path
