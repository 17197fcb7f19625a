"""Planner expressions in Fast Downward's style: another way to write `-p`, `-H` and their options.

    astar(lmcut())                      = -p astar -H lmcut
    lazy-gbfs(hff, lmcount, preferred=true)
    lazy_greedy([ff(), lmcount()], preferred=[ff()])     (Fast Downward's names)
    let(h, ff(), lazy_greedy([h], preferred=[h]))        (and its named heuristics)
    wastar(hff(), w=3)                  = -p wastar -H hff --weight 3

A search takes heuristics (a name, optionally with an empty `()`, or a list of them in brackets)
and then options, the search options of tampcli.search.context: `w` or `weight` (a number), `lazy`,
`preferred`, `reopen_closed` and ehc's `fallback` (true or false; the llm planner's names a planner:
`llm(fallback=lama-first)`; `preferred` may also list the heuristics whose
preferred operators are used, as in Fast Downward: they must be among those given), `cost_type`
(normal, one, plusone), `boost` and `bound` (integers). Fast Downward's search and heuristic names
map to tamp's (`eager_greedy` -> gbfs, `ff` -> hff, ...). `tamp planners` prints each
configuration in this form.
"""
from __future__ import annotations

import re
from collections import namedtuple

from ..lang.errors import UsageError

SEARCH_ALIASES = {
    "eager_greedy": "gbfs",
    "lazy_greedy": "lazy-gbfs",
    "eager_wastar": "wastar",
    "lazy_wastar": "lazy-wastar",
}
HEURISTIC_ALIASES = {"ff": "hff", "add": "hadd", "max": "hmax"}
# option -> the values it takes: "number", "int", "bool" or the allowed names
OPTIONS = {"weight": "number", "lazy": "bool", "preferred": "bool", "reopen_closed": "bool",
           "cost_type": ("normal", "one", "plusone"), "boost": "int", "bound": "int",
           "fallback": "bool or planner"}  # ehc: greedy best-first search when hill climbing fails (true);
                                            # llm: the planner that finishes the model's proposal (a name)
OPTION_ALIASES = {"w": "weight"}
# Fast Downward's heuristic options that tamp spells otherwise
FD_HEURISTIC_OPTIONS = {
    "transform": "for transform=adapt_costs(one), give the search cost_type=one",
    "lm_factory": "lmcount(factory=rhw) for lm_rhw(), factory=zg (the default) for lm_zg(); the reasonable "
                  "orderings of lm_reasonable_orders_hps are always added",
}

_TOKEN = r"\s*(?:(?P<name>[A-Za-z_][A-Za-z0-9_\-]*)|(?P<number>[0-9]+(?:\.[0-9]*)?)|(?P<punct>[()\[\],=]))"


PlannerSpec = namedtuple("PlannerSpec", (
    "planner",                      # str
    "heuristics",                   # tuple[str, ...]
    "options",                      # dict: only the options written
), module=__name__)


