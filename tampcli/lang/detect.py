"""Which language a file is written in, told cheaply (no parsing), so a command can pick its front end."""
from __future__ import annotations

import os
import re

# what only HDDL has: a compound task, a method, an initial task network
_HTN_MARK = re.compile(r"\(\s*:(htn|method|task)\b", re.IGNORECASE)
_COMMENT = re.compile(r";[^\n]*")


def is_hddl(path: str | os.PathLike) -> bool:
    """Whether a file is HDDL: its extension says so, or it declares tasks, methods or an (:htn ...)
    (a pipe or a device is read only by the parser: PDDL, unless named .hddl)."""
    if os.path.splitext(path)[1].lower() == ".hddl":
        return True
    import stat

    from .parser import MAX_FILE_BYTES

    try:
        if not stat.S_ISREG(os.stat(path).st_mode):     # a pipe read here would be gone for the parser
            return False
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read(MAX_FILE_BYTES)
    except OSError:
        return False
    return is_hddl_text(text)


def is_hddl_text(text: str, name: str = "") -> bool:
    """`is_hddl` for a text already read (a run file's attachment, say)."""
    return name.lower().endswith(".hddl") or bool(_HTN_MARK.search(_COMMENT.sub("", text)))
