"""Which language a file is written in, told cheaply (no parsing), so a command can pick its front end."""
from __future__ import annotations

import os
import re

# what only HDDL has: a compound task, a method, an initial task network
_HTN_MARK = re.compile(r"\(\s*:(htn|method|task)\b", re.IGNORECASE)
_COMMENT = re.compile(r";[^\n]*")
_STREAM_HEADER = re.compile(r"\(\s*define\s*\(\s*stream\b", re.IGNORECASE)


def is_hddl(path: str | os.PathLike) -> bool:
    """Whether a file is HDDL: its extension says so, or it declares tasks, methods or an (:htn ...)."""
    if os.path.splitext(path)[1].lower() == ".hddl":
        return True
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError:
        return False
    return is_hddl_text(text)


def is_hddl_text(text: str, name: str = "") -> bool:
    """`is_hddl` for a text already read (a run file's attachment, say)."""
    return name.lower().endswith(".hddl") or bool(_HTN_MARK.search(_COMMENT.sub("", text)))


def grammar_of(path: str | os.PathLike) -> str:
    """The grammar (parser.BUILDERS) that reads a file: "hddl", "stream" for a PDDLStream stream
    file (`(define (stream NAME) ...)`), otherwise "pddl"."""
    if os.path.splitext(path)[1].lower() == ".hddl":
        return "hddl"
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError:
        return "pddl"   # the parser says what is wrong with the file
    return grammar_of_text(text)


def grammar_of_text(text: str, name: str = "") -> str:
    """`grammar_of` for a text already read."""
    if is_hddl_text(text, name):
        return "hddl"
    return "stream" if _STREAM_HEADER.search(_COMMENT.sub("", text)) else "pddl"
