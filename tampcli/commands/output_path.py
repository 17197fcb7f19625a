"""The click type of every output-file option: refuses, while the command line is read, a path
that could not be written at the end (a missing or read-only folder, a directory), so an hour of
planning is never lost to a typo in `--plan-file`."""
from __future__ import annotations

import os

import click


class OutputPath(click.Path):
    def __init__(self):
        super().__init__(dir_okay=False, writable=True)

    def convert(self, value, param, ctx):
        path = super().convert(value, param, ctx)
        folder = os.path.dirname(os.path.realpath(path)) or "."
        if not os.path.isdir(folder):
            self.fail(f"{path}: the folder {folder} does not exist", param, ctx)
        if not os.access(folder, os.W_OK | os.X_OK):
            self.fail(f"{path}: the folder {folder} is not writable", param, ctx)
        return path
