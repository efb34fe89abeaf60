"""Mechanism 3, readers check limits before they work: a file's size before
reading it (FIFOs and devices refused), a PNG's scene text by its stored and
its inflated size, a PNG's dimensions from its header, the number of lights
and objects before any item is converted."""

from __future__ import annotations

import os
import struct
import tracemalloc
import zlib
from pathlib import Path

import numpy as np
import pytest

from app import files
from app.disk.pngfile import SCENE_CHUNK, PngError, read
from app.files import FileReadError
from app.model.scene import Scene
from app.scenefiles import presets
from app.scenefiles.images import load_scene_from_png, save_png
from app.scenefiles.presets import PresetError


def _chunk(kind: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))


def _png(width: int, height: int, *chunks: bytes) -> bytes:
    ihdr = _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    # A few bytes of picture data: never decoded, so it need not match the size.
    return (b"\x89PNG\r\n\x1a\n" + ihdr + b"".join(chunks)
            + _chunk(b"IDAT", zlib.compress(b"\0" * 64)) + _chunk(b"IEND", b""))


def _quick(fn: object) -> float:
    """The peak memory `fn` allocates: a refusal made before reading allocates
    little whatever the file's size (no wall-clock time: that is the machine's)."""
    tracemalloc.start()
    try:
        assert callable(fn)
        fn()
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return peak


def test_a_file_is_refused_by_its_size_before_reading(tmp_path: Path) -> None:
    huge = tmp_path / "huge.toml"
    with huge.open("wb") as f:  # a sparse 4 GiB file: reading it would take seconds
        f.truncate(4 << 30)

    def refuse() -> None:
        with pytest.raises(PresetError, match="is 4294967296 bytes; a preset is at most 1 MiB"):
            presets.load(huge)

    assert _quick(refuse) < 1 << 20
    with pytest.raises(FileReadError, match="at most 10 bytes"):
        files.read_limited(huge, 10)


def test_fifos_and_devices_are_refused_without_blocking(tmp_path: Path) -> None:
    fifo = tmp_path / "lesson.toml"
    os.mkfifo(fifo)  # nobody writes: reading would wait forever
    for path in (fifo, Path("/dev/zero")):
        with pytest.raises(PresetError, match="not a regular file"):
            _quick(lambda p=path: presets.load(p))
    with pytest.raises(PresetError, match="not a regular file"):
        load_scene_from_png(Path("/dev/zero"))
    (tmp_path / "d.toml").mkdir()
    with pytest.raises(PresetError, match="is a folder"):
        presets.load(tmp_path / "d.toml")


@pytest.mark.parametrize("kind", ["zTXt", "iTXt"])
def test_a_compressed_scene_bomb_is_refused_while_inflating(tmp_path: Path, kind: str) -> None:
    bomb = zlib.compress(b"#" * (32 << 20), 9)  # 32 MB of comment in about 32 kB
    head = SCENE_CHUNK.encode() + b"\0"
    body = head + (b"\0" + bomb if kind == "zTXt" else b"\1\0\0\0" + bomb)
    path = tmp_path / "bomb.png"
    path.write_bytes(_png(4, 4, _chunk(kind.encode(), body)))

    def refuse() -> None:
        with pytest.raises(PresetError, match="over 1 MiB decompressed"):
            load_scene_from_png(path)

    assert _quick(refuse) < 8 << 20, "never inflated beyond the limit"


def test_a_stored_scene_text_is_refused_by_its_size(tmp_path: Path) -> None:
    body = SCENE_CHUNK.encode() + b"\0" + b"#" * (3 << 20)
    path = tmp_path / "big.png"
    path.write_bytes(_png(4, 4, _chunk(b"tEXt", body)))

    def refuse() -> None:
        with pytest.raises(PresetError, match="scene text is 3145743 bytes; at most 1 MiB"):
            load_scene_from_png(path)

    assert _quick(refuse) < 1 << 20, "the chunk is not read"


def test_dimensions_come_from_the_header_never_from_the_pixels(tmp_path: Path) -> None:
    scene = Scene(title="a huge picture")
    text = presets.dumps(scene).encode()
    path = tmp_path / "wide.png"
    # 50000 x 50000 RGB is 7.5 GB decoded; the file is a few hundred bytes.
    path.write_bytes(_png(50_000, 50_000, _chunk(b"tEXt", SCENE_CHUNK.encode() + b"\0" + text)))
    peak = _quick(lambda: load_scene_from_png(path))
    assert load_scene_from_png(path) == scene and peak < 1 << 20
    assert (read(path).width, read(path).height) == (50_000, 50_000)
    path.write_bytes(_png(70_000, 1))
    with pytest.raises(PngError, match="70000x1 pixels; at most 65536x65536"):
        read(path)


def test_a_lab_png_reads_back_by_the_chunk_reader(tmp_path: Path) -> None:
    """Pillow writes it, app.disk.pngfile reads it: two independent codecs agree."""
    scene = Scene(title="rond-trip é ✓")
    path = tmp_path / "shot.png"
    save_png(path, np.zeros((3, 5, 3), np.uint8), scene)
    info = read(path)
    assert (info.width, info.height, info.marked) == (5, 3, True)
    assert load_scene_from_png(path) == scene


@pytest.mark.parametrize(("key", "limit"), [("lights", presets.MAX_ITEMS["lights"]),
                                            ("objects", presets.MAX_OBJECTS)])
def test_counts_are_checked_before_converting(key: str, limit: int) -> None:
    # Every item is invalid: an error about the count, not about item 0,
    # shows that no item was converted first.
    text = f"{key} = [" + ", ".join(["{ type = 'laser', mesh = 'cloud' }"] * 20_000) + "]\n"
    with pytest.raises(PresetError, match=f"many.toml: {key}: at most {limit} {key}, got 20000"):
        presets.loads(text, "many.toml")
