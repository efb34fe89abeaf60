"""Reading a user's file safely: the one read path under app.files.

- `open_regular(path)`: opens for reading without blocking, refusing FIFOs,
  devices and folders (a FIFO named as a preset must not hang the lab);
- `read_limited(path, max_bytes) -> bytes`: the whole file, refused by its
  size before a byte is read when it is over `max_bytes`;
- `FileReadError`: why a file was not read, in one line ("PATH: reason").

Its own module so that app.disk.pngfile (which app.files uses to recognise the
lab's PNGs) reads through it without a files <-> pngfile import cycle;
app.files re-exports all of it.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import BinaryIO

from app.disk.messages import printable


class FileReadError(OSError):
    """Why a file was not read, in one line: "PATH: reason"."""

    def __init__(self, path: Path, reason: str) -> None:
        self.path, self.reason = path, reason
        super().__init__(f"{printable(path)}: {reason}")


def open_regular(path: Path) -> BinaryIO:
    """Open for reading, refusing FIFOs, devices and folders without blocking."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise FileReadError(path, "no such file") from None
    except IsADirectoryError:
        raise FileReadError(path, "is a folder, not a file") from None
    except OSError as e:
        raise FileReadError(path, f"cannot be read ({e.strerror})") from None
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        os.close(fd)
        what = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise FileReadError(path, f"is {what}; not reading it")
    return os.fdopen(fd, "rb")


def file_size(path: Path) -> int:
    with open_regular(path) as f:
        return os.fstat(f.fileno()).st_size


def read_limited(path: Path, max_bytes: int) -> bytes:
    """The whole file, if it is a regular file of at most `max_bytes` bytes
    (checked by its size before reading, and again while reading)."""
    with open_regular(path) as f:
        size = os.fstat(f.fileno()).st_size
        if size > max_bytes:
            raise FileReadError(path, f"is {size} bytes; at most {byte_count(max_bytes)}")
        try:
            data = f.read(max_bytes + 1)
        except OSError as e:
            raise FileReadError(path, f"cannot be read ({e.strerror})") from None
    if len(data) > max_bytes:  # it grew while being read
        raise FileReadError(path, f"is over {byte_count(max_bytes)}")
    return data


def byte_count(n: int) -> str:
    if n >= 1 << 20 and n % (1 << 20) == 0:
        return f"{n >> 20} MiB"
    if n >= 1 << 10 and n % (1 << 10) == 0:
        return f"{n >> 10} KiB"
    return f"{n} bytes"
