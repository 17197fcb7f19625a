"""The stream protocol (how code is called), binding code by name, file conventions, named values."""
from __future__ import annotations

import dataclasses
import random
import types

import pytest

from streams_helpers import EXAMPLES
from tampcli.lang import SourceError, parse_text
from tampcli.lang.errors import UsageError
from tampcli.streams.stream_code import bind, find_files, python_name
from tampcli.streams.protocol import Code, Sampler, StreamCodeError, number, truth
from tampcli.streams.values import Origin, ValueTable, from_json, to_json


def sampler(target, n_outputs=1, inputs=(), **kw) -> Sampler:
    return Sampler(Code.of("s", target, getattr(target, "__name__", "s")), inputs, n_outputs, **kw)


def test_a_generator_yields_one_output_per_call_and_ends_exhausted():
    def gen(x):
        yield x + 1
        yield None          # an attempt that made nothing
        yield x + 2

    s = sampler(gen, inputs=(10,))
    assert s.draw() == [(11,)]
    assert s.draw() == []
    assert not s.exhausted
    assert s.draw() == [(12,)]
    assert s.draw() == [] and s.exhausted


def test_a_single_output_that_is_a_tuple_stays_one_value():
    s = sampler(lambda: iter([(1.0, 2.0)]))
    assert s.draw() == [((1.0, 2.0),)]


def test_several_outputs_come_as_a_tuple_and_a_wrong_size_is_an_error():
    assert sampler(lambda: iter([(1, 2)]), n_outputs=2).draw() == [(1, 2)]
    with pytest.raises(StreamCodeError, match="2 outputs"):
        sampler(lambda: iter([(1, 2, 3)]), n_outputs=2).draw()


def test_a_plain_function_is_called_once():
    calls = []

    def ik(p):
        calls.append(p)
        return (p, 2.5)

    s = sampler(ik, inputs=(3,))
    assert s.draw() == [((3, 2.5),)]
    assert s.exhausted and s.draw() == [] and calls == [3]


def test_a_class_samples_with_next_and_batch():
    class Grasps:
        def __init__(self, block):
            self.left = [f"{block}-top", f"{block}-side", f"{block}-bottom"]

        def next(self):
            if not self.left:
                raise StopIteration
            return self.left.pop(0)

        def batch(self, n):
            out, self.left = self.left[:n], self.left[n:]
            return out

    s = sampler(Grasps, inputs=("a",))
    assert s.draw() == [("a-top",)]
    assert s.draw_batch(5) == [("a-side",), ("a-bottom",)]
    assert s.draw() == [] and s.exhausted


def test_code_gets_rng_and_fluents_only_when_it_asks():
    seen = {}

    def with_both(x, fluents, rng):
        seen.update(fluents=fluents, rng=rng)
        return True

    rng = random.Random(0)
    assert truth(Code.of("t", with_both, "with_both"), (1,), fluents=[("at", 1)], rng=rng)
    assert seen == {"fluents": [("at", 1)], "rng": rng}
    assert truth(Code.of("t", lambda x: x > 0, "positive"), (1,), fluents=[("at", 1)], rng=rng)


def test_errors_in_code_name_the_stream_and_its_inputs():
    def broken(x):
        raise ValueError("no IK")

    with pytest.raises(StreamCodeError, match=r"broken\(7\) for 'ik' raised ValueError: no IK"):
        Sampler(Code.of("ik", broken, "broken"), (7,), 1).draw()
    def hungry(x):
        raise MemoryError

    # memory running out inside stream code is the memory limit (exit 22), not an error of the code
    with pytest.raises(MemoryError):
        Sampler(Code.of("ik", hungry, "hungry"), (7,), 1).draw()
    with pytest.raises(MemoryError):
        truth(Code.of("t", hungry, "hungry"), (1,))

    def hungry_later(x):
        yield x
        raise MemoryError

    later = Sampler(Code.of("ik", hungry_later, "hungry_later"), (7,), 1)
    assert later.draw() == [(7,)]
    with pytest.raises(MemoryError):
        later.draw()
    with pytest.raises(StreamCodeError, match="not a number"):
        number(Code.of("dist", lambda: "far", "dist"), ())


