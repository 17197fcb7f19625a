"""The stream options of `tamp plan` and when they apply: all that a classical `tamp plan` imports
of the stream machinery (tampcli/streams/cli.py, which runs the streams, imports much more)."""
from __future__ import annotations

import os

import click

from .algorithms import ALGORITHMS

STREAM_FILE_NAMES = ("stream.pddl", "streams.pddl")
CODE_FILE_NAMES = ("streams.py", "stream.py")


def stream_options(command):
    """The options of stream planning, as a decorator for a click command."""
    options = [
        click.option("--algorithm", type=click.Choice(sorted(ALGORITHMS)), default=None,
                     help="Plan with streams (PDDLStream), with this algorithm (default focused when a "
                          "stream file is found next to the domain)."),
        click.option("--streams", "streams", default=None, metavar="FILE.py|MODULE",
                     help="The stream code (default: streams.py next to the domain)."),
        click.option("--stream-file", default=None, type=click.Path(exists=True, dir_okay=False),
                     help="The stream declarations (default: stream.pddl next to the domain)."),
        click.option("--tau", type=click.FloatRange(min=0, min_open=True), default=1.0, show_default=True,
                     help="Adaptive algorithm: a binding that failed n times is sampled with p ~ exp(-n / tau)."),
        click.option("--max-samples", type=click.IntRange(min=1), default=None, metavar="N",
                     help="Stop after N stream calls."),
        click.option("--explain", is_flag=True, default=False,
                     help="Print the skeletons tried and per-stream statistics."),
        click.option("--motion-planner", default=None, metavar="NAME",
                     help="Robot problems: OMPL's geometric planner for the motion streams (default rrtconnect; "
                          "`tamp planners` lists them: rrt, rrtstar, prm, prmstar, bitstar, kpiece1 ...)."),
        click.option("--motion-time", type=click.FloatRange(min=0, min_open=True), default=None, metavar="SECONDS",
                     help="Robot problems: the time limit of one motion query (default 2)."),
        click.option("--gui", is_flag=True, default=False,
                     help="Robot problems: show the pybullet world while planning (needs a display)."),
    ]
    for option in reversed(options):
        command = option(command)
    return command


def wants_streams(domain: str, algorithm: str | None, streams: str | None, stream_file: str | None) -> bool:
    """Plan with streams when asked to, or when the convention's stream file and code are next to the domain."""
    if algorithm or streams or stream_file:
        return True
    folder = os.path.dirname(domain)
    return any(os.path.isfile(os.path.join(folder, n)) for n in STREAM_FILE_NAMES) and any(
        os.path.isfile(os.path.join(folder, n)) for n in CODE_FILE_NAMES)
