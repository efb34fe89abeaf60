"""A PNG's header and the lab's scene text, read from the chunk list only.

Opening or checking a PNG never decodes its pixels, so the cost does not
grow with the picture: the IHDR chunk gives the dimensions, picture data
(IDAT) is skipped by seeking, and the scene text chunk (tEXt, zTXt or iTXt
with the keyword `lightlab-scene`) is refused by its stored size before it
is read, and by its decompressed size while it is inflated (at most
MAX_TEXT_BYTES either way). A file with more than MAX_CHUNKS chunks, or
a chunk that runs past the end, is not a PNG the lab reads.
"""

from __future__ import annotations

import os
import struct
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from app.disk.messages import printable
from app.disk.reading import FileReadError, open_regular

SIGNATURE = b"\x89PNG\r\n\x1a\n"
SCENE_CHUNK = "lightlab-scene"
MAX_TEXT_BYTES = 1 << 20  # the same limit as a preset file
MAX_CHUNKS = 100_000
MAX_SIDE = 1 << 16  # larger than any picture the lab writes (8192)
TEXT_TYPES = (b"tEXt", b"zTXt", b"iTXt")
KEY_PREFIX = b"lightlab-"


class PngError(ValueError):
    """Why a file is not a PNG the lab can read, in one line."""


@dataclass(frozen=True)
class PngInfo:
    width: int
    height: int
    text: str | None  # the scene TOML, if the lab's chunk is there
    marked: bool  # a text chunk's keyword starts with "lightlab-": the lab wrote it


def read(path: Path, keyword: str = SCENE_CHUNK) -> PngInfo:
    try:
        with open_regular(path) as f:
            size = os.fstat(f.fileno()).st_size
            return _read(f, size, keyword.encode("latin-1"), printable(path))
    except FileReadError as e:
        raise PngError(str(e)) from None
    except OSError as e:
        raise PngError(f"{printable(path)}: cannot be read ({e.strerror})") from None


def _read(f: BinaryIO, size: int, keyword: bytes, where: str) -> PngInfo:
    if f.read(8) != SIGNATURE:
        raise PngError(f"{where}: is not a PNG file")
    width = height = 0
    text: str | None = None
    marked = False
    position = 8
    for n in range(MAX_CHUNKS):
        head = f.read(8)
        if len(head) < 8:
            break  # no IEND: a cut file, but its header and text may be whole
        length, kind = struct.unpack(">I4s", head)
        end = position + 8 + length + 4
        if end > size:
            raise PngError(f"{where}: a {kind!r} chunk runs past the end of the file")
        if n == 0:
            if kind != b"IHDR" or length != 13:
                raise PngError(f"{where}: is not a PNG file (no IHDR header)")
            width, height = struct.unpack(">II", f.read(8))
            if not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
                raise PngError(f"{where}: {width}x{height} pixels; at most "
                               f"{MAX_SIDE}x{MAX_SIDE}")
        elif kind == b"IEND":
            break
        elif kind in TEXT_TYPES:
            name = f.read(min(length, 80)).split(b"\0", 1)[0]
            marked = marked or name.startswith(KEY_PREFIX)
            if name == keyword and text is None:
                f.seek(position + 8)
                text = _text_chunk(f, kind, length, keyword, where)
        position = end
        f.seek(position)
    else:
        raise PngError(f"{where}: more than {MAX_CHUNKS} chunks")
    return PngInfo(width, height, text, marked)


def _text_chunk(f: BinaryIO, kind: bytes, length: int, keyword: bytes, where: str) -> str:
    """The text of the chunk at f's position, its stored size checked first."""
    if length > MAX_TEXT_BYTES + 200:
        raise PngError(f"{where}: its scene text is {length} bytes; at most 1 MiB")
    body = f.read(length)
    crc = f.read(4)
    if len(crc) < 4 or zlib.crc32(kind + body) != struct.unpack(">I", crc)[0]:
        raise PngError(f"{where}: its scene text chunk is damaged (CRC)")
    rest = body[len(keyword) + 1:]
    if kind == b"tEXt":
        raw, encoding = rest, "latin-1"
    elif kind == b"zTXt":
        if rest[:1] != b"\0":
            raise PngError(f"{where}: unknown compression in its scene text")
        raw, encoding = _inflate(rest[1:], where), "latin-1"
    else:  # iTXt: flag, method, language\0, translated keyword\0, text
        if len(rest) < 2:
            raise PngError(f"{where}: its scene text chunk is cut short")
        flag, method = rest[0], rest[1]
        parts = rest[2:].split(b"\0", 2)
        if len(parts) < 3:
            raise PngError(f"{where}: its scene text chunk is cut short")
        raw = parts[2]
        if flag:
            if method != 0:
                raise PngError(f"{where}: unknown compression in its scene text")
            raw = _inflate(raw, where)
        encoding = "utf-8"
    try:
        return raw.decode(encoding)
    except UnicodeDecodeError as e:
        raise PngError(f"{where}: its scene text is not UTF-8 (byte {e.start})") from None


def _inflate(data: bytes, where: str) -> bytes:
    inflater = zlib.decompressobj()
    try:
        out = inflater.decompress(data, MAX_TEXT_BYTES + 1)
    except zlib.error:
        raise PngError(f"{where}: its scene text does not decompress") from None
    if len(out) > MAX_TEXT_BYTES:
        raise PngError(f"{where}: its scene text is over 1 MiB decompressed")
    return out
