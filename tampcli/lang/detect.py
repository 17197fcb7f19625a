"""Which language a file is written in, told cheaply (no parsing), so a command can pick its front end."""
from __future__ import annotations

import os
import re

# what only HDDL has: a compound task, a method, an initial task network
_HTN_MARK = re.compile(r"\(\s*:(htn|method|task)\b", re.IGNORECASE)
_COMMENT = re.compile(r";[^\n]*")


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
