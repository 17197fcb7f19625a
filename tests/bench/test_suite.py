"""Suite files (tampcli/bench/suite.py): the runs they ask for, and worded errors for the rest."""
from __future__ import annotations

from pathlib import Path

import pytest
from bench_support import SMOKE

from tampcli import exitcodes
from tampcli.bench.suite import SuiteError, domain_of, load_suite


def write(tmp_path, text: str, files=("d/domain.pddl", "d/p01.pddl", "d/p02.pddl")):
    for name in files:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("(define)")
    path = tmp_path / "suite.toml"
    path.write_text(text)
    return str(path)


def test_the_smoke_suite_asks_for_three_problems_two_configurations_one_seed():
    suite = load_suite(str(SMOKE))
    assert [p.name for p in suite.problems] == ["blocks/p01.pddl", "blocks/p02.pddl", "gripper/p01.pddl"]
    assert [(c.name, c.planner) for c in suite.configs] == [("lama-first", "lama-first"),
                                                            ("astar-lmcut", "astar(lmcut())")]
    assert len(suite.runs()) == 6 and suite.time_limit == 60 and suite.memory_limit == "2G"


def test_repetitions_are_seeds_from_zero_and_peers_follow_the_configurations(tmp_path):
    suite = load_suite(write(tmp_path, 'problems = ["d/*.pddl"]\nrepetitions = 3\n[configs]\na = "gbfs"\n'
                                       '[configs.b]\nplanner = "astar"\nargs = ["--keep-irrelevant"]\n'
                                       '[peers.fd]\ncommand = "fd {domain} {problem} {plan}"\n'
                                       'expansions = "Expanded (\\\\d+)"\n'))
    assert suite.seeds == [0, 1, 2]
    assert [(c.name, c.peer, c.definition) for c in suite.configs] == [
        ("a", False, "gbfs"), ("b", False, "astar --keep-irrelevant"), ("fd", True, "fd {domain} {problem} {plan}")]
    assert [p.name for p in suite.problems] == ["d/p01.pddl", "d/p02.pddl"]    # the domain file is no problem
    assert len(suite.runs()) == 2 * 3 * 3


def test_a_problem_finds_the_domain_file_that_benchmark_collections_name_for_it(tmp_path):
    for name in ("domain.pddl", "domain-p01.pddl", "p02-domain.pddl", "p01.pddl", "p02.pddl", "p03.pddl"):
        (tmp_path / name).write_text("")
    assert domain_of(str(tmp_path / "p01.pddl")) == str(tmp_path / "domain-p01.pddl")
    assert domain_of(str(tmp_path / "p02.pddl")) == str(tmp_path / "p02-domain.pddl")
    assert domain_of(str(tmp_path / "p03.pddl")) == str(tmp_path / "domain.pddl")


@pytest.mark.parametrize("text, words", [
    ('problems = ["d/*.pddl"\n', "not valid TOML"),
    ('problems = ["x/*.pddl"]\n[configs]\na = "gbfs"\n', "'x/*.pddl' matches no problem file"),
    ('problems = ["d/*.pddl"]\n', "no configurations"),
    ('problems = ["d/*.pddl"]\ntime_limt = 3\n[configs]\na = "gbfs"\n', "unknown key 'time_limt'"),
    ('problems = ["d/*.pddl"]\ntime_limit = -1\n[configs]\na = "gbfs"\n', "time_limit = -1"),
    ('problems = ["d/*.pddl"]\nmemory_limit = "lots"\n[configs]\na = "gbfs"\n', "memory_limit = 'lots'"),
    ('problems = ["d/*.pddl"]\nseeds = [1, 1]\n[configs]\na = "gbfs"\n', "a seed is repeated"),
    ('problems = ["d/*.pddl"]\nseeds = [1]\nrepetitions = 2\n[configs]\na = "gbfs"\n', "not both"),
    ('problems = ["d/*.pddl"]\n[peers.fd]\ncommand = "fd {dommain}"\n', "unknown placeholder {dommain}"),
    ('problems = ["d/*.pddl"]\n[peers.fd]\ncommand = "fd"\nexpansions = "\\\\d+"\n', "with one group"),
    ('problems = ["d/*.pddl"]\n[configs]\nfd = "gbfs"\n[peers.fd]\ncommand = "fd"\n', "exists already"),
    ('problems = ["d/*.pddl"]\n[configs.a]\nplanner = "gbfs"\nargz = []\n', "unknown key 'configs.a.argz'"),
])
def test_a_bad_suite_is_an_input_error_naming_what_is_wrong(tmp_path, text, words):
    path = write(tmp_path, text)
    with pytest.raises(SuiteError) as error:
        load_suite(path)
    assert words in str(error.value) and str(error.value).startswith(path)
    assert error.value.exit_code == exitcodes.INPUT_ERROR


