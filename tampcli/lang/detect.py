"""Which language a file is written in, told cheaply (no parsing), so a command can pick its front end."""
from __future__ import annotations

import os
import re

# what only HDDL has: a compound task, a method, an initial task network
_HTN_MARK = re.compile(r"\(\s*:(htn|method|task)\b", re.IGNORECASE)
_COMMENT = re.compile(r";[^\n]*")
_STREAM_HEADER = re.compile(r"\(\s*define\s*\(\s*stream\b", re.IGNORECASE)


def is_hddl(path: str | os.PathLike) -> bool:
    """Whether a file is HDDL: its extension says so, or it declares tasks, methods or an (:htn ...)
    (a pipe or a device is read only by the parser: PDDL, unless named .hddl)."""
    if os.path.splitext(path)[1].lower() == ".hddl":
        return True
    text = _head(path)
    return text is not None and is_hddl_text(text)


def _head(path) -> str | None:
    """A regular file's text up to the parser's cap; None for anything else (a pipe read here would
    be gone for the parser, a device never ends) or a file that cannot be read."""
    import stat

    from .parser import MAX_FILE_BYTES

    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            return None
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read(MAX_FILE_BYTES)
    except OSError:
        return None


def is_hddl_text(text: str, name: str = "") -> bool:
    """`is_hddl` for a text already read (a run file's attachment, say)."""
    return name.lower().endswith(".hddl") or bool(_HTN_MARK.search(_COMMENT.sub("", text)))


def grammar_of(path: str | os.PathLike) -> str:
    """The grammar (parser.BUILDERS) that reads a file: "hddl", "stream" for a PDDLStream stream
    file (`(define (stream NAME) ...)`), otherwise "pddl"."""
    if os.path.splitext(path)[1].lower() == ".hddl":
        return "hddl"
    text = _head(path)
    return "pddl" if text is None else grammar_of_text(text)   # None: the parser says what is wrong


def grammar_of_text(text: str, name: str = "") -> str:
    """`grammar_of` for a text already read."""
    if is_hddl_text(text, name):
        return "hddl"
    return "stream" if _STREAM_HEADER.search(_COMMENT.sub("", text)) else "pddl"
