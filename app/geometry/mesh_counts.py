"""How many triangles a mesh file will become, read from its bytes before
trimesh parses it (app.geometry.mesh_budget checks the number).

trimesh builds every array before the lab can count triangles: a 24 MB OBJ of
3 million faces took 3 s and 640 MB to be refused, an OBJ of 12,000 faces of
1,000 vertices each 1.1 GiB, and a 215 MB ASCII STL 14 to 32 s in 1.8 GiB. The
counts are cheap to read, and each is what trimesh will make of the file (it
splits a polygon of k vertices into a fan of k - 2 triangles):

- OBJ: k - 2 for each line that starts with `f` and names k >= 3 vertices
  (after trimesh's own reading: the file stripped, `\\` joining a line to the
  next);
- ASCII STL: the numbers on each line after its `vertex`, three a vertex and
  three vertices a triangle (trimesh counts what it reads there, not `facet`s);
- binary STL: the uint32 after the 80-byte header, when the size is exactly
  84 + 50 N (trimesh's own test for binary; any other size it reads as text);
- PLY: `element face N` in the header first, then the faces' list sizes: the
  first face's k for a binary file (trimesh reads every face with the first
  one's size), each face row's k for an ASCII one; `element vertex N` against
  the bytes after the header (each vertex takes one at least);
- OFF: the face count on its first line of numbers, then each face row's k.

A text count streams the file a block at a time without decoding it, keeps
only what the next block still needs of an unfinished line, and stops once
past the limit: the lab never holds more than a few blocks of a file it will
refuse, and stops early on one far over. `count(path, limit)` returns a Count
(None for glTF, which the byte budget bounds) or raises ValueError with a
one-line reason when the header contradicts the file.
"""

from __future__ import annotations

import re
import struct
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

_BLOCK = 1 << 20
_HEADER_BYTES = 64 << 10  # a PLY header or OFF's first lines are far shorter
_TOKEN = 64  # of a row's first token, what is kept while its row runs on
_SPACES = (b" ", b"\t", b"\x0b", b"\x0c")  # a long line is cut between tokens there
# str.splitlines' line breaks (PLY and OFF rows are what it makes), as bytes:
# one byte each, then UTF-8's NEL, LINE and PARAGRAPH SEPARATOR.
_ROW_BREAKS = bytes.maketrans(b"\r\x0b\x0c\x1c\x1d\x1e", b"\n" * 6)
_WIDE_BREAKS = (b"\xc2\x85", b"\xe2\x80\xa8", b"\xe2\x80\xa9")


@dataclass(frozen=True)
class Count:
    """A file's triangles (or faces) and how the lab knows: `said` is the
    message's verb phrase, with {} for the number."""

    number: int
    said: str


def count(path: Path, limit: int) -> Count | None:
    suffix = path.suffix.lower()
    with path.open("rb") as f:
        size = path.stat().st_size
        if suffix == ".obj":
            return _counted(_obj_triangles(_pieces(f, joined=True), limit))
        head = f.read(_HEADER_BYTES)
        if suffix == ".ply":
            return _ply(f, head, size, limit)
        if suffix == ".stl":
            return _stl(f, head, size, limit)
        if suffix == ".off":
            return _off(f, head, limit)
    return None


def _counted(result: tuple[int, bool]) -> Count:
    number, whole = result
    return Count(number, "has {} triangles" if whole else "has at least {} triangles")


# ---------------------------------------------------------------- reading a text


def _pieces(f: BinaryIO, *, joined: bool = False, rows: bool = False,
            start: int = 0) -> Iterator[tuple[bytes, bool]]:
    """The file from `start`, a block at a time, as (piece, ends): a piece of
    whole lines (ends True), or, for a line longer than a block, its parts cut
    between tokens (ends False for all but the part its line ends in). NUL
    bytes are dropped (UTF-16 text reads as ASCII), `\\r\\n` is one line break,
    `joined` makes `\\` at a line's end join it to the next (OBJ), and `rows`
    breaks lines where str.splitlines does (PLY, OFF) and keeps of a long row
    only its first token: a row is read for that alone."""
    f.seek(start)
    carry = b""
    for block in iter(lambda: f.read(_BLOCK), b""):
        text = carry + block.replace(b"\x00", b"")
        held = b""
        if text.endswith(b"\r"):  # its "\n" may open the next block: one break, not two
            text, held = text[:-1], b"\r"
        text = text.replace(b"\r\n", b"\n")
        if joined:
            text = text.replace(b"\\\n", b" ")
        if rows:
            text = text.translate(_ROW_BREAKS)
            for wide in _WIDE_BREAKS:
                text = text.replace(wide, b"\n")
        cut = text.rfind(b"\n") + 1
        if cut:
            yield text[:cut], True
        rest = text[cut:]
        if len(rest) > _BLOCK:  # one line longer than a block: it must not pile up
            if rows:
                # Its first token is all a row is read for; the last bytes may
                # be the start of a break the next block finishes.
                rest = rest.lstrip()[:_TOKEN] + b" " + rest[-3:]
            else:
                between = max(rest.rfind(space) for space in _SPACES) + 1
                if between:
                    yield rest[:between], False
                    rest = rest[between:]
                if len(rest) > _BLOCK:  # one token: its first byte and last ones are what count
                    rest = rest[:1] + b"_" + rest[-8:]
        carry = rest + held
    if carry:
        yield carry, True


