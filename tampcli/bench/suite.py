"""A benchmark suite, read from TOML: the problems (globs, or a generator's command and sizes),
the planner configurations (`tamp plan -p` expressions, or peers' commands), the limits and the
seeds; and the runs it asks for, one per (problem, configuration, seed). docs/bench.md documents
the keys.
"""
from __future__ import annotations

import glob
import os
import re
import shlex
import sys
from dataclasses import dataclass, field
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:                               # Python 3.10: the same parser, from PyPI
    import tomli as tomllib

from ..lang.errors import TampError
from ..search.limits import parse_memory as memory_bytes   # as `tamp plan --memory-limit` reads sizes

TOP_KEYS = {"name", "problems", "time_limit", "memory_limit", "seeds", "repetitions", "configs", "peers",
            "run_files", "validate_args", "generate"}
PEER_KEYS = {"command", "expansions"}
GENERATE_KEYS = {"command", "sizes", "problem", "domain"}
GENERATE_PLACEHOLDERS = {"python", "size", "seed", "folder"}
CONFIG_KEYS = {"planner", "args"}
PLACEHOLDERS = {"python", "domain", "problem", "plan", "seed", "time_limit", "memory_limit", "memory_mb"}
DEFAULT_TIME_LIMIT = 300.0
DEFAULT_MEMORY_LIMIT = "2G"
# what `tamp plan` prints about the search; a peer names its own (the `expansions` key)
TAMP_EXPANSIONS = r"^expanded\s+([\d,]+)\s*$"


class SuiteError(TampError):
    """A suite file that cannot be used: input error (exit 31), naming the file and the key."""


@dataclass(frozen=True)
class Config:
    """One planner configuration: `tamp plan -p planner *args`, or a peer's command template."""
    name: str
    planner: str                      # the -p expression, or the peer's command with {placeholders}
    args: tuple[str, ...] = ()        # more `tamp plan` options (tamp configurations only)
    peer: bool = False
    expansions: str | None = None     # regex with one group: the expansions in the command's output

    @property
    def definition(self) -> str:
        """What the results file records of the configuration, to tell a changed one on resume."""
        return " ".join([self.planner, *self.args])


@dataclass(frozen=True)
class Generator:
    """A command that writes a problem of a size for a seed into a folder (its placeholders are
    GENERATE_PLACEHOLDERS), run from the suite's folder; the files it writes there."""
    command: str
    cwd: str
    problem: str = "problem.pddl"
    domain: str = "domain.pddl"


@dataclass(frozen=True)
class Problem:
    name: str                         # "<folder>/<file>", or "<generator>/n<size>": unique in a suite
    domain_name: str                  # the folder, or the generator's name: the report's domain
    problem: str                      # absolute paths; of a generated problem, its generator's file names
    domain: str
    size: int | None = None           # a generated problem's size
    generator: Generator | None = None


@dataclass(frozen=True)
class Run:
    """One run: everything a worker needs, on this machine or another that sees the same files."""
    problem: Problem
    config: Config
    seed: int
    time_limit: float
    memory_limit: str
    run_files: bool = False
    validate_args: tuple[str, ...] = ()

    @property
    def key(self) -> tuple[str, str, int]:
        return (self.problem.name, self.config.name, self.seed)


@dataclass
class Suite:
    path: str
    name: str
    problems: list[Problem]
    configs: list[Config]
    seeds: list[int]
    time_limit: float = DEFAULT_TIME_LIMIT
    memory_limit: str = DEFAULT_MEMORY_LIMIT
    run_files: bool = False
    validate_args: tuple[str, ...] = field(default_factory=tuple)

    def runs(self) -> list[Run]:
        return [Run(p, c, s, self.time_limit, self.memory_limit, self.run_files, self.validate_args)
                for p in self.problems for c in self.configs for s in self.seeds]


