"""The LALR parsers of grammars/*.lark, loaded from tables built ahead of time (generate.py).

tamp parses with `driver.Parser`, which runs `<grammar>_automaton`: lark's LALR automaton and
contextual scanners as plain tables. A text the automaton cannot take is parsed again by lark's
own runtime (`runtime`, as its standalone tool writes it, from `<grammar>_tables`), whose errors
say what was expected. All are generated files (`make parsers`). Each records the checksum of the
grammars it came from: if a grammar has changed since, lark compiles it on the spot, so an
edited grammar is never parsed with old tables.
"""
from __future__ import annotations

import importlib
import os
import types
import zlib

from .driver import NotParsed, Parser, Token, Tree  # noqa: F401  (what the builders receive)

# a path string: pathlib (and the urllib.parse and ipaddress it imports) costs a classical start 4 ms
GRAMMAR_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__)))), "grammars")


def grammar_checksum() -> int:
    """CRC-32 of every grammar file (grammars import from each other), in name order."""
    crc = 0
    for name in sorted(n for n in os.listdir(GRAMMAR_DIR) if n.endswith(".lark")):   # (glob: a regex)
        with open(os.path.join(GRAMMAR_DIR, name), "rb") as f:
            crc = zlib.crc32(name.encode() + b"\0" + f.read(), crc)
    return crc


def _compiled_now(grammar: str) -> tuple[dict, dict]:
    """lark's serialised parser of an edited grammar, compiled by lark itself (the slow path)."""
    from .generate import tables

    return tables(grammar)


def _lark_tables(grammar: str) -> tuple[dict, dict]:
    tables = importlib.import_module(f"{__name__}.{grammar}_tables")
    if tables.CHECKSUM == grammar_checksum():
        return tables.DATA, tables.MEMO
    return _compiled_now(grammar)


def load_parser(grammar: str, builder) -> Parser:
    """The automaton of `grammar`, calling `builder`'s methods as it reduces."""
    tables = importlib.import_module(f"{__name__}.{grammar}_automaton")
    if tables.CHECKSUM != grammar_checksum():
        from .generate import automaton

        tables = types.SimpleNamespace(**automaton(*_compiled_now(grammar)))
    return Parser(tables, builder)


def load_lark(grammar: str):
    """lark's runtime parser of `grammar`, building lark trees: what reports syntax errors."""
    from .lexer import PLUGINS
    from .runtime import Lark

    return Lark._load_from_dict(*_lark_tables(grammar), _plugins=PLUGINS)
