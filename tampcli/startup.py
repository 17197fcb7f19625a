"""Starting without the cyclic garbage collector.

Start-up makes many objects that live as long as the process (classes, parse tables, the parsed
model, the grounded task) and almost no cyclic garbage, so the collections the allocations trigger
while it runs only traverse survivors: `tamp plan` on a tiny task took 0.134 s with them, 0.115 s
without (docs/performance.md), and grounding a large task gains too. The
console entry point turns the collector off (`begin`); a command turns it back on once it has
loaded what it works on (`loaded`), after moving everything alive then into the permanent
generation (gc.freeze), where later collections, and the one at exit, no longer traverse it.
Library callers never see any of this: only `tampcli.entry` calls `begin` and `end`.

The entry point also installs the bytecode cache for the methods `dataclasses` writes
(tampcli/dataclass_code.py) for the whole run, and writes what it compiled at the end.

And it defers `inspect`: `dataclasses` imports it (with ast, dis and tokenize: some 22 million
instructions, a tenth of `tamp plan` on a tiny task) but on Python 3.10 and 3.11 uses it only
for a class without a docstring, and tamp's classes all have one. Until something looks up one
of its names, `import inspect` gives a stand-in; the first lookup imports the real module in its
place (click's, on any command line click reads, for one).
"""
from __future__ import annotations

import gc
import sys
import types

_dataclass_code = None


class _DeferredModule(types.ModuleType):
    """Stands in for a module until a name is looked up in it, then takes on the real module's
    namespace (and `sys.modules` holds the real one)."""

    def __getattr__(self, name):
        if sys.modules.get(self.__name__) is self:
            del sys.modules[self.__name__]
        __import__(self.__name__)
        real = sys.modules[self.__name__]
        self.__dict__.update(real.__dict__)
        self.__class__ = types.ModuleType
        return getattr(real, name)


def _defer(name: str) -> None:
    if name not in sys.modules:
        sys.modules[name] = _DeferredModule(name)


def begin() -> None:
    global _dataclass_code
    gc.disable()
    if sys.version_info < (3, 12):      # from 3.12 dataclasses calls inspect for every class
        _defer("inspect")
    from .dataclass_code import DataclassCode

    _dataclass_code = DataclassCode().install()


def loaded() -> None:
    """The command's inputs are loaded: collect cycles from here on, as usual."""
    if not gc.isenabled():
        gc.freeze()
        gc.enable()


def end() -> None:
    """The process is about to exit: keep the dataclass methods it compiled, as Python keeps .pyc files."""
    global _dataclass_code
    if _dataclass_code is not None:
        _dataclass_code.uninstall()
        if not sys.dont_write_bytecode:
            _dataclass_code.save()
        _dataclass_code = None
