"""A command's arguments and options as data: click builds the command from them, and a plain
command line is read from them without importing click.

`tamp plan` is what a user (and a benchmark script) runs hundreds of times on small tasks, and
importing click was an eighth of such a run (docs/performance.md). So `tamp plan`'s parameters
are declared here once, in a small vocabulary click understands, and two readers share them:
- `click_command` makes the click command, which every run with --help, a mistake, or anything
  unusual goes through, with click's messages and exit codes;
- `read_plain` reads a command line made only of what every run has (the two files, long or
  short options each given once with a value as the next word or after `=`, flags, repeatable
  options) into the same parameter values click would pass, and returns None for anything else:
  it never reports an error itself, it leaves the command line to click.
tests/test_plain_command_line.py checks, on thousands of command lines, that `read_plain` gives
click's values wherever it accepts one and accepts nothing click refuses.
"""
from __future__ import annotations

import math
import os
import stat


class Text:
    def click(self):
        return None                     # click's default: a string

    def convert(self, value: str):
        return value


class Integer:
    def __init__(self, min: int | None = None):
        self.min = min

    def click(self):
        import click

        return int if self.min is None else click.IntRange(min=self.min)

    def convert(self, value: str):
        number = int(value)
        if self.min is not None and number < self.min:
            raise ValueError(value)
        return number


class Real:
    """A float with an optional lower bound, open (`min_open`) or closed."""

    def __init__(self, min: float, min_open: bool = False):
        self.min = min
        self.min_open = min_open

    def click(self):
        import click

        return click.FloatRange(min=self.min, min_open=self.min_open)

    def convert(self, value: str):
        number = float(value)
        if math.isnan(number) or number < self.min or (self.min_open and number == self.min):
            raise ValueError(value)
        return number


class Choice:
    def __init__(self, choices):
        self.choices = tuple(choices)

    def click(self):
        import click

        return click.Choice(self.choices)

    def convert(self, value: str):
        if value not in self.choices:
            raise ValueError(value)
        return value


class InputFile:
    """An existing, readable file (not a directory)."""

    def click(self):
        import click

        return click.Path(exists=True, dir_okay=False)

    def convert(self, value: str):
        mode = os.stat(value).st_mode          # OSError: missing
        if stat.S_ISDIR(mode) or not os.access(value, os.R_OK):
            raise ValueError(value)
        return value


class OutputFile:
    """A file the command can write at the end (tampcli/commands/paths.py)."""

    def click(self):
        from .paths import OutputPath

        return OutputPath()

    def convert(self, value: str):
        try:
            mode = os.stat(value).st_mode
        except OSError:
            mode = None
        if mode is not None and (stat.S_ISDIR(mode) or not os.access(value, os.W_OK)):
            raise ValueError(value)
        if output_folder_problem(value) is not None:
            raise ValueError(value)
        return value


def output_folder_problem(path: str) -> str | None:
    """Why the folder of `path` would not take the file at the end, or None."""
    folder = os.path.dirname(os.path.realpath(path)) or "."
    if not os.path.isdir(folder):
        return f"{path}: the folder {folder} does not exist"
    if not os.access(folder, os.W_OK | os.X_OK):
        return f"{path}: the folder {folder} is not writable"
    return None


class Argument:
    def __init__(self, name: str, type):
        self.name = name
        self.type = type

    def decorator(self):
        import click

        return click.argument(self.name, type=self.type.click())


class Option:
    """`names`: the option's spellings (`-p`, `--planner`), or one `--on/--off` pair for a
    boolean that may also be left unset; `dest`: the parameter's name when it is not the long
    spelling's. `flag`: takes no value; `multiple`: may be repeated, collected in a tuple."""

    def __init__(self, *names: str, dest: str | None = None, type=None, default=None, flag: bool = False,
                 multiple: bool = False, metavar: str | None = None, help: str = "", show_default: bool = False):
        self.names = names
        self.type = type or Text()
        self.default = default
        self.flag = flag
        self.multiple = multiple
        self.metavar = metavar
        self.help = help
        self.show_default = show_default
        self.named_dest = dest
        self.on_off = "/" in names[0]
        if self.on_off:
            self.on, self.off = names[0].split("/")
            self.spellings = {self.on: True, self.off: False}
            first_long = self.on
        else:
            self.spellings = {name: True for name in names}
            first_long = next((name for name in names if name.startswith("--")), names[0])   # click's rule
        self.dest = dest or first_long.lstrip("-").replace("-", "_").lower()

    def decorator(self):
        import click

        declared = (*self.names, self.named_dest) if self.named_dest else self.names
        extra = {}
        if self.flag:
            extra["is_flag"] = True
        elif not self.on_off:
            click_type = self.type.click()
            if click_type is not None:
                extra["type"] = click_type
            if self.metavar:
                extra["metavar"] = self.metavar
        if self.multiple:
            extra["multiple"] = True
        if self.show_default:
            extra["show_default"] = True
        return click.option(*declared, default=self.default, help=self.help, **extra)


def with_parameters(callback, parameters):
    """`callback` with click's decorators for `parameters`, in their order on the command line."""
    for parameter in reversed(parameters):
        callback = parameter.decorator()(callback)
    return callback


def click_command(name: str, callback, parameters):
    """The click command running `callback` with `parameters`; its help is the callback's docstring."""
    import click

    return click.command(name)(with_parameters(callback, parameters))


def read_plain(argv: list[str], parameters) -> dict | None:
    """The parameter values of a plain command line (see the module's docstring), or None."""
    arguments = [p for p in parameters if isinstance(p, Argument)]
    options = [p for p in parameters if isinstance(p, Option)]
    by_spelling = {spelling: option for option in options for spelling in option.spellings}
    values: dict = {}
    given: dict = {}
    positional: list[str] = []
    words = iter(argv)
    for word in words:
        if not word.startswith("-"):
            positional.append(word)
            continue
        # --name=VALUE or a spelling alone: -pVALUE and -qH (which click reads too) are unknown here
        spelling, equals, value = word.partition("=") if word.startswith("--") else (word, "", "")
        option = by_spelling.get(spelling)
        if option is None or (option.dest in given and not option.multiple):
            return None
        if option.flag or option.on_off:
            if equals:
                return None
            given[option.dest] = option.spellings[spelling]
            continue
        if not equals:
            value = next(words, None)
            if value is None:
                return None
        if not value or value.startswith("-"):
            return None
        try:
            converted = option.type.convert(value)
        except (ValueError, OSError):
            return None
        if option.multiple:
            given.setdefault(option.dest, []).append(converted)
        else:
            given[option.dest] = converted
    if len(positional) != len(arguments):
        return None
    for argument, value in zip(arguments, positional):
        try:
            values[argument.name] = argument.type.convert(value)
        except (ValueError, OSError):
            return None
    for option in options:
        if option.dest in given:
            value = given[option.dest]
            values[option.dest] = tuple(value) if option.multiple else value
        elif option.multiple:
            values[option.dest] = ()
        elif option.flag:
            values[option.dest] = bool(option.default)
        else:
            values[option.dest] = option.default
    return values
