"""The files of the PDDLStream convention (docs/streams.md): a stream file and its code next to
the domain, so that `tamp plan domain.pddl problem.pddl` needs no other argument."""
from __future__ import annotations

import os

STREAM_FILE_NAMES = ("stream.pddl", "streams.pddl")
CODE_FILE_NAMES = ("streams.py", "stream.py")


def stream_files_next_to(domain: str) -> bool:
    """Whether a stream file and stream code stand next to `domain`."""
    folder = os.path.dirname(domain)
    return any(os.path.isfile(os.path.join(folder, n)) for n in STREAM_FILE_NAMES) and any(
        os.path.isfile(os.path.join(folder, n)) for n in CODE_FILE_NAMES)
