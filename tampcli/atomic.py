"""Writing an output file atomically: a temporary file in the same folder, renamed into place.

A crash or Ctrl-C while writing leaves the old file (or none), never half a file. Every
command that writes a file (plan files, run files, JUnit reports, `fmt -i`) goes through here.
"""
from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable
from typing import BinaryIO

from . import exitcodes
from .lang.errors import TampError


class OutputError(TampError):
    """An output file that cannot be written (the folder vanished, the disk is full, ...)."""
    exit_code = exitcodes.USAGE_ERROR


def write_atomically(path: str | os.PathLike, write: Callable[[BinaryIO], None]) -> str:
    """Call `write(f)` on a temporary binary file beside `path`, then rename it to `path`.

    A symbolic link is followed (its target is replaced); an existing file keeps its
    permissions, a new one gets the umask's.
    """
    target = os.path.realpath(path)
    try:
        mode = stat.S_IMODE(os.stat(target).st_mode)
    except FileNotFoundError:
        mode = 0o666 & ~_umask()
    try:
        fd, tmp = _new_temporary(target)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write it: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise OutputError(f"{path}: cannot write it: {exc.strerror or exc}") from None
        raise
    return target


def write_text_atomically(path: str | os.PathLike, text: str) -> str:
    """`text` as UTF-8 with '\\n' line ends, written atomically."""
    data = text.encode("utf-8")
    return write_atomically(path, lambda f: f.write(data))


def _new_temporary(target: str) -> tuple[int, str]:
    """A new file beside `target`, open for writing, readable by its owner only until renamed."""
    folder, name = os.path.split(target)
    return tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