def load_suite(path: str) -> Suite:
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise SuiteError(f"{path}: error: not valid TOML: {exc}") from None
    except OSError as exc:
        raise SuiteError(f"{path}: error: cannot read it: {exc.strerror or exc}") from None
    folder = Path(path).resolve().parent

    def fail(message: str, hint: str | None = None):
        raise SuiteError(f"{path}: error: {message}" + (f"\n  hint: {hint}" if hint else ""))

    _known(doc, TOP_KEYS, "", fail)
    generated = _generated(doc.get("generate", {}), folder, fail)
    problems = _problems(doc.get("problems"), folder, fail) if "problems" in doc or not generated else []
    taken = {p.name for p in problems} & {p.name for p in generated}
    if taken:
        fail(f"generate: {', '.join(sorted(taken))} is the name of a problem file too", "rename the generator")
    problems = sorted(problems + generated, key=lambda p: p.name)
    configs = _configs(doc, fail)
    seeds = _seeds(doc, fail)
    time_limit = doc.get("time_limit", DEFAULT_TIME_LIMIT)
    if not isinstance(time_limit, (int, float)) or isinstance(time_limit, bool) or time_limit <= 0:
        fail(f"time_limit = {time_limit!r}: give seconds, a number > 0")
    memory_limit = str(doc.get("memory_limit", DEFAULT_MEMORY_LIMIT))
    try:
        memory_bytes(memory_limit)
    except ValueError:
        fail(f"memory_limit = {memory_limit!r}: give a size such as \"2G\" or \"500M\"")
    validate_args = doc.get("validate_args", [])
    if not isinstance(validate_args, list) or not all(isinstance(a, str) for a in validate_args):
        fail("validate_args: give a list of strings (more `tamp validate` options)")
    return Suite(path=str(path), name=str(doc.get("name", Path(path).stem)), problems=problems, configs=configs,
                 seeds=seeds, time_limit=float(time_limit), memory_limit=memory_limit,
                 run_files=bool(doc.get("run_files", False)), validate_args=tuple(validate_args))


def _known(table: dict, keys: set[str], where: str, fail) -> None:
    unknown = sorted(set(table) - keys)
    if unknown:
        fail(f"unknown key{'s' * (len(unknown) > 1)} {', '.join(repr(where + k) for k in unknown)}",
             f"the keys are {', '.join(sorted(keys))} (docs/bench.md)")


def _problems(patterns, folder: Path, fail) -> list[Problem]:
    if isinstance(patterns, str):
        patterns = [patterns]
    if not patterns or not isinstance(patterns, list) or not all(isinstance(p, str) for p in patterns):
        fail("problems: give a list of globs of problem files, relative to the suite file (or a [generate.NAME] "
             "table)", 'problems = ["../tests/data/gripper/p0[12].pddl"]')
    found: dict[str, Problem] = {}
    for pattern in patterns:
        files = sorted(f for f in glob.glob(str(folder / pattern), recursive=True)
                       if os.path.isfile(f) and "domain" not in os.path.basename(f))
        if not files:
            fail(f"problems: {pattern!r} matches no problem file (domain files are left out)")
        for file in files:
            file = os.path.abspath(file)
            domain = domain_of(file)
            if domain is None:
                fail(f"problems: {file} has no domain file beside it",
                     "one of domain.pddl, domain-<problem>.pddl, <problem>-domain.pddl, domain_<problem>.pddl")
            parent = os.path.basename(os.path.dirname(file))
            problem = Problem(f"{parent}/{os.path.basename(file)}", parent, file, domain)
            other = found.get(problem.name)
            if other is not None and other.problem != file:
                fail(f"problems: two problems are named {problem.name}: {other.problem} and {file}",
                     "a problem is named by its folder and file: rename a folder")
            found[problem.name] = problem
    return sorted(found.values(), key=lambda p: p.name)


def domain_of(problem: str) -> str | None:
    """The domain file of a problem file, as benchmark collections name them."""
    folder, file = os.path.split(problem)
    stem, suffix = os.path.splitext(file)
    for name in (f"domain-{stem}", f"{stem}-domain", f"domain_{stem}", "domain"):
        candidate = os.path.join(folder, name + suffix)
        if os.path.isfile(candidate):
            return candidate
    return None


