"""Objects with stable names: the problem's objects, values that streams made, optimistic placeholders.

A plan names objects, a stream works on Python values; a `Value` ties the two together.
Names are deterministic for a fixed seed: a value a stream makes is named after the output
variable it fills and a counter (`?p` -> `p1`, `p2` ...), skipping names the problem already
uses; an optimistic placeholder, which stands for a value no stream has made yet, is `#p1`
(`#` cannot start a PDDL name, so it never clashes). Hashable values are made once: a stream
that yields a value another call made already gets the same object back.
"""
from __future__ import annotations

import dataclasses
import functools
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

OPTIMISTIC_PREFIX = "#"


@dataclass(frozen=True, slots=True)
class Origin:
    """Where a value came from: the stream, its input objects' names, which output of which call."""
    stream: str
    inputs: tuple[str, ...]
    output: int = 0
    call: int = 0             # 1 for the first call of the stream on these inputs, in any state (0: a placeholder's)


@dataclass(frozen=True, slots=True, eq=False)
class Value:
    name: str
    value: Any = None
    origin: Origin | None = None      # None: an object of the problem
    level: int = 0                    # how many stream calls deep its making was (0: the problem's);
                                      # the calls of the instance that made it are not counted

    @property
    def optimistic(self) -> bool:
        return self.name.startswith(OPTIMISTIC_PREFIX)

    def __repr__(self) -> str:
        return self.name


@functools.lru_cache(maxsize=None)     # a handful of variables, named for every placeholder
def _prefix(variable: str) -> str:
    base = variable.lstrip("?").rstrip("0123456789") or "v"
    return "".join(c if c.isalnum() or c in "-_" else "-" for c in base.lower()) or "v"


def _value_key(value):
    """A dictionary key that tells 1, 1.0 and True apart; None when the value is not hashable."""
    try:
        hash(value)
    except TypeError:
        return None
    return (type(value).__name__, value)


@dataclass
class ValueTable:
    """Every object of a run, by name and (when hashable) by value."""
    by_name: dict[str, Value] = field(default_factory=dict)
    _by_value: dict[Any, Value] = field(default_factory=dict)
    _counters: dict[str, int] = field(default_factory=dict)
    _optimistic: dict[tuple, Value] = field(default_factory=dict)
    _real: list[str] = field(default_factory=list)     # real_names so far
    _scanned: int = 0                                  # of by_name, for _real

    def copy(self) -> ValueTable:
        """A table to extend in one run, leaving this one (the task's) as it is."""
        return ValueTable(dict(self.by_name), dict(self._by_value), dict(self._counters), dict(self._optimistic))

    def add_initial(self, name: str, value: Any = None) -> Value:
        """An object of the problem; its value is its name unless the stream module gives one."""
        obj = Value(name, name if value is None else value)
        self.by_name[name] = obj
        if value is not None:
            key = _value_key(value)
            if key is not None:
                self._by_value.setdefault(key, obj)
        return obj

    def named_value(self, value: Any, variable: str = "?v") -> Value:
        """The object for a Python value the problem gives without a name (PDDLStream's init tuples)."""
        key = _value_key(value)
        if key is not None and key in self._by_value:
            return self._by_value[key]
        obj = Value(self._fresh(_prefix(variable)), value)
        self.by_name[obj.name] = obj
        if key is not None:
            self._by_value[key] = obj
        return obj

    def made(self, value: Any, variable: str, origin: Origin, level: int) -> Value:
        """The object for a value a stream produced (the existing one if the value is known)."""
        key = _value_key(value)
        if key is not None and key in self._by_value:
            return self._by_value[key]
        obj = Value(self._fresh(_prefix(variable)), value, origin, level)
        self.by_name[obj.name] = obj
        if key is not None:
            self._by_value[key] = obj
        return obj

    def optimistic(self, key: tuple, variable: str, origin: Origin, level: int) -> Value:
        """The placeholder for output `origin.output` of a stream instance (one per instance and output)."""
        obj = self._optimistic.get(key)
        if obj is None:
            prefix = OPTIMISTIC_PREFIX + _prefix(variable)
            obj = Value(self._fresh(prefix), None, origin, level)
            self._optimistic[key] = obj
            self.by_name[obj.name] = obj
        return obj

    def _fresh(self, prefix: str) -> str:
        n = self._counters.get(prefix, 0)
        while True:
            n += 1
            name = f"{prefix}{n}"
            if name not in self.by_name:
                self._counters[prefix] = n
                return name

    def real_names(self) -> list[str]:
        """The names of the values that are not placeholders, in the order they were made. Kept
        as the table grows (names are only added): a run has many more placeholders than real
        values, and asks for the real ones at every plan state and check."""
        for name in itertools.islice(self.by_name, self._scanned, None):
            if not name.startswith(OPTIMISTIC_PREFIX):
                self._real.append(name)
        self._scanned = len(self.by_name)
        return self._real

    def __getitem__(self, name: str) -> Value:
        return self.by_name[name]

    def get(self, name: str) -> Value | None:
        return self.by_name.get(name)


# --------------------------------------------------------------------------- JSON


def to_json(value: Any) -> Any:
    """The JSON form of a value for the run file.

    A value may say for itself (`to_json()`); dataclasses become objects, tuples and lists
    arrays, numpy arrays (anything with `tolist`) arrays; anything else its repr, marked.
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else {"float": repr(value)}
    own = getattr(value, "to_json", None)
    if callable(own):
        return own()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_json(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (tuple, list)):
        return [to_json(v) for v in value]
    if isinstance(value, dict):
        return {str(k): to_json(v) for k, v in value.items()}
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return to_json(tolist())
    if hasattr(value, "item") and callable(value.item):   # numpy scalars
        return to_json(value.item())
    return {"repr": repr(value)}


def from_json(data: Any) -> Any:
    """The default way back from JSON: arrays become tuples (what stream code mostly yields)."""
    if isinstance(data, list):
        return tuple(from_json(v) for v in data)
    if isinstance(data, dict):
        if set(data) == {"float"} and data["float"] in ("nan", "inf", "-inf"):     # what to_json writes
            return float(data["float"])
        return {k: from_json(v) for k, v in data.items()}
    return data