# ---------------------------------------------------------------- OBJ and ASCII STL

# A face line of three vertices or more: the text after its `f`.
_OBJ_FACE = re.compile(rb"^f([^\S\n]*\S+[^\S\n]+\S+[^\S\n]+\S[^\n]*)", re.MULTILINE)
_STL_VERTEX = re.compile(rb"vertex([^\n]*)")


def _tokens(found: list[bytes]) -> int:
    return len(b" ".join(found).split())


def _obj_triangles(pieces: Iterator[tuple[bytes, bool]], limit: int) -> tuple[int, bool]:
    total = 0
    face: int | None = None  # the vertices so far of a face line still open
    open_line = False
    stripped = False  # trimesh decodes the file (a UTF-16 mark goes) and strips it first
    for piece, ends in pieces:
        if total > limit:  # and more to read: stop here
            return total, False
        if not stripped:
            piece = piece.lstrip().removeprefix(b"\xff\xfe").removeprefix(b"\xfe\xff").lstrip()
            stripped = bool(piece)
        if open_line:
            end = piece.find(b"\n") if ends else -1
            part = piece if end < 0 else piece[:end]
            if face is not None:
                face += len(part.split())
            if not ends:
                continue
            total += max(face - 2, 0) if face is not None else 0
            open_line, face = False, None
            piece = piece[end + 1:] if end >= 0 else b""
        if ends:
            found = _OBJ_FACE.findall(piece)
            total += _tokens(found) - 2 * len(found)
        elif piece:
            open_line = True
            face = len(piece[1:].split()) if piece[:1] == b"f" else None
    if open_line and face is not None:
        total += max(face - 2, 0)
    return total, True