def test_a_problem_without_a_domain_file_is_named(tmp_path):
    path = write(tmp_path, 'problems = ["d/*.pddl"]\n[configs]\na = "gbfs"\n', files=("d/p01.pddl",))
    with pytest.raises(SuiteError, match="p01.pddl has no domain file beside it"):
        load_suite(path)


def test_two_problems_of_one_name_are_refused(tmp_path):
    path = write(tmp_path, 'problems = ["a/d/*.pddl", "b/d/*.pddl"]\n[configs]\nx = "gbfs"\n',
                 files=("a/d/domain.pddl", "a/d/p01.pddl", "b/d/domain.pddl", "b/d/p01.pddl"))
    with pytest.raises(SuiteError, match="two problems are named d/p01.pddl"):
        load_suite(path)


def test_a_generator_gives_a_problem_per_size_beside_the_problem_files(tmp_path):
    suite = load_suite(write(tmp_path, 'problems = ["d/*.pddl"]\nseeds = [0, 1]\n[configs]\na = "gbfs"\n'
                                       '[generate.family]\ncommand = "{python} gen.py {size} {seed} {folder}"\n'
                                       'sizes = [2, 1]\nproblem = "p.pddl"\n'))
    assert [(p.name, p.domain_name, p.size) for p in suite.problems] == [
        ("d/p01.pddl", "d", None), ("d/p02.pddl", "d", None), ("family/n1", "family", 1), ("family/n2", "family", 2)]
    generator = suite.problems[2].generator
    assert (generator.problem, generator.domain, generator.cwd) == ("p.pddl", "domain.pddl", str(tmp_path))
    assert len(suite.runs()) == 4 * 2


@pytest.mark.parametrize("table, words", [
    ('command = "gen {size} {seed} {folder} {n}"\nsizes = [1]', "unknown placeholder {n}"),
    ('command = "gen {size} {seed}"\nsizes = [1]', "must write into {folder}"),
    ('command = "gen {folder}"\nsizes = [1, 1]', "sizes = [1, 1]: give a list of different whole numbers"),
    ('command = "gen {folder}"', "sizes = None"),
    ('command = "gen {folder}"\nsizes = [1]\nscenes = 3', "unknown key 'generate.g.scenes'"),
])
def test_a_bad_generator_is_an_input_error_naming_what_is_wrong(tmp_path, table, words):
    path = write(tmp_path, f'[configs]\na = "gbfs"\n[generate.g]\n{table}\n')
    with pytest.raises(SuiteError) as error:
        load_suite(path)
    assert words in str(error.value)


def test_the_rearrange_suite_asks_for_sizes_one_to_eight_ten_seeds_each():
    suite = load_suite(str(SMOKE.parent / "rearrange.toml"))
    assert [(p.name, p.size) for p in suite.problems] == [(f"rearrange/n{n}", n) for n in range(1, 9)]
    assert suite.seeds == list(range(10)) and suite.run_files
    assert Path(suite.problems[0].generator.cwd, "../rearrange/generate.py").is_file()
