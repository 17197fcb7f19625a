"""A minimal PNG writer (8-bit RGB, zlib), and a folder of numbered frames written atomically.

The file is the PNG specification's smallest complete form: the signature, IHDR, one IDAT
holding the zlib stream of the rows (each prefixed with filter type 0, "none": rendered scenes
are flat colours that deflate well unfiltered), and IEND; every chunk ends with the CRC-32 of
its type and data.
"""
from __future__ import annotations

import contextlib
import os
import shutil
import struct
import tempfile
import zlib
from collections.abc import Sequence
from pathlib import Path

from ..atomic import write_atomically

SIGNATURE = b"\x89PNG\r\n\x1a\n"
FRAME_NAME = "frame-{:04d}.png"


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def encode_png(rgb) -> bytes:
    """The PNG of an RGB image (height x width x 3, uint8)."""
    import numpy as np

    pixels = np.ascontiguousarray(rgb, dtype=np.uint8)
    if pixels.ndim != 3 or pixels.shape[2] != 3:
        raise ValueError(f"an RGB image is height x width x 3, not {'x'.join(map(str, pixels.shape))}")
    height, width, _ = pixels.shape
    rows = np.concatenate([np.zeros((height, 1), np.uint8), pixels.reshape(height, width * 3)], axis=1)
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)   # 8 bits, RGB, deflate, no interlace
    return SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)) + _chunk(b"IEND", b"")


def write_png(path: str | Path, rgb) -> Path:
    data = encode_png(rgb)
    return Path(write_atomically(path, lambda f: f.write(data)))


def _only_frames(folder: Path) -> bool:
    """Whether a folder holds nothing but frames an earlier render wrote (safe to replace)."""
    return all(entry.is_file() and entry.name.startswith("frame-") and entry.suffix == ".png"
               for entry in folder.iterdir())


def write_frames(folder: str | Path, images: Sequence) -> Path:
    """frame-0000.png, frame-0001.png ... in `folder`, all or nothing.

    The frames go into a temporary folder beside it, renamed into place once complete; a folder
    already there is replaced only if it is empty or holds an earlier render's frames alone."""
    target = Path(os.path.realpath(str(folder)))
    if target.exists():
        if not target.is_dir():
            raise FileExistsError(f"{folder} is a file, not a folder")
        if not _only_frames(target):
            raise FileExistsError(f"{folder} holds other files; give an empty or new folder")
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    old = None
    try:
        for k, image in enumerate(images):
            (staging / FRAME_NAME.format(k)).write_bytes(encode_png(image))
        os.chmod(staging, 0o777 & ~_umask())
        if target.exists():
            # a folder cannot be renamed over a non-empty one: move the old render aside first
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".old", dir=target.parent))
            os.rmdir(old)
            os.replace(target, old)
        os.replace(staging, target)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        if old is not None and not target.exists():
            with contextlib.suppress(OSError):
                os.replace(old, target)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return target


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
