import pytest

from tampcli.geometry.jsonpos import Fields, parse_json
from tampcli.lang.errors import Reporter, SourceError


def test_values_and_positions():
    text = '{\n  "a": [1, 2.5, -3e2],\n  // a comment\n  "b": {"c": "x\\"y", "d": true, "e": null}\n}'
    node = parse_json(text, "f.json")
    assert node.plain() == {"a": [1, 2.5, -300.0], "b": {"c": 'x"y', "d": True, "e": None}}
    assert node.value["a"].loc == ("f.json", 2, 8)
    assert node.value["a"].value[1].loc == ("f.json", 2, 12)
    assert node.key_locs["b"] == ("f.json", 4, 3)
    assert node.value["b"].value["d"].loc.col == 27


@pytest.mark.parametrize("text, line, col, words", [
    ('{"a": 1,}', 1, 9, "member name"),
    ('{"a" 1}', 1, 6, "':'"),
    ('[1 2]', 1, 4, "',' or ']'"),
    ('{"a": 1, "a": 2}', 1, 10, "duplicate key 'a'"),
    ('{"a": "abc\n"}', 1, 7, "unterminated string"),
    ('{"a": tru}', 1, 7, "unexpected character"),
    ('{"a": 1} x', 1, 10, "after the top-level value"),
    ('', 1, 1, "end of file"),
])
def test_syntax_errors_are_located(text, line, col, words):
    with pytest.raises(SourceError) as e:
        parse_json(text, "f.json")
    d = e.value.first
    assert (d.loc.line, d.loc.col) == (line, col)
    assert words in d.message


def _read(text: str, known=("size", "name", "mass")):
    rep = Reporter(sources={"f.json": text})
    return Fields(parse_json(text, "f.json"), "the box", rep, known), rep


def test_fields_read_with_their_types():
    f, rep = _read('{"size": [1, 2, 3], "name": "a", "mass": 0.5}')
    assert f.numbers("size", 3, positive=True) == (1.0, 2.0, 3.0)
    assert f.string("name") == "a" and f.number("mass", minimum=0.0) == 0.5
    assert f.number("volume", default=7.0) == 7.0 and "volume" not in f
    assert rep.error_count == 0


def test_each_field_mistake_is_one_located_error():
    text = '{\n"size": [1, -2],\n"name": 3,\n"mas": 1\n}'
    f, rep = _read(text)
    assert f.numbers("size", 3) is None            # two numbers, not three
    assert f.string("name") is None                 # a number, not a string
    assert f.number("mass", required=True) is None  # missing
    errors = [(d.loc.line, d.message, d.hint) for d in rep.diagnostics if d.severity == "error"]
    assert errors == [
        (4, "unknown field 'mas' in the box", "did you mean 'mass'?"),
        (2, "field 'size' of the box must have 3 numbers, not 2", None),
        (3, "field 'name' of the box must be a string, not a number", None),
        (1, "the box has no 'mass' field", None),
    ]


def test_numbers_out_of_range_are_reported_not_returned():
    f, rep = _read('{"size": [1, 0, 2]}')
    assert f.numbers("size", 3, positive=True) is None
    assert [d.message for d in rep.diagnostics] == ["item 2 of field 'size' of the box must be positive, not 0"]
