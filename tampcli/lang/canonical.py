"""Any model -> its canonical text: PDDL (writer.py), HDDL (hddl_writer.py), a stream file
(stream_writer.py). What `tamp fmt` prints."""
from __future__ import annotations

from .hddl_model import HtnDomain, HtnProblem
from .stream_model import StreamFile

__all__ = ["write"]


def write(model) -> str:
    if isinstance(model, (HtnDomain, HtnProblem)):
        from .hddl_writer import write_hddl

        return write_hddl(model)
    if isinstance(model, StreamFile):
        from .stream_writer import write_stream_file

        return write_stream_file(model)
    from .writer import write as write_pddl

    return write_pddl(model)