STREAMS = parse_text("""(define (stream s)
  (:stream Sample-Pose :inputs (?b) :domain (block ?b) :outputs (?p) :certified (pose ?b ?p))
  (:stream test-free :inputs (?p) :domain (pose ?b ?p) :certified (free ?p))
  (:function (dist ?p) (pose ?b ?p)))""", "s.pddl", grammar="stream")


def test_code_is_found_by_name_without_case_and_dashes_or_in_STREAMS():
    module = types.ModuleType("m")
    module.SAMPLE_POSE = lambda b: iter(())
    module.STREAMS = {"test-free": lambda p: True}
    module.dist = lambda p: 1.0
    bound = bind(STREAMS, module)
    assert bound.streams["sample-pose"].python_name == "SAMPLE_POSE"
    assert bound.streams["test-free"].python_name == "STREAMS['test-free']"
    assert python_name("plan-free-motion") == "plan_free_motion"


def test_missing_code_is_a_located_error_for_every_declaration():
    with pytest.raises(SourceError) as info:
        bind(STREAMS, types.ModuleType("empty"))
    messages = [d.message for d in info.value.diagnostics]
    assert len(messages) == 3
    assert "stream 'sample-pose' has no code in empty" in messages[0]
    assert info.value.diagnostics[0].hint.startswith("define sample_pose(...)")
    assert info.value.diagnostics[0].loc.line == 2


def test_files_are_found_next_to_the_domain(tmp_path):
    files = find_files(EXAMPLES / "point-robot" / "domain.pddl", "p.pddl")
    assert files.stream.name == "stream.pddl" and files.code.endswith("streams.py")
    (tmp_path / "domain.pddl").write_text("")
    (tmp_path / "mine.py").write_text('STREAM_FILE = "declared.pddl"\n')
    assert find_files(tmp_path / "domain.pddl", streams=str(tmp_path / "mine.py")).stream == tmp_path / "declared.pddl"
    with pytest.raises(UsageError, match="no stream code next to"):
        find_files(tmp_path / "domain.pddl")


def test_values_get_stable_names_and_are_made_once():
    table = ValueTable()
    table.add_initial("p1", (0.0, 0.0))
    origin = Origin("sample-pose", ("a",))
    first = table.made((5.0, 0.0), "?p", origin, 1)
    assert first.name == "p2"                               # p1 belongs to the problem
    assert table.made((5.0, 0.0), "?p", origin, 1) is first  # the same value, the same object
    assert table.made((0.0, 0.0), "?p", origin, 1).name == "p1"
    assert table.made([1, 2], "?p", origin, 1).name == "p3"  # unhashable: always new
    assert table.made(1, "?q", origin, 1) is not table.made(1.0, "?q", origin, 1)
    placeholder = table.optimistic(("k", 0), "?p", origin, 1)
    assert placeholder.name == "#p1" and placeholder.optimistic
    assert table.optimistic(("k", 0), "?p", origin, 1) is placeholder


def test_real_names_follow_the_table_as_it_grows_and_leave_placeholders_out():
    table = ValueTable()
    table.add_initial("b1")
    origin = Origin("sample-pose", ("b1",))
    table.optimistic(("k", 0), "?p", origin, 1)
    assert table.real_names() == ["b1"]
    made = table.made((1.0, 0.0), "?p", origin, 1)
    table.optimistic(("k", 1), "?p", origin, 1)
    copy = table.copy()
    table.made((2.0, 0.0), "?p", origin, 1)
    assert made.name == "p1" and table.real_names() == ["b1", "p1", "p2"]    # asked again: the new value is in
    assert copy.real_names() == ["b1", "p1"]                  # a copy keeps its own list


def test_values_have_a_json_form():
    @dataclasses.dataclass
    class Pose:
        x: float
        y: float

    class Array:
        def tolist(self):
            return [[1, 2], [3, 4]]

    assert to_json((1.5, (2, 3))) == [1.5, [2, 3]]
    assert to_json(Pose(1.0, 2.0)) == {"x": 1.0, "y": 2.0}
    assert to_json(Array()) == [[1, 2], [3, 4]]
    assert to_json(float("nan")) == {"float": "nan"}
    assert to_json(object())["repr"].startswith("<object")
    assert from_json([1.5, [2, 3]]) == (1.5, (2, 3))
