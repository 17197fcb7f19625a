"""A minimal animated-GIF writer (GIF89a), so that rendering needs no imaging library.

Colours: one fixed global palette, the 6x6x6 web cube (216 colours) plus 39 greys, and one
transparent entry. Each pixel takes the nearer of its nearest cube colour and its nearest grey,
which keeps the grey table, counter and shadows from banding.

Size: a frame stores only the rectangle that changed since the frame before, and inside it the
unchanged pixels as the transparent index, which the previous frame shows through (disposal
"leave in place"). A robot moving over a still scene then costs a fraction of a full frame,
and LZW (the pure-Python loop below) has far fewer distinct strings to code.

The format is the GIF89a specification's: header, logical screen descriptor, global colour
table, the NETSCAPE2.0 application extension for looping, then per frame a graphic control
extension (delay, transparency, disposal) and an image descriptor with its LZW data in
sub-blocks of at most 255 bytes, and the trailer.
"""
from __future__ import annotations

import struct
from collections.abc import Sequence
from pathlib import Path

from ..atomic import write_atomically

CUBE_LEVELS = 6
GREYS = 39
TRANSPARENT = 255                 # the palette's last entry: "the previous frame shows through"
MIN_CODE_SIZE = 8                 # bits per palette index
MAX_CODE = 4095                   # LZW codes are at most 12 bits


def palette():
    """The 256 palette entries as a (256, 3) uint8 array: cube, greys, then the transparent slot."""
    import numpy as np

    levels = np.arange(CUBE_LEVELS) * 51
    r, g, b = np.meshgrid(levels, levels, levels, indexing="ij")
    cube = np.stack([r.ravel(), g.ravel(), b.ravel()], axis=1)
    greys = np.repeat(_grey_levels()[:, None], 3, axis=1)
    return np.concatenate([cube, greys, np.zeros((1, 3))]).astype(np.uint8)


def _grey_levels():
    import numpy as np

    return np.round(np.linspace(0, 255, GREYS + 2)[1:-1]).astype(np.int32)


# 4x4 Bayer matrix: thresholds spread evenly over a tile, so flat shading becomes a fine,
# stable pattern of two neighbouring palette colours instead of one band (and a still region
# quantises to the same pixels in every frame, which keeps the frame deltas small).
BAYER = ((0, 8, 2, 10), (12, 4, 14, 6), (3, 11, 1, 9), (15, 7, 13, 5))


