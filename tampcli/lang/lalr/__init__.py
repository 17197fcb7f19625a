"""The LALR parsers of grammars/*.lark, loaded from tables built ahead of time (generate.py).

`runtime` is lark's own parsing runtime as its standalone tool writes it; `<grammar>_tables`
hold each grammar's compiled parser. Both are generated files (`make parsers`). A table file
records the checksum of the grammars it came from: if a grammar has changed since, lark
compiles it on the spot, so an edited grammar is never parsed with old tables.
"""
from __future__ import annotations

import importlib
import os
import zlib

from .runtime import Lark, Token, Transformer  # noqa: F401  (the builders' base classes)

# a path string: pathlib (and the urllib.parse and ipaddress it imports) costs a classical start 4 ms
GRAMMAR_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__)))), "grammars")


def grammar_checksum() -> int:
    """CRC-32 of every grammar file (grammars import from each other), in name order."""
    crc = 0
    for name in sorted(n for n in os.listdir(GRAMMAR_DIR) if n.endswith(".lark")):   # (glob: a regex)
        with open(os.path.join(GRAMMAR_DIR, name), "rb") as f:
            crc = zlib.crc32(name.encode() + b"\0" + f.read(), crc)
    return crc


def load_parser(grammar: str, transformer) -> Lark:
    tables = importlib.import_module(f"{__name__}.{grammar}_tables")
    if tables.CHECKSUM == grammar_checksum():
        data, memo = tables.DATA, tables.MEMO
    else:
        from .generate import tables as compile_tables     # lark itself, only now

        data, memo = compile_tables(grammar)
    from .lexer import PLUGINS

    return Lark._load_from_dict(data, memo, transformer=transformer, _plugins=PLUGINS)
