import pytest

from tampcli.geometry.jsonpos import parse_json
from tampcli.lang.errors import SourceError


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