def quantize(rgb, dither: bool = True):
    """Palette indices (height x width, uint8) for an RGB image (height x width x 3, uint8).

    A pixel is given a grey when the nearest grey is nearer than the nearest cube colour, then
    rounded within its kind with the ordered-dither offset (none with `dither` off)."""
    import numpy as np

    pixels = np.asarray(rgb, dtype=np.float32)
    height, width = pixels.shape[:2]
    greys = _grey_levels().astype(np.float32)
    cube_step, grey_step = 51.0, 255.0 / (GREYS + 1)
    nearest = np.clip(np.round(pixels / cube_step), 0, CUBE_LEVELS - 1)
    cube_error = ((pixels - nearest * cube_step) ** 2).sum(axis=-1)
    mean = pixels.mean(axis=-1)
    grey_nearest = np.clip(np.round(mean / grey_step - 1), 0, GREYS - 1).astype(np.int32)
    grey_error = ((pixels - greys[grey_nearest][..., None]) ** 2).sum(axis=-1)
    use_grey = grey_error < cube_error
    if dither:
        tile = (np.asarray(BAYER, dtype=np.float32) + 0.5) / 16 - 0.5
        offset = np.tile(tile, (height // 4 + 1, width // 4 + 1))[:height, :width]
    else:
        offset = np.zeros((height, width), np.float32)
    cube = np.clip(np.floor(pixels / cube_step + 0.5 + offset[..., None]), 0, CUBE_LEVELS - 1).astype(np.int32)
    cube_index = cube[..., 0] * 36 + cube[..., 1] * 6 + cube[..., 2]
    # the grey levels are rounded, so a pixel's place among them is read off the levels themselves
    place = np.interp(mean, greys, np.arange(GREYS, dtype=np.float32))
    grey = np.clip(np.floor(place + 0.5 + offset), 0, GREYS - 1).astype(np.int32)
    return np.where(use_grey, CUBE_LEVELS ** 3 + grey, cube_index).astype(np.uint8)


def lzw_encode(indices: bytes, min_code_size: int = MIN_CODE_SIZE) -> bytes:
    """GIF's variable-length LZW of a sequence of palette indices (the image data's bytes).

    Codes start one bit wider than the indices and widen when the table outgrows them; a full
    table (4096 codes) is started afresh with a clear code, as the specification allows.
    """
    clear = 1 << min_code_size
    end = clear + 1
    out = bytearray()
    bits = nbits = 0
    size = min_code_size + 1
    next_code = end + 1
    table: dict[int, int] = {}

    def emit(code: int):
        nonlocal bits, nbits
        bits |= code << nbits
        nbits += size
        while nbits >= 8:
            out.append(bits & 0xFF)
            bits >>= 8
            nbits -= 8

    emit(clear)
    if not indices:
        emit(end)
        if nbits:
            out.append(bits & 0xFF)
        return bytes(out)
    prefix = indices[0]
    for value in indices[1:]:
        key = (prefix << 8) | value
        code = table.get(key)
        if code is not None:
            prefix = code
            continue
        emit(prefix)
        if next_code <= MAX_CODE:
            table[key] = next_code
            next_code += 1
            # The decoder builds its table one code behind the encoder, so the width grows
            # only once a code that needs the extra bit has been assigned.
            if next_code > (1 << size) and size < 12:
                size += 1
        else:
            emit(clear)
            table.clear()
            size = min_code_size + 1
            next_code = end + 1
        prefix = value
    emit(prefix)
    emit(end)
    if nbits:
        out.append(bits & 0xFF)
    return bytes(out)


def _sub_blocks(data: bytes) -> bytes:
    out = bytearray()
    for k in range(0, len(data), 255):
        chunk = data[k:k + 255]
        out.append(len(chunk))
        out += chunk
    out.append(0)                 # the block terminator
    return bytes(out)


def encode_gif(images: Sequence, delay: float = 0.1, loop: int = 0) -> bytes:
    """An animated GIF of RGB images (all height x width x 3, uint8), `delay` seconds apart,
    repeating `loop` times (0: for ever)."""
    import numpy as np

    if not len(images):
        raise ValueError("a GIF needs at least one image")
    frames = [quantize(image) for image in images]
    height, width = frames[0].shape
    if any(f.shape != (height, width) for f in frames):
        raise ValueError("every image of a GIF must have the same size")
    if not (0 < width < 65536 and 0 < height < 65536):
        raise ValueError(f"a GIF is at most 65535 pixels a side, not {width}x{height}")
    hundredths = max(1, round(delay * 100))

    out = bytearray(b"GIF89a")
    # logical screen: global colour table of 2^(7+1) entries, 8 bits of colour resolution
    out += struct.pack("<HHBBB", width, height, 0x80 | (7 << 4) | 7, 0, 0)
    out += palette().tobytes()
    out += b"\x21\xff\x0bNETSCAPE2.0\x03\x01" + struct.pack("<H", loop) + b"\x00"

    # Merge repeated images into longer delays, then store only what changed.
    runs: list[list] = []
    for f in frames:
        if runs and np.array_equal(runs[-1][0], f):
            runs[-1][1] += hundredths
        else:
            runs.append([f, hundredths])
    previous = None
    for f, ticks in runs:
        if previous is None:
            left, top, part, transparent = 0, 0, f, False
        else:
            changed = f != previous
            rows, cols = np.flatnonzero(changed.any(axis=1)), np.flatnonzero(changed.any(axis=0))
            top, bottom, left, right = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
            part = np.where(changed[top:bottom, left:right], f[top:bottom, left:right], TRANSPARENT)
            transparent = True
        previous = f
        while ticks > 0:          # a delay field holds at most 65535 hundredths
            this, ticks = min(ticks, 65535), ticks - min(ticks, 65535)
            # disposal 1: leave the frame in place for the next one to draw over
            out += b"\x21\xf9\x04" + struct.pack("<BHB", (1 << 2) | int(transparent), this,
                                                 TRANSPARENT if transparent else 0) + b"\x00"
            h, w = part.shape
            out += b"\x2c" + struct.pack("<HHHHB", int(left), int(top), w, h, 0)
            out.append(MIN_CODE_SIZE)
            out += _sub_blocks(lzw_encode(np.ascontiguousarray(part, dtype=np.uint8).tobytes()))
            if ticks:             # the rest of a long still: an unchanged 1x1 patch
                part, left, top, transparent = np.full((1, 1), TRANSPARENT, np.uint8), 0, 0, True
    out.append(0x3B)
    return bytes(out)


def write_gif(path: str | Path, images: Sequence, delay: float = 0.1, loop: int = 0) -> Path:
    """`encode_gif` written atomically (a temporary file renamed into place)."""
    data = encode_gif(images, delay, loop)
    return Path(write_atomically(path, lambda f: f.write(data)))
