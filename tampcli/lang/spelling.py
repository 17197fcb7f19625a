"""How the files spell their names. tamp reads PDDL case-insensitively (the model is in lower
case); output meant for other tools, such as the IPC 2020 HTN plan format, whose verifier
compares names as written, gives names back as the files first wrote them."""
from __future__ import annotations

import re

_NAME_OR_COMMENT = re.compile(r";[^\n]*|[A-Za-z_@][A-Za-z0-9_\-@]*")


def original_spellings(*texts: str) -> dict[str, str]:
    """Lower-case name -> its first spelling in `texts` (comments skipped)."""
    out: dict[str, str] = {}
    for text in texts:
        for m in _NAME_OR_COMMENT.finditer(text):
            word = m.group()
            if word[0] != ";":
                out.setdefault(word.lower(), word)
    return out
