"""A bytecode cache for the methods `dataclasses` writes, so a start need not compile them again.

`@dataclass` writes each class's `__init__`, `__repr__`, `__eq__`, `__hash__` and (frozen)
`__setattr__`/`__delattr__` as source text and compiles it with `exec` while the class is being
defined; Python keeps no cache of that, so every start compiled about 300 such functions for
`tamp plan` alone: 80 % of the cost of defining a dataclass, a quarter of the instructions of
`tamp plan` on a tiny task (docs/performance.md). Python 3.13 compiles a class's methods in one
call, which cuts the cost without removing it.

While installed (the console entry point does it: tampcli/startup.py), `exec` inside the
`dataclasses` module resolves to `DataclassCode.exec`, which looks the source text up in a table
of code objects marshalled to tampcli/__pycache__ beside the .pyc files, and compiles only what
it has not seen. The key is the whole text dataclasses wrote, so an edited class is a new key,
never a stale hit; the code object is what `exec` would have compiled from it (same file name
"<string>", no inherited __future__ flags: dataclasses.py has none). Only tamp's own classes are
kept; the table is written like a .pyc: not under PYTHONDONTWRITEBYTECODE (the Makefile writes it
once at install, `python -m tampcli.dataclass_code`), never half a file, and a table that cannot be
read (another Python, a truncated file) is ignored and rewritten.
"""
from __future__ import annotations

import builtins
import marshal
import os
import sys

CACHE_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "__pycache__",
                          f"dataclass-code.{sys.implementation.cache_tag}.marshal")
# bytecode may change with any release of the interpreter (the file name tells only 3.11 from 3.12)
_WRITTEN_BY = sys.hexversion
_OWN_PREFIX = "tampcli."


class DataclassCode:
    def __init__(self, path: str | None = None):
        self.path = path or CACHE_FILE
        # module name -> its marshalled {source text: code} (a view into the file's bytes),
        # unmarshalled when the module is imported
        self.stored: dict[str, memoryview | dict] = _read(self.path)
        # what this run's imports used: a module's dataclasses are all defined when it is
        # imported, so this is each imported module's table as it stands now
        self.used: dict[str, dict] = {}
        self.compiled = 0           # texts of tamp's classes compiled now: the table lacked them

    def exec(self, source, globals=None, locals=None, /):
        if type(source) is str and type(globals) is dict and globals.get("__name__", "").startswith(_OWN_PREFIX):
            module = globals["__name__"]
            used = self.used.get(module)
            if used is None:
                used = self.used[module] = {}
            code = used.get(source) or self._stored_code(module, source)
            if code is None:
                code = _compile(source)
                self.compiled += 1
            used[source] = code
            source = code
        elif type(source) is str:
            source = _compile(source)
        builtins.exec(source, globals, locals)

    def _stored_code(self, module: str, source: str):
        codes = self.stored.get(module)
        if type(codes) is memoryview:
            try:
                codes = marshal.loads(codes)
            except (EOFError, ValueError, TypeError):
                codes = None
            self.stored[module] = codes = codes if type(codes) is dict else {}
        return codes.get(source) if codes else None

    def install(self) -> DataclassCode:
        import dataclasses

        dataclasses.exec = self.exec
        return self

    def uninstall(self) -> None:
        import dataclasses

        if getattr(dataclasses, "exec", None) == self.exec:
            del dataclasses.exec

    def save(self, always: bool = False) -> bool:
        """Write the table if this run compiled anything; False where that is not possible."""
        if not (self.compiled or always):
            return True
        modules = {module: codes for module, codes in self.stored.items() if type(codes) is memoryview}
        modules.update((module, marshal.dumps(codes)) for module, codes in self.used.items())
        tmp = f"{self.path}.{os.getpid()}.tmp"
        try:
            index = marshal.dumps((_WRITTEN_BY, [(module, len(payload)) for module, payload in modules.items()]))
            data = b"".join([len(index).to_bytes(8, "little"), index, *modules.values()])
            os.makedirs(os.path.dirname(self.path), exist_ok=True)
            with open(tmp, "wb") as f:
                f.write(data)
            os.replace(tmp, self.path)
        except (OSError, ValueError):      # a read-only installation: this start compiled, as before
            try:
                os.unlink(tmp)
            except OSError:
                pass
            return False
        self.compiled = 0
        return True


def _compile(source: str):
    return compile(source, "<string>", "exec", dont_inherit=True)


def _read(path: str) -> dict:
    """The file: the length of an index, the index (who wrote it; each module and the length of its
    table), then the modules' tables one after the other, so only the imported ones are unmarshalled."""
    try:
        with open(path, "rb") as f:
            data = f.read()
        end = 8 + int.from_bytes(data[:8], "little")
        written_by, index = marshal.loads(data[8:end])
        if written_by != _WRITTEN_BY:
            return {}
        view = memoryview(data)
        stored = {}
        for module, length in index:
            stored[module] = view[end:end + length]
            end += length
    except (OSError, EOFError, ValueError, TypeError):
        return {}
    return stored if end == len(data) else {}


def warm() -> int:
    """Define every dataclass of tamp's modules and write the table; the number of texts it holds."""
    import importlib
    import pkgutil

    import tampcli

    cache = DataclassCode().install()
    try:
        for info in pkgutil.walk_packages(tampcli.__path__, _OWN_PREFIX):
            if info.name.endswith("__main__"):
                continue
            try:
                importlib.import_module(info.name)
            except Exception:   # an optional extra (pybullet, OMPL) is absent: its classes wait for first use
                pass
    finally:
        cache.uninstall()
    cache.save(always=True)
    return sum(len(codes) for codes in cache.used.values())


if __name__ == "__main__":
    print(f"{warm()} dataclass methods compiled into {CACHE_FILE}")
