"""app/disk at its edges (issue 27: each test here kills a mutant of
tests/mutation_python.py that the rest of the suite let through): a file of
exactly the limit, a size in words, a PNG cut in its last CRC, a scene chunk
too large to read, the lab's mark among other text chunks, a nested signal
guard, a file's kind from its first bytes."""

from __future__ import annotations

import signal
import struct
import zlib
from pathlib import Path
from typing import BinaryIO

import pytest

from app.disk import file_kinds, pngfile, temporaries
from app.disk.reading import FileReadError, byte_count, read_limited


def test_a_file_of_exactly_the_limit_is_read_and_one_byte_more_is_not(tmp_path: Path) -> None:
    path = tmp_path / "f.toml"
    path.write_bytes(b"x" * 100)
    assert read_limited(path, 100) == b"x" * 100
    with pytest.raises(FileReadError, match="is 100 bytes; at most 99 bytes"):
        read_limited(path, 99)


def test_sizes_are_said_in_the_largest_whole_unit() -> None:
    assert byte_count(1 << 20) == "1 MiB"
    assert byte_count(64 << 10) == "64 KiB"
    assert byte_count(3 << 19) == "1536 KiB", "1.5 MiB is not '1 MiB'"
    assert byte_count((1 << 20) + 1) == "1048577 bytes"
    assert byte_count(1000) == "1000 bytes"


def _chunk(kind: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + kind + body + struct.pack(
        ">I", zlib.crc32(kind + body))


def _png(*chunks: bytes) -> bytes:
    ihdr = _chunk(b"IHDR", struct.pack(">IIBBBBB", 3, 2, 8, 2, 0, 0, 0))
    return pngfile.SIGNATURE + ihdr + b"".join(chunks)


def test_a_chunk_cut_in_its_crc_runs_past_the_end(tmp_path: Path) -> None:
    """A chunk's length counts its data only; its 4-byte CRC follows. A file
    that ends inside that CRC is cut short, and says so."""
    path = tmp_path / "cut.png"
    whole = _png(_chunk(b"tEXt", b"Comment\0hello"))
    path.write_bytes(whole)
    assert pngfile.read(path).width == 3  # control: the whole file reads
    path.write_bytes(whole[:-2])
    with pytest.raises(pngfile.PngError, match="runs past the end of the file"):
        pngfile.read(path)


def test_a_scene_chunk_over_the_limit_is_refused_by_its_stored_size(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Refused from the chunk's length field, before its body is read: the
    reader's read of the body is watched, and never asked for 2 MiB."""
    path = tmp_path / "big.png"
    body = pngfile.SCENE_CHUNK.encode() + b"\0" + b"a" * (2 << 20)
    path.write_bytes(_png(_chunk(b"tEXt", body), _chunk(b"IEND", b"")))
    reads: list[int] = []
    real_open = pngfile.open_regular

    class Watched:
        """The file pngfile reads, each read's size noted."""

        def __init__(self, f: BinaryIO) -> None:
            self.f = f

        def __getattr__(self, name: str) -> object:
            return getattr(self.f, name)

        def __enter__(self) -> Watched:
            return self

        def __exit__(self, *exc: object) -> None:
            self.f.close()

        def read(self, n: int = -1) -> bytes:
            reads.append(n)
            return self.f.read(n)

    monkeypatch.setattr(pngfile, "open_regular", lambda p: Watched(real_open(p)))
    with pytest.raises(pngfile.PngError, match=r"its scene text is \d+ bytes; at most 1 MiB"):
        pngfile.read(path)
    assert max(reads) < 1 << 20, "the text was not read to find out"


def test_the_labs_mark_holds_whatever_text_chunk_follows_it(tmp_path: Path) -> None:
    """A PNG the lab wrote, then opened and saved by a tool that adds its own
    text chunk after the lab's (a Software tag): still the lab's file."""
    path = tmp_path / "shot.png"
    lab = _chunk(b"tEXt", pngfile.SCENE_CHUNK.encode() + b"\0title = 'x'\n")
    other = _chunk(b"tEXt", b"Software\0an image editor")
    path.write_bytes(_png(lab, other, _chunk(b"IEND", b"")))
    info = pngfile.read(path)
    assert info.marked and info.text == "title = 'x'\n"
    path.write_bytes(_png(other, _chunk(b"IEND", b"")))
    assert not pngfile.read(path).marked  # control: no lab chunk, no mark


def test_nested_temporaries_put_the_original_handlers_back(tmp_path: Path) -> None:
    """A write inside a batch has two temporaries live at once; when both are
    done, the handlers are the ones from before the first, not the write
    path's own."""
    import os

    before = {s: signal.getsignal(s) for s in temporaries.SIGNALS}
    fd_a, a = temporaries.new(tmp_path, ".ll-", ".png")
    inside = {s: signal.getsignal(s) for s in temporaries.SIGNALS}
    fd_b, b = temporaries.new(tmp_path, ".ll-", ".png")
    os.close(fd_a)
    os.close(fd_b)
    temporaries.drop(b)
    assert {s: signal.getsignal(s) for s in temporaries.SIGNALS} == inside
    assert inside != before, "the write path's own handlers were in place"
    temporaries.drop(a)
    assert {s: signal.getsignal(s) for s in temporaries.SIGNALS} == before
    assert not list(tmp_path.iterdir()), "both temporaries removed"


def test_a_files_kind_comes_from_its_first_bytes_not_from_bytes_inside(tmp_path: Path) -> None:
    preset = tmp_path / "lesson"  # a preset without a suffix; "BM" and "%PDF" inside
    preset.write_bytes(b'title = "ABM %PDF"\n')
    assert file_kinds.not_a_scene(preset) is None
    picture = tmp_path / "photo"
    picture.write_bytes(b"\xff\xd8\xff\xe0rest of a JPEG")
    assert file_kinds.not_a_scene(picture) == (
        f"it is a JPEG image, not a scene; {file_kinds.WHAT_THE_LAB_OPENS}")
