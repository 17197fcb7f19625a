"""The LALR parsers of grammars/*.lark, loaded from tables built ahead of time (generate.py).

`runtime` is lark's own parsing runtime as its standalone tool writes it; `<grammar>_tables`
hold each grammar's compiled parser. Both are generated files (`make parsers`). A table file
records the checksum of the grammars it came from: if a grammar has changed since, lark
compiles it on the spot, so an edited grammar is never parsed with old tables.
"""
from __future__ import annotations

import importlib

from .runtime import Lark, Token, Transformer  # noqa: F401  (the builders' base classes)


def load_parser(grammar: str, transformer) -> Lark:
    from . import generate

    tables = importlib.import_module(f"{__name__}.{grammar}_tables")
    if tables.CHECKSUM == generate.grammar_checksum():
        data, memo = tables.DATA, tables.MEMO
    else:
        data, memo = generate.tables(grammar)
    return Lark._load_from_dict(data, memo, transformer=transformer)
