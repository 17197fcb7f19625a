"""The plain reader of `tamp plan`'s command line (tampcli/commands/options.py) against click.

Wherever `read_plain` accepts a command line it must give exactly the values click's command
passes to the same function, and it must accept nothing click refuses; a plain command line
and the same one read by click must end the same way (output and exit code)."""
from __future__ import annotations

import random
from pathlib import Path

import click
import pytest

from tampcli.cli import main
from tampcli.commands import plan
from tampcli.commands.options import Argument, Choice, InputFile, Integer, Option, OutputFile, Real, read_plain

DATA = Path(__file__).parent / "data"
DOMAIN = str(DATA / "gripper" / "domain.pddl")
PROBLEM = str(DATA / "gripper" / "p01.pddl")


def click_values(argv: list[str]) -> dict | None:
    """What click passes to `plan.run` for `tamp plan ARGV`, or None where it refuses the line."""
    try:
        with plan.command.make_context("plan", list(argv)) as ctx:
            return dict(ctx.params)
    except (click.exceptions.ClickException, click.exceptions.Exit):
        return None


def candidate_values(kind, tmp: Path) -> list[str]:
    """Good and bad values for an option of this type."""
    if isinstance(kind, Integer):
        return ["3", "0", "1", "-2", "x", "1.5", "1_000", " 7"]
    if isinstance(kind, Real):
        return ["0", "2.5", "1e3", "-1", "nan", "inf", "x", "0.0"]
    if isinstance(kind, Choice):
        return [*kind.choices, "bogus", kind.choices[0].upper()]
    if isinstance(kind, InputFile):
        return [DOMAIN, str(tmp / "missing.pddl"), str(tmp)]
    if isinstance(kind, OutputFile):
        return [str(tmp / "out.txt"), str(tmp), str(tmp / "no-folder" / "out.txt"), str(tmp / "exists.txt")]
    return ["lama", "astar(lmcut())", "hff", "", "-x", "4G", "a=b"]


def random_command_line(rng: random.Random, tmp: Path) -> list[str]:
    options = [p for p in plan.PARAMETERS if isinstance(p, Option)]
    words: list[str] = []
    for _ in range(rng.randrange(0, 5)):
        option = rng.choice(options)
        spelling = rng.choice(list(option.spellings))
        if option.flag or option.on_off:
            words.append(spelling if rng.random() < 0.9 else f"{spelling}=1")
            continue
        value = rng.choice(candidate_values(option.type, tmp))
        form = rng.random()
        if form < 0.6:
            words += [spelling, value]
        elif form < 0.85 and spelling.startswith("--"):
            words.append(f"{spelling}={value}")
        elif form < 0.95:
            words.append(f"{spelling}{value}")       # -Hhff; --plannerlama (unknown)
        else:
            words.append(spelling)                   # no value at the end
    odd = rng.random()
    if odd < 0.04:
        words.insert(rng.randrange(len(words) + 1), rng.choice(["--bogus", "-x", "--", "-h", "--help", "-qH", "-"]))
    files = [DOMAIN, PROBLEM]
    if odd > 0.95:
        files = rng.choice([[DOMAIN], [DOMAIN, PROBLEM, PROBLEM], [DOMAIN, str(tmp / "missing.pddl")],
                            [str(tmp), PROBLEM]])
    for f in files:
        words.insert(rng.randrange(len(words) + 1), f)
    return words


def test_plain_lines_give_what_click_gives_and_nothing_click_refuses(tmp_path):
    (tmp_path / "exists.txt").write_text("old")
    rng = random.Random(20261214)
    accepted = refused_by_click = 0
    for _ in range(3000):
        argv = random_command_line(rng, tmp_path)
        plain = read_plain(argv, plan.PARAMETERS)
        by_click = click_values(argv)
        if by_click is None:
            refused_by_click += 1
            assert plain is None, argv
        elif plain is not None:
            accepted += 1
            assert plain == by_click, argv
            assert [type(v) for v in plain.values()] == [type(by_click[k]) for k in plain], argv
    assert accepted > 1000 and refused_by_click > 300          # both sides of the line are exercised


@pytest.mark.parametrize("argv", [
    [DOMAIN, PROBLEM],
    [DOMAIN, PROBLEM, "-p", "astar", "-H", "lmcut", "-q"],
    [DOMAIN, PROBLEM, "--planner=gbfs", "--heuristic", "hff", "--heuristic", "lmcount", "--lazy", "--preferred"],
    [DOMAIN, PROBLEM, "-p", "lama", "--time-limit", "30", "--memory-limit", "4G", "--seed", "3", "--no-preferred"],
    ["--quiet", DOMAIN, "-w", "2.5", PROBLEM, "--keep-irrelevant", "--strict"],
    [DOMAIN, PROBLEM, "--algorithm", "adaptive", "--tau", "0.5", "--max-samples", "10", "--explain"],
])
def test_what_users_type_is_read_without_click(argv, tmp_path):
    argv = [*argv, "--plan-file", str(tmp_path / "sas_plan"), "-o", str(tmp_path / "run.mcap")]
    assert read_plain(argv, plan.PARAMETERS) == click_values(argv)
    assert read_plain(argv, plan.PARAMETERS) is not None


def test_the_reader_knows_every_parameter_of_the_click_command():
    declared = {p.name for p in plan.PARAMETERS if isinstance(p, Argument)} | {
        p.dest for p in plan.PARAMETERS if isinstance(p, Option)}
    assert declared == {p.name for p in plan.command.params}
    values = read_plain([DOMAIN, PROBLEM], plan.PARAMETERS)
    assert set(values) == declared


def _ended(capsys, argv, plain: bool):
    """stdout, stderr and exit code of `tamp ARGV`, read plainly or by click."""
    from tampcli.commands.group import click_main
    from tampcli.exits import run_to_exit

    with pytest.raises(SystemExit) as exit_info:
        if plain:
            main(argv)
        else:
            run_to_exit(lambda: click_main(argv), argv)
    out = capsys.readouterr()
    return exit_info.value.code, _without_times(out.out), out.err


def _without_times(text: str) -> str:
    return "\n".join(line for line in text.splitlines() if " time " not in line and "/ s" not in line)


@pytest.mark.parametrize("extra", [
    [],                                             # a plan and the statistics
    ["-p", "astar", "-H", "blind", "-q"],
    ["-p", "nosuch"],                               # an unknown planner: a usage error
    ["-p", "astar", "-H", "hff"],                   # refused: an admissible search with an inadmissible heuristic
])
def test_a_plain_line_ends_as_the_click_one(capsys, extra):
    argv = ["plan", DOMAIN, PROBLEM, *extra]
    assert read_plain(argv[1:], plan.PARAMETERS) is not None
    assert _ended(capsys, argv, plain=True) == _ended(capsys, argv, plain=False)


def test_an_input_error_ends_as_the_click_one(capsys, tmp_path):
    broken = tmp_path / "p.pddl"
    broken.write_text("(define (problem p) (:domain gripper-strips) (:objects a b")
    argv = ["plan", DOMAIN, str(broken)]
    plain = _ended(capsys, argv, plain=True)
    assert plain == _ended(capsys, argv, plain=False)
    assert plain[0] == 31 and "p.pddl:1:" in plain[2]
