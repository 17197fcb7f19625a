"""Helpers for the generated Python the grounder compiles (see datalog.py and instantiate.py).

Compiling the generated source is much of what grounding a small task costs (the parser, mostly),
and generated functions often differ only in the globals they read: each trigger of a schema's
rule joins the same way on other indices, each variant of an action reads other fact tables. So a
`Function` writes the globals it reads as placeholders, `define` compiles each distinct text once
and makes every function from its text's code with the placeholders renamed (miconic-fulladl
p05: 376 join functions, 44 texts to compile).
"""
from __future__ import annotations

import re
from types import CodeType, FunctionType

PLACEHOLDER = "_G"   # + a number; no generator names anything else so


class Function:
    """A generated function: its lines, with each global that varies written as a placeholder
    (`use`). Globals that every function of a namespace shares (`push`, `known`) are written as
    they are."""

    def __init__(self, name: str, params: str = ""):
        self.name = name
        self.params = params
        self.lines: list[str] = []
        self.globals: dict[str, str] = {}    # actual name -> placeholder

    def use(self, name: str) -> str:
        placeholder = self.globals.get(name)
        if placeholder is None:
            placeholder = self.globals[name] = f"{PLACEHOLDER}{len(self.globals)}"
        return placeholder

    def add(self, depth: int, line: str):
        self.lines.append("    " * depth + line)

    def body(self) -> str:
        return "\n".join(self.lines or ["    pass"]) + "\n"

    def source(self) -> str:
        """The function as it behaves, placeholders replaced: for reading only."""
        actual = {p: name for name, p in self.globals.items()}
        body = re.sub(PLACEHOLDER + r"\d+", lambda m: actual[m.group(0)], self.body())
        return f"def {self.name}({self.params}):\n{body}"


def tuple_expr(items: list[str]) -> str:
    """A tuple display, also for one item or none."""
    if len(items) == 1:
        return f"({items[0]},)"
    return f"({', '.join(items)})"


def key_expr(items: list[str]) -> str:
    """A scalar for one item, else a tuple: how index keys and values are stored."""
    return items[0] if len(items) == 1 else tuple_expr(items)


def define(functions: list[Function], filename: str, namespace: dict):
    """Make `functions` in `namespace`, the objects they refer to by name.

    The generated functions read those objects as globals: CPython 3.11 specialises global
    loads, so they cost what closure cells would, and the source compiles twice as fast as
    the same functions nested in a factory (no cell analysis)."""
    text_index: dict[str, int] = {}
    of_function = []
    module = []
    for fn in functions:
        text = f"({fn.params}):\n{fn.body()}"
        k = text_index.get(text)
        if k is None:
            k = text_index[text] = len(text_index)
            module.append(f"def _S{k}{text}")
        of_function.append(k)
    # the module is never run: its functions' code is all that is needed
    code = compile("".join(module), filename, "exec")
    shared = {c.co_name: c for c in code.co_consts if isinstance(c, CodeType)}
    for fn, k in zip(functions, of_function):
        actual = {p: name for name, p in fn.globals.items()}
        code_of_fn = _renamed(shared[f"_S{k}"], actual).replace(co_name=fn.name, **_QUALNAME(fn.name))
        namespace[fn.name] = FunctionType(code_of_fn, namespace, fn.name)


# Python 3.10's code objects have no qualified name to set
_QUALNAME = (lambda name: {"co_qualname": name}) if hasattr(CodeType, "co_qualname") else (lambda name: {})


def _renamed(code: CodeType, actual: dict[str, str]) -> CodeType:
    """`code` reading the globals `actual` names instead of the placeholders (nested code too)."""
    consts = code.co_consts
    if any(isinstance(c, CodeType) for c in consts):
        consts = tuple([_renamed(c, actual) if isinstance(c, CodeType) else c for c in consts])
    return code.replace(co_names=tuple([actual.get(n, n) for n in code.co_names]), co_consts=consts)
