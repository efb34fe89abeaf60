"""The one write path: every file the lab writes goes through this module.

A write goes to a temporary file beside the target, is flushed to disk, then
renamed over the target, so a crash leaves the old file or the new one, never
a truncated one. No other module opens a file for writing.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO

Writer = Callable[[BinaryIO], object]


class FileWriteError(OSError):
    """Why a file could not be written, in one line."""


def write_file(path: Path, data: bytes | str) -> None:
    """Write `data` (text is written as UTF-8) to `path` atomically."""
    payload = data.encode("utf-8") if isinstance(data, str) else data
    write_stream(path, lambda f: f.write(payload))


def write_stream(path: Path, write: Writer) -> None:
    """Write through `write(fileobj)` into a temporary file beside `path`,
    flush it to disk, then rename it over `path`."""
    directory = path.parent if str(path.parent) else Path(".")
    try:
        directory.mkdir(parents=True, exist_ok=True)
        # A short temporary name: any target name the file system accepts
        # must work, and a long target name plus a suffix might not.
        fd, tmp = tempfile.mkstemp(prefix=".ll-", suffix=".tmp", dir=directory)
    except OSError as e:
        raise FileWriteError(f"{path}: cannot write here ({e.strerror})") from None
    try:
        # mkstemp makes the file private (0600); the lab's files are ordinary files.
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise FileWriteError(f"{path}: could not be written ({e.strerror})") from None
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_via_temp_path(path: Path, write: Callable[[Path], object]) -> None:
    """For a library that must write to a path itself (ffmpeg): `write(tmp)`
    fills a temporary file beside `path` (with the same suffix, which such
    tools read the format from); it is then flushed to disk and renamed over
    `path`. A failed or interrupted write leaves `path` as it was."""
    directory = path.parent if str(path.parent) else Path(".")
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=".ll-", suffix=path.suffix, dir=directory)
        os.close(fd)
    except OSError as e:
        raise FileWriteError(f"{path}: cannot write here ({e.strerror})") from None
    tmp = Path(name)
    try:
        os.chmod(tmp, 0o666 & ~_umask())
        write(tmp)
        with tmp.open("rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise FileWriteError(f"{path}: could not be written ({e.strerror})") from None
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
