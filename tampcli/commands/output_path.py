"""The click type of every output-file option: refuses, while the command line is read, a path
that could not be written at the end (an empty name, a missing or read-only folder, a
directory), so an hour of planning is never lost to a typo in `--plan-file`; and the check that
no output would overwrite an input of the same command."""
from __future__ import annotations

import os

import click


class OutputPath(click.Path):
    def __init__(self):
        super().__init__(dir_okay=False, writable=True)

    def convert(self, value, param, ctx):
        if not str(value).strip():
            self.fail("an empty file name", param, ctx)
        path = super().convert(value, param, ctx)
        folder = os.path.dirname(os.path.realpath(path)) or "."
        if not os.path.isdir(folder):
            self.fail(f"{path}: the folder {folder} does not exist", param, ctx)
        if not os.access(folder, os.W_OK | os.X_OK):
            self.fail(f"{path}: the folder {folder} is not writable", param, ctx)
        return path


def refuse_overwriting(outputs: dict, inputs) -> None:
    """A usage error (exit 2, before any work) if an output (option -> path, None when not given)
    is one of the `inputs` or another output: the file planned on would be lost."""
    from ..lang.errors import UsageError

    def same(a, b) -> bool:
        try:
            return os.path.samefile(a, b)
        except OSError:             # one of them does not exist (yet)
            return os.path.realpath(a) == os.path.realpath(b)

    given = [(option, path) for option, path in outputs.items() if path is not None]
    for option, path in given:
        for source in inputs:
            if same(path, source):
                raise UsageError(f"{option} {path}: that is an input of this command ({source}); "
                                 "writing it would overwrite it")
    for i, (option, path) in enumerate(given):
        for other, other_path in given[i + 1:]:
            if same(path, other_path):
                raise UsageError(f"{option} and {other} name the same file, {path}")
