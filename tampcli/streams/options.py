"""The stream options of `tamp plan` and when they apply: all that a classical `tamp plan` imports
of the stream machinery (tampcli/streams/cli.py, which runs the streams, imports much more)."""
from __future__ import annotations

import os

from ..commands.options import Choice, InputFile, Integer, Option, Real, with_parameters
from .algorithms import ALGORITHMS

STREAM_FILE_NAMES = ("stream.pddl", "streams.pddl")
CODE_FILE_NAMES = ("streams.py", "stream.py")

# the options of stream planning (tampcli/commands/options.py: data for click and the plain reader)
STREAM_OPTIONS = (
    Option("--algorithm", type=Choice(sorted(ALGORITHMS)),
           help="Plan with streams (PDDLStream), with this algorithm (default focused when a "
                "stream file is found next to the domain)."),
    Option("--streams", metavar="FILE.py|MODULE",
           help="The stream code (default: streams.py next to the domain)."),
    Option("--stream-file", type=InputFile(),
           help="The stream declarations (default: stream.pddl next to the domain)."),
    Option("--tau", type=Real(min=0, min_open=True), default=1.0, show_default=True,
           help="Adaptive algorithm: a binding that failed n times is sampled with p ~ exp(-n / tau)."),
    Option("--max-samples", type=Integer(min=1), metavar="N", help="Stop after N stream calls."),
    Option("--explain", flag=True, default=False, help="Print the skeletons tried and per-stream statistics."),
    Option("--motion-planner", metavar="NAME",
           help="Robot problems: OMPL's geometric planner for the motion streams (default rrtconnect; "
                "`tamp planners` lists them: rrt, rrtstar, prm, prmstar, bitstar, kpiece1 ...)."),
    Option("--motion-time", type=Real(min=0, min_open=True), metavar="SECONDS",
           help="Robot problems: the time limit of one motion query (default 2)."),
    Option("--gui", flag=True, default=False, help="Robot problems: show the pybullet world while planning (needs a display)."),
)


def stream_options(command):
    """The stream options as a decorator for a click command."""
    return with_parameters(command, STREAM_OPTIONS)


def wants_streams(domain: str, algorithm: str | None, streams: str | None, stream_file: str | None) -> bool:
    """Plan with streams when asked to, or when the convention's stream file and code are next to the domain."""
    if algorithm or streams or stream_file:
        return True
    folder = os.path.dirname(domain)
    return any(os.path.isfile(os.path.join(folder, n)) for n in STREAM_FILE_NAMES) and any(
        os.path.isfile(os.path.join(folder, n)) for n in CODE_FILE_NAMES)
