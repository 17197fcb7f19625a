"""The stream protocol: how tamp calls the Python code behind a stream, function or predicate.

A stream with outputs is one of
  * a generator function `def s_region(block, region): yield pose` - each item is one output
    (a value when the stream has one output, a tuple of values when it has several), None
    an attempt that made nothing; returning ends the stream (it is exhausted);
  * a plain function returning one output or None: called once, then exhausted (inverse
    kinematics, a grasp);
  * a class: `Sampler(*inputs)` then `next()` for one output (None: nothing this time;
    StopIteration: exhausted), and optionally `batch(n)`, a list of up to n outputs.
A test (a stream without outputs), an external predicate: a function returning a truth value.
A cost function: a function returning a number; its `optimistic` attribute, when set, is the
cost planning assumes while an input is not made yet (default 1). A test marked `eager = True`
is called as soon as its inputs are real values, not only when a skeleton needs it; one marked
`optimistic = False` is never assumed to hold while an input is not made yet.

Code receives the Python values of its inputs, in the order of `:inputs`. It also receives,
as keywords and only when its signature asks for them: `fluents` (for a stream with
`:fluents`: the current state's facts of those predicates, as tuples `(predicate, value, ...)`)
and `rng` (the run's `random.Random`, seeded by `--seed`).
"""
from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from typing import Any

from ..lang.errors import TampError

DEFAULT_OPTIMISTIC_COST = 1


class StreamCodeError(TampError):
    """Stream code that raised, or returned something the protocol does not allow."""


@dataclass(frozen=True)
class Code:
    """A callable found for a stream, with what its signature accepts."""
    name: str                      # the stream's name, for messages
    target: Any                    # the function or class
    python_name: str               # how it is called in the module
    wants_fluents: bool = False
    wants_rng: bool = False
    is_class: bool = False

    @classmethod
    def of(cls, name: str, target, python_name: str) -> Code:
        is_class = inspect.isclass(target)
        try:
            params = inspect.signature(target).parameters
        except (TypeError, ValueError):
            params = {}
        has_kwargs = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
        return cls(name, target, python_name, "fluents" in params or has_kwargs, "rng" in params or has_kwargs,
                   is_class)

    def _keywords(self, fluents, rng) -> dict:
        out = {}
        if self.wants_fluents and fluents is not None:
            out["fluents"] = fluents
        if self.wants_rng and rng is not None:
            out["rng"] = rng
        return out

    def call(self, inputs: tuple, fluents=None, rng=None):
        try:
            return self.target(*inputs, **self._keywords(fluents, rng))
        except (TampError, MemoryError):     # a full memory is the memory limit's (exit 22), not the code's fault
            raise
        except Exception as exc:
            raise StreamCodeError(f"stream code {self.python_name}{_show(inputs)} for '{self.name}' raised "
                                  f"{type(exc).__name__}: {exc}") from exc

    @property
    def optimistic_cost(self):
        return getattr(self.target, "optimistic", DEFAULT_OPTIMISTIC_COST)

    @property
    def eager(self) -> bool:
        """A test to call as soon as its inputs are real (attribute `eager = True`): cheaper than
        the planner calls that finding its failures one skeleton at a time would take."""
        return bool(getattr(self.target, "eager", False))

    @property
    def optimistic_test(self) -> bool:
        """Whether planning may assume the test holds for a value not made yet (the default).
        `optimistic = False`: a region test, whose fact for a sampled pose its sampler certifies
        already; assumed for a pose sampled elsewhere it would make skeletons that always fail."""
        return getattr(self.target, "optimistic", True) is not False


def _show(inputs: tuple) -> str:
    text = ", ".join(repr(v) for v in inputs)
    return f"({text[:120]}{'...' if len(text) > 120 else ''})"


@dataclass
class Sampler:
    """One stream instance's source of outputs: draws them one call at a time."""
    code: Code
    inputs: tuple
    n_outputs: int
    fluents: Any = None
    rng: Any = None
    exhausted: bool = False
    _source: Any = field(default=None, repr=False)
    _started: bool = False

    def draw(self) -> list[tuple]:
        """The outputs of one call: [] when it made nothing (then `exhausted` may be set)."""
        if self.exhausted:
            return []
        if not self._started:
            self._started = True
            made = self.code.call(self.inputs, self.fluents, self.rng)
            if self.code.is_class:
                self._source = made
            elif inspect.isgenerator(made) or (hasattr(made, "__next__") and not isinstance(made, (tuple, list))):
                self._source = made
            else:                       # a plain function: its one result
                self.exhausted = True
                return self._outputs([made])
        return self._next()

    def _next(self) -> list[tuple]:
        source = self._source
        try:
            if self.code.is_class:
                made = source.next()
            else:
                made = next(source)
        except StopIteration:
            self.exhausted = True
            return []
        except (TampError, MemoryError):
            raise
        except Exception as exc:
            raise StreamCodeError(f"stream code {self.code.python_name}{_show(self.inputs)} for "
                                  f"'{self.code.name}' raised {type(exc).__name__}: {exc}") from exc
        return self._outputs([made])

    def draw_batch(self, n: int) -> list[tuple]:
        """Up to n outputs from one call of `batch(n)` when the class has it, else one `draw`."""
        if self.code.is_class and not self.exhausted:
            if not self._started:
                self._started = True
                self._source = self.code.call(self.inputs, self.fluents, self.rng)
            batch = getattr(self._source, "batch", None)
            if callable(batch):
                try:
                    made = list(batch(n))
                except StopIteration:
                    self.exhausted = True
                    return []
                return self._outputs(made)
        return self.draw()

    def _outputs(self, made: list) -> list[tuple]:
        out = []
        for item in made:
            if item is None:
                continue
            if self.n_outputs == 1:
                out.append((item,))
                continue
            if not isinstance(item, (tuple, list)) or len(item) != self.n_outputs:
                raise StreamCodeError(
                    f"stream code {self.code.python_name} for '{self.code.name}' gave {item!r}: the stream has "
                    f"{self.n_outputs} outputs, so each item must be a tuple of {self.n_outputs} values")
            out.append(tuple(item))
        return out


def truth(code: Code, inputs: tuple, fluents=None, rng=None) -> bool:
    """A test's or an external predicate's answer (a generator's first item, if the code is one)."""
    made = code.call(inputs, fluents, rng)
    if inspect.isgenerator(made):
        return bool(next(made, False))
    return bool(made)


def number(code: Code, inputs: tuple, rng=None) -> float:
    made = code.call(inputs, None, rng)
    try:
        return float(made)
    except (TypeError, ValueError):
        raise StreamCodeError(f"function code {code.python_name}{_show(inputs)} for '{code.name}' returned "
                              f"{made!r}, not a number") from None

