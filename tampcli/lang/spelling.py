"""How the files spell the names they declare. tamp reads PDDL case-insensitively (the model is
in lower case); output meant for other tools, such as the IPC 2020 HTN plan format, whose verifier
compares names as written, gives names back as their declarations wrote them.

Only declarations count: a type `A` and a constant `a` are two names to a case-sensitive tool, so
the spelling of `a` is the one in :constants, wherever else `A` appears first."""
from __future__ import annotations

import re

_TOKEN = re.compile(r";[^\n]*|\(|\)|[^\s();]+")
NAMED = (":action", ":task", ":method")           # (:action NAME ...
LISTS = (":objects", ":constants")              # (:objects a b - t c ...)


def original_spellings(*texts: str) -> dict[str, str]:
    """Lower-case name -> its spelling where it is declared (actions, tasks, methods, objects and
    constants), the first declaration winning."""
    out: dict[str, str] = {}
    for text in texts:
        tokens = [t for t in _TOKEN.findall(text) if not t.startswith(";")]
        for i, token in enumerate(tokens):
            keyword = token.lower()
            if keyword in NAMED and i + 1 < len(tokens) and tokens[i + 1] not in "()":
                out.setdefault(tokens[i + 1].lower(), tokens[i + 1])
            elif keyword in LISTS and i > 0 and tokens[i - 1] == "(":
                j, after_dash = i + 1, False
                while j < len(tokens) and tokens[j] not in "()":
                    if tokens[j] == "-":
                        after_dash = True
                    elif after_dash:
                        after_dash = False          # the type, not a name
                    else:
                        out.setdefault(tokens[j].lower(), tokens[j])
                    j += 1
    return out