def parse_planner(text: str) -> PlannerSpec:
    """`name(args)` -> PlannerSpec; a UsageError pointing at the column that is wrong."""
    tokens = _tokenize(text)
    pos = 0
    lets = 0

    def fail(message, at=None):
        column = tokens[pos][2] if at is None else at
        raise UsageError(f"--planner {text!r}: {message}\n  {text}\n  {' ' * column}^")

    def peek():
        return tokens[pos][1]

    def take(expected=None):
        nonlocal pos
        kind, value, _ = tokens[pos]
        if expected is not None and value != expected:
            fail(f"expected '{expected}'" + (f", found '{value}'" if value else " before the end"))
        pos += 1
        return kind, value

    bound: dict[str, str] = {}          # let(name, heuristic, ...): name -> the heuristic

    def heuristic():
        kind, name = take()
        if kind != "name":
            fail_back(f"expected a heuristic name, found '{name}'" if name else "expected a heuristic name")
        if name in bound and peek() != "(":
            return bound[name]
        name = HEURISTIC_ALIASES.get(name, name)
        arguments = []          # key=value, each value one name or number: `lmcount(factory=rhw)`
        if peek() == "(":
            take("(")
            while peek() != ")":
                if tokens[pos][0] == "end":
                    fail("expected ')' before the end")
                if arguments:
                    take(",")
                option = tokens[pos][1] if tokens[pos + 1][1] == "=" else None
                if option in FD_HEURISTIC_OPTIONS:
                    fail(f"'{name}' takes no {option}= (Fast Downward's option): {FD_HEURISTIC_OPTIONS[option]}")
                value_alone = option is not None and tokens[pos + 2][0] in ("name", "number") \
                    and tokens[pos + 3][1] in (",", ")")
                if not value_alone:
                    fail(f"'{name}': a heuristic's arguments are key=value, each value one name or number "
                         f"(the search's options go after its heuristics)")
                take()
                take("=")
                arguments.append(f"{option}={take()[1]}")
            take(")")
        return f"{name}({', '.join(arguments)})" if arguments else name

    def fail_back(message):
        nonlocal pos
        pos -= 1
        fail(message)

    def heuristic_list():
        take("[")
        names = []
        if peek() != "]":
            names.append(heuristic())
            while peek() == ",":
                take(",")
                names.append(heuristic())
        take("]")
        return names

    kind, name = take()
    while name == "let" and peek() == "(":     # Fast Downward's let(h, ff(), search(...)): a named heuristic
        take("(")
        kind, variable = take()
        if kind != "name":
            fail_back("let: expected the name to give the heuristic")
        take(",")
        bound[variable] = heuristic()
        take(",")
        lets += 1
        kind, name = take()
    if kind != "name":
        fail_back("expected a search or configuration name")
    planner = SEARCH_ALIASES.get(name, name)
    heuristics: list[str] = []
    options: dict = {}
    preferred_names = None
    take("(")
    while peek() != ")":
        if tokens[pos][0] == "end":
            fail("expected ')' before the end")
        if heuristics or options:
            take(",")
        if peek() == "[":
            heuristics += heuristic_list()
            continue
        if tokens[pos][0] == "name" and tokens[pos + 1][1] == "=":
            start = tokens[pos][2]
            _, written = take()
            take("=")
            key = OPTION_ALIASES.get(written, written)
            if key not in OPTIONS:
                fail(f"unknown option '{written}' (options: {', '.join(OPTIONS)}; w for weight)", at=start)
            if key in options:
                fail(f"option '{written}' given twice", at=start)
            if key == "preferred" and peek() == "[":
                preferred_names = heuristic_list()
                options[key] = bool(preferred_names)
                continue
            options[key] = _value(written, OPTIONS[key], take(), fail_back)
            continue
        if options:
            fail("heuristics come before the options")
        heuristics.append(heuristic())
    take(")")
    for _ in range(lets):
        take(")")
    if tokens[pos][0] != "end":
        fail(f"unexpected '{peek()}' after the expression")
    if preferred_names:
        missing = [h for h in preferred_names if h not in heuristics]
        if missing:
            raise UsageError(f"--planner {text!r}: preferred=[{', '.join(missing)}] names heuristics the "
                             f"search does not use ({', '.join(heuristics) or 'none'})")
    return PlannerSpec(planner, tuple(heuristics), options)


def parse_call(text: str, what: str) -> tuple[str, dict[str, str] | None]:
    """`name` -> (name, None); `name(key=value, ...)` -> (name, {key: value as written}): a
    heuristic with its factory's arguments, `learned(model=h.json)`. A value is any text up to the
    next comma (a path), so it is not read with the tokens of a planner expression."""
    name, has_arguments, rest = text.partition("(")
    if not has_arguments:
        return name.strip(), None
    if not rest.endswith(")"):
        raise UsageError(f"{what} {text!r}: expected ')' at the end")
    arguments: dict[str, str] = {}
    for item in filter(None, (a.strip() for a in rest[:-1].split(","))):
        key, equals, value = item.partition("=")
        key = key.strip()
        if not equals or not key.isidentifier():
            raise UsageError(f"{what} {text!r}: arguments are key=value, not {item!r}")
        if key in arguments:
            raise UsageError(f"{what} {text!r}: {key!r} given twice")
        arguments[key] = value.strip()
    return name.strip(), arguments


def _value(option: str, wanted, token, fail_back):
    kind, text = token
    if wanted == "bool or planner" and kind == "name" and text not in ("true", "false"):
        return text
    if wanted in ("bool", "bool or planner"):
        if text not in ("true", "false"):
            fail_back(f"'{option}' takes true or false")
        return text == "true"
    if wanted == "number" or wanted == "int":
        if kind != "number" or wanted == "int" and "." in text:
            fail_back(f"'{option}' takes {'an integer' if wanted == 'int' else 'a number'}")
        return int(text) if wanted == "int" else float(text)
    if text not in wanted:
        fail_back(f"'{option}' takes one of {', '.join(wanted)}")
    return text


def format_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


def format_planner(search: str, heuristics, options: dict) -> str:
    """The expression parse_planner reads back as this search, heuristics and options."""
    unknown = [k for k in options if k not in OPTIONS]
    if unknown:
        raise ValueError(f"options an expression cannot write: {', '.join(unknown)}")
    parts = [*heuristics, *(f"{k}={format_value(v)}" for k, v in options.items())]
    return f"{search}({', '.join(parts)})"


def _tokenize(text: str) -> list[tuple[str, str, int]]:
    """(kind, text, column) for every token, then ("end", "", column)."""
    tokens = []
    pos = 0
    while True:
        rest = text[pos:]
        if not rest.strip():
            tokens.append(("end", "", len(text.rstrip())))
            return tokens
        m = re.compile(_TOKEN).match(text, pos)       # re caches the compiled pattern
        if m is None:
            column = pos + len(rest) - len(rest.lstrip())
            raise UsageError(f"--planner {text!r}: unexpected character {text[column]!r}\n  {text}\n  {' ' * column}^")
        kind = m.lastgroup
        tokens.append((kind, m.group(kind), m.start(kind)))
        pos = m.end()