def _generated(generators, folder: Path, fail) -> list[Problem]:
    """The problems of [generate.NAME] tables: NAME/n<size> for each of its sizes."""
    if not isinstance(generators, dict):
        fail("generate: give tables, [generate.NAME] command = \"... {size} {seed} {folder}\" and sizes = [...]")
    out = []
    for name, value in generators.items():
        where = f"generate.{name}"
        if not isinstance(value, dict) or not isinstance(value.get("command"), str):
            fail(f"{where}: give command = \"... {{size}} {{seed}} {{folder}}\" and sizes = [1, 2, ...]")
        _known(value, GENERATE_KEYS, f"{where}.", fail)
        _check_command(value["command"], f"{where}.command", GENERATE_PLACEHOLDERS, fail)
        if "{folder}" not in value["command"]:
            fail(f"{where}.command: it must write into {{folder}}, the run's folder, and does not name it")
        sizes = value.get("sizes")
        if not isinstance(sizes, list) or not sizes or not all(isinstance(n, int) and not isinstance(n, bool)
                                                                for n in sizes) or len(set(sizes)) != len(sizes):
            fail(f"{where}.sizes = {sizes!r}: give a list of different whole numbers")
        files = {key: value.get(key, default) for key, default in (("problem", "problem.pddl"),
                                                                    ("domain", "domain.pddl"))}
        if not all(isinstance(f, str) and f for f in files.values()):
            fail(f"{where}: problem and domain are the names of the files the command writes in {{folder}}")
        generator = Generator(value["command"], str(folder), **files)
        out += [Problem(f"{name}/n{n}", name, generator.problem, generator.domain, n, generator) for n in sizes]
    return out


def _check_command(command: str, where: str, placeholders: set[str], fail) -> None:
    """A command template splits like a shell line and uses only the placeholders it may."""
    used = set(re.findall(r"{(\w+)}", command))
    if used - placeholders:
        fail(f"{where}: unknown placeholder{'s' * (len(used - placeholders) > 1)} "
             f"{', '.join('{' + p + '}' for p in sorted(used - placeholders))}",
             f"the placeholders are {', '.join('{' + p + '}' for p in sorted(placeholders))}")
    try:
        shlex.split(command)
    except ValueError as exc:
        fail(f"{where}: {exc}")


def _configs(doc: dict, fail) -> list[Config]:
    configs = doc.get("configs", {})
    peers = doc.get("peers", {})
    if not isinstance(configs, dict) or not isinstance(peers, dict):
        fail("configs and peers are tables: [configs] name = \"expression\", [peers.name] command = \"...\"")
    out = []
    for name, value in configs.items():
        if isinstance(value, str):
            out.append(Config(name, value))
        elif isinstance(value, dict):
            _known(value, CONFIG_KEYS, f"configs.{name}.", fail)
            args = value.get("args", [])
            if not isinstance(value.get("planner"), str) or not isinstance(args, list) \
                    or not all(isinstance(a, str) for a in args):
                fail(f"configs.{name}: give planner = \"expression\" and args = [\"--option\", ...]")
            out.append(Config(name, value["planner"], tuple(args)))
        else:
            fail(f"configs.{name}: give a `tamp plan -p` expression (a string) or a table with planner and args")
    for name, value in peers.items():
        if name in configs:
            fail(f"peers.{name}: a configuration of that name exists already")
        if not isinstance(value, dict) or not isinstance(value.get("command"), str):
            fail(f"peers.{name}: give command = \"... {{domain}} {{problem}} ... {{plan}}\"")
        _known(value, PEER_KEYS, f"peers.{name}.", fail)
        _check_command(value["command"], f"peers.{name}.command", PLACEHOLDERS, fail)
        expansions = value.get("expansions")
        if expansions is not None:
            try:
                if re.compile(expansions).groups != 1:
                    raise re.error("needs exactly one group, the number")
            except re.error as exc:
                fail(f"peers.{name}.expansions: not a regular expression with one group: {exc}")
        out.append(Config(name, value["command"], peer=True, expansions=expansions))
    if not out:
        fail("no configurations: give [configs] (tamp plan -p expressions) or [peers.NAME] (commands)")
    return out


def _seeds(doc: dict, fail) -> list[int]:
    if "seeds" in doc and "repetitions" in doc:
        fail("give seeds or repetitions, not both")
    if "repetitions" in doc:
        n = doc["repetitions"]
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            fail(f"repetitions = {n!r}: give a whole number >= 1 (seeds 0 .. n-1)")
        return list(range(n))
    seeds = doc.get("seeds", [0])
    if not isinstance(seeds, list) or not seeds or not all(isinstance(s, int) and not isinstance(s, bool)
                                                            for s in seeds):
        fail(f"seeds = {seeds!r}: give a list of whole numbers")
    if len(set(seeds)) != len(seeds):
        fail(f"seeds = {seeds!r}: a seed is repeated")
    return seeds
