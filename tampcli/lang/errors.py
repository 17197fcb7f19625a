"""Located, worded errors: `file:line:col: error: message`, the source line, a caret.

Every error a user can cause with an input file is a `SourceError`; a command
catches `TampError` at the top and prints it without a traceback.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .. import exitcodes
from .model import Loc


class TampError(Exception):
    """An error the user can act on (never a bug in tamp: that is exit 30); `exit_code` is what the
    command returns: bad input unless a subclass says otherwise."""
    exit_code = exitcodes.INPUT_ERROR

    def render(self, color: bool = False) -> str:
        return str(self)


@dataclass
class Diagnostic:
    """A located error or warning, rendered as file:line:col, the source line and what was expected."""
    loc: Loc | None
    message: str
    severity: str = "error"              # "error" | "warning"
    expected: str | None = None          # what would have been accepted, in words
    context: tuple[str, ...] = ()        # innermost last: ("in action 'stack'", "in :effect")
    source_line: str | None = None       # the offending line, filled in by the reporter
    hint: str | None = None
    unsupported: bool = False            # a feature tamp lacks, not a mistake in the file: exit 34, not 31

    def render(self) -> str:
        where = f"{self.loc}: " if self.loc else ""
        out = [f"{where}{self.severity}: {self.message}"]
        if self.source_line is not None and self.loc is not None:
            line = self.source_line.rstrip("\r\n").expandtabs(1)
            if len(line) > 200:  # keep one screen: show a window around the column
                start = max(0, self.loc.col - 100)
                shown = line[start:start + 200]
                caret_col = self.loc.col - start
            else:
                shown, caret_col = line, self.loc.col
            out.append(f"    {shown}")
            out.append("    " + " " * max(0, caret_col - 1) + "^")
        if self.expected:
            out.append(f"  expected {self.expected}")
        if self.context:
            out.append("  " + ", ".join(self.context))
        if self.hint:
            out.append(f"  hint: {self.hint}")
        return "\n".join(out)

    def to_json(self) -> dict:
        d = {"severity": self.severity, "message": self.message}
        if self.loc:
            d.update(file=self.loc.file, line=self.loc.line, column=self.loc.col)
        if self.expected:
            d["expected"] = self.expected
        if self.context:
            d["context"] = list(self.context)
        return d


class SourceError(TampError):
    """One or more located diagnostics (errors first); raised when a file cannot be used."""
    exit_code = exitcodes.INPUT_ERROR

    def __init__(self, diagnostics: list[Diagnostic] | Diagnostic):
        if isinstance(diagnostics, Diagnostic):
            diagnostics = [diagnostics]
        self.diagnostics = diagnostics
        errors = [d for d in diagnostics if d.severity == "error"]
        if errors and errors[0].unsupported:
            self.exit_code = exitcodes.UNSUPPORTED
        super().__init__(self.render())

    @property
    def first(self) -> Diagnostic:
        return self.diagnostics[0]

    def render(self, color: bool = False) -> str:
        errors = [d for d in self.diagnostics if d.severity == "error"]
        text = "\n".join(d.render() for d in self.diagnostics)
        if len(errors) > 1:
            text += f"\n{len(errors)} errors"
        return text


class UnsupportedError(TampError):
    exit_code = exitcodes.UNSUPPORTED


class UsageError(TampError):
    exit_code = exitcodes.USAGE_ERROR


@dataclass
class Reporter:
    """Collects diagnostics for one pass, up to `limit` errors, attaching source lines."""
    sources: dict[str, str] = field(default_factory=dict)   # file -> text
    limit: int = 20
    strict: bool = False
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def error_count(self) -> int:
        return sum(1 for d in self.diagnostics if d.severity == "error")

    def _line(self, loc: Loc | None) -> str | None:
        if loc is None or loc.file not in self.sources:
            return None
        return source_line(self.sources[loc.file], loc.line)

    def error(self, loc, message, *, expected=None, context=(), hint=None):
        if self.error_count >= self.limit:
            return
        self.diagnostics.append(Diagnostic(loc, message, "error", expected, tuple(context), self._line(loc), hint))

    def warn(self, loc, message, *, context=(), hint=None, strict_error=False):
        """A warning, or an error under --strict when `strict_error`."""
        if strict_error and self.strict:
            self.error(loc, message, context=context, hint=hint)
        else:
            self.diagnostics.append(Diagnostic(loc, message, "warning", None, tuple(context), self._line(loc), hint))

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "warning"]

    def raise_if_errors(self):
        if self.error_count:
            ordered = sorted(self.diagnostics, key=lambda d: d.severity != "error")
            raise SourceError(ordered)


def source_line(text: str, line: int) -> str | None:
    start = 0
    for _ in range(line - 1):
        start = text.find("\n", start) + 1
        if start == 0:
            return None
    end = text.find("\n", start)
    return text[start:] if end < 0 else text[start:end]