def _stl_triangles(pieces: Iterator[tuple[bytes, bool]], limit: int) -> tuple[int, bool]:
    numbers = 0
    after: int | None = None  # numbers so far after an open line's `vertex` (None: none yet)
    open_line = False
    for piece, ends in pieces:
        if numbers > 9 * limit:
            return -(-numbers // 9), False
        piece = piece.lower()  # trimesh reads the text in lower case
        if open_line:
            end = piece.find(b"\n") if ends else -1
            part = piece if end < 0 else piece[:end]
            if after is not None:
                after += len(part.split())
            elif (at := part.find(b"vertex")) >= 0:
                after = len(part[at + 6:].split())
            if not ends:
                continue
            numbers += after or 0
            open_line, after = False, None
            piece = piece[end + 1:] if end >= 0 else b""
        if ends:
            numbers += _tokens(_STL_VERTEX.findall(piece))
        else:
            open_line = True
            at = piece.find(b"vertex")
            after = len(piece[at + 6:].split()) if at >= 0 else None
    return -(-numbers // 9), True


def _stl(f: BinaryIO, head: bytes, size: int, limit: int) -> Count | None:
    if len(head) >= 84:
        (declared,) = struct.unpack_from("<I", head, 80)
        if 84 + 50 * declared == size:
            return Count(declared, "declares {} triangles")
        if head.lstrip()[:5].lower() != b"solid" and 84 + 50 * declared > size:
            # Neither binary nor text: the header's count is what is wrong.
            raise ValueError(f"its header declares {declared:,} triangles, which take "
                             f"{84 + 50 * declared:,} bytes; the file has {size:,}")
    return _counted(_stl_triangles(_pieces(f), limit))


# ---------------------------------------------------------------- PLY and OFF rows

_ROW_FIRST = re.compile(rb"^[^\S\n]*(\S*)", re.MULTILINE)  # every row, empty ones too (PLY)
_FILLED_FIRST = re.compile(rb"^[^\S\n]*([^#\s]\S*)", re.MULTILINE)  # rows with numbers (OFF)
_UNFILLED = re.compile(rb"\n[^\S\n]*(?=[\n#])")  # an empty or comment row, after its break


def _row_triangles(f: BinaryIO, start: int, skip: int, rows: int, limit: int, *,
                   filled_only: bool) -> tuple[int, bool]:
    """Sum of k - 2 over the `rows` rows after the first `skip` from `start`,
    k each row's first number: a face's list size. The rows before are
    counted, not read (a block of vertices costs a count of its breaks)."""
    total, seen = 0, 0
    first = _FILLED_FIRST if filled_only else _ROW_FIRST
    for piece, _ in _pieces(f, rows=True, start=start):
        if total > limit:
            return total, False
        body = piece[:-1] if piece.endswith(b"\n") else piece
        here = body.count(b"\n") + 1
        if filled_only:
            here -= len(_UNFILLED.findall(b"\n" + body + b"\n"))
        if seen + here <= skip:
            seen += here
            continue
        tokens = first.findall(body)
        faces = tokens[max(skip - seen, 0):skip + rows - seen]
        seen += len(tokens)
        total += sum(max(_size(k) - 2, 0) for k in faces)
        if seen >= skip + rows:
            break
    return total, True


def _size(token: bytes) -> int:
    """A list size as trimesh reads it; a number too long to be one is huge,
    and text that is none counts nothing (trimesh refuses it)."""
    return max(_number(token.split(b"#", 1)[0]) or 0, 0)


def _number(text: bytes) -> int | None:
    """A header's or a row's whole number, ASCII digits only; past 18 digits
    it is 10**18 (no mesh is that big, and int() would refuse 5,000 digits)."""
    if not re.fullmatch(rb"-?[0-9]+", text):
        return None
    digits = text.lstrip(b"-")
    value = int(digits) if len(digits) <= 18 else 10**18
    return -value if text.startswith(b"-") else value


_PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h",
              "int16": "h", "ushort": "H", "uint16": "H", "int": "i", "int32": "i",
              "uint": "I", "uint32": "I", "float": "f", "float32": "f", "double": "d",
              "float64": "d"}


def _ply(f: BinaryIO, head: bytes, size: int, limit: int) -> Count | None:
    end = head.find(b"end_header")
    if not head.startswith(b"ply") or end < 0:
        return None  # trimesh says what is wrong
    elements: list[tuple[str, int, list[list[str]]]] = []  # name, rows, properties
    encoding = ""
    for line in head[:end].splitlines():
        words = line.decode("ascii", "replace").split()
        if words[:1] == ["format"] and len(words) > 1:
            encoding = words[1]
        elif words[:1] == ["element"] and len(words) == 3:
            number = _number(words[2].encode())
            if number is None:
                continue
            if number < 0:
                raise ValueError(f"its header declares {number} {words[1]} elements")
            elements.append((words[1], number, []))
        elif words[:1] == ["property"] and elements:
            elements[-1][2].append(words[1:])
    follows = size - (end + len(b"end_header"))
    counts = {name: rows for name, rows, _ in elements}
    vertices = counts.get("vertex", 0)
    if vertices > follows:  # every vertex takes a byte at least (its x), in either encoding
        raise ValueError(f"its header declares {vertices:,} vertices, but only "
                         f"{follows:,} bytes follow it")
    if not counts.get("face"):
        return None
    if counts["face"] > limit:
        return Count(counts["face"], "declares {} faces")
    before = [name for name, _, _ in elements].index("face")
    body = head.find(b"\n", end) + 1 or len(head)
    if encoding == "ascii":
        skip = sum(rows for _, rows, _ in elements[:before])
        return _counted(_row_triangles(f, body, skip, counts["face"], limit,
                                       filled_only=False))
    order = "<" if encoding == "binary_little_endian" else ">"
    first = _first_list_size(f, body, order, elements[:before + 1])
    return None if first is None else Count(counts["face"] * max(first - 2, 0),
                                            "has {} triangles")


def _first_list_size(f: BinaryIO, start: int, order: str,
                      elements: list[tuple[str, int, list[list[str]]]]) -> int | None:
    """The last element's vertex list size in its first record, found as
    trimesh finds it: every element's records take its first record's size.
    None where the header names a type trimesh would refuse anyway."""
    offset, found = start, None
    for name, rows, properties in elements:
        record = 0
        for prop in properties:
            if prop[:1] == ["list"] and len(prop) == 4:
                if prop[1] not in _PLY_TYPES or prop[2] not in _PLY_TYPES:
                    return None
                f.seek(offset + record)
                kind = order + _PLY_TYPES[prop[1]]
                raw = f.read(struct.calcsize(kind))
                if len(raw) < struct.calcsize(kind):
                    return None
                (length,) = struct.unpack(kind, raw)
                length = max(int(length), 0)
                if name == "face" and (found is None
                                       or prop[3] in ("vertex_indices", "vertex_index")):
                    found = length
                record += struct.calcsize(kind) + length * struct.calcsize(_PLY_TYPES[prop[2]])
            elif len(prop) == 2 and prop[0] in _PLY_TYPES:
                record += struct.calcsize(_PLY_TYPES[prop[0]])
            else:
                return None
        offset += rows * record
    return found


def _off(f: BinaryIO, head: bytes, limit: int) -> Count | None:
    """OFF's counts line, then its face rows: rows are the lines with numbers
    (trimesh drops comments and empty lines), the first the counts'."""
    rows = [line.split(b"#", 1)[0].split() for line in head.replace(b"\x00", b"").splitlines()]
    rows = [row for row in rows if row]
    header = 0  # rows before the counts: the OFF line, when they are on the next
    if rows and rows[0][0].upper().endswith(b"OFF"):
        rows[0] = rows[0][1:]
        if not rows[0]:
            rows, header = rows[1:], 1
    counts = [_number(x) for x in rows[0][:2]] if rows else []
    if len(counts) < 2:
        return None
    vertices, faces = counts
    if vertices is None or faces is None:
        return None
    if faces > limit:
        return Count(faces, "declares {} faces")
    if vertices < 0 or faces <= 0:
        return None
    return _counted(_row_triangles(f, 0, header + 1 + vertices, faces, limit,
                                   filled_only=True))
