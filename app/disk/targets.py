"""What may be written where, checked before the write path writes (app.files
re-exports all of it): the lab's own files recognised, a target that is not
the lab's refused without --force, a folder that cannot be written, and "-".

How the lab recognises its own files (`written_by_lab`):

- a PNG with a text chunk (tEXt, zTXt or iTXt) whose keyword starts with
  `lightlab-`: the scene (`lightlab-scene`) in renders and screenshots,
  `lightlab-file` in the report's plot; read from the chunk list
  (app.disk.pngfile), never by decoding pixels;
- a text file whose first line contains `MARK` ("Lighting Lab"): the lab's
  TOML (saves, autosaves), Markdown and GLSL begin with a comment naming it
  (`lab_header(...)` makes the comment for each format);
- a text file whose first line is exactly the first line about to be written
  (a CSV's column header: `sweep.csv` from an earlier run), so formats without
  comments need no marker.

A file the lab did not write is never replaced unless `force=True` (`--force`
on the command line; in the GUI, the user's answer to a question):
`ForeignFileError` says so in one line. Its own module (below app.files) so
that the write path stays one module that writes, and these checks one home.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from app.disk.messages import printable
from app.disk.reading import FileReadError, open_regular

MARK = "Lighting Lab"
# A PNG text chunk whose keyword starts with this marks the lab's PNGs
# (renders and screenshots carry "lightlab-scene", report plots PNG_MARK).
PNG_KEY_PREFIX = "lightlab-"
PNG_MARK = "lightlab-file"
# How much of an existing file is read to see whether the lab wrote it.
FIRST_LINE_BYTES = 4096


class FileWriteError(OSError):
    """Why a file could not be written, in one line."""


class ForeignFileError(FileWriteError):
    """The target exists and the lab did not write it."""


def _where(path: Path) -> str:
    return printable(path)


def lab_header(what: str, style: str = "#") -> str:
    """The first line that marks a text file as the lab's: `style` is the
    format's comment opener ("#" TOML, "//" GLSL, "<!--" Markdown)."""
    close = " -->" if style == "<!--" else ""
    return f"{style} Written by {MARK}: {printable(what)}{close}\n"


def written_by_lab(path: Path, first_line: bytes | None = None) -> bool:
    """Whether `path` is a file the lab wrote (module docstring). `first_line`
    is the first line of what is about to be written, if known."""
    from app.disk import pngfile

    try:
        with open_regular(path) as f:
            head = f.read(FIRST_LINE_BYTES)
    except (OSError, FileReadError):
        return False
    if head.startswith(pngfile.SIGNATURE):
        try:
            return pngfile.read(path).marked
        except pngfile.PngError:
            return False
    line = head.split(b"\n", 1)[0]
    if MARK.encode() in line:
        return True
    return first_line is not None and line.rstrip(b"\r") == first_line.rstrip(b"\r") != b""


STANDARD_OUTPUT = Path("-")


def check_not_standard_output(path: Path) -> None:
    """`-o -` means standard output, where a command writes text (`exercise
    new NAME -o -`); every other output path is refused here, in one line,
    before anything is written (it made a file, or a folder, named "-"). A file
    really named "-" is still written by its absolute path."""
    if not path.is_absolute() and path.parts[:1] == STANDARD_OUTPUT.parts:
        raise FileWriteError(f"{_where(path)}: '-' is standard output, which only a command "
                             "that writes text takes (exercise new NAME -o -); give a file or "
                             "folder name")


def check_target(path: Path, *, force: bool = False, first_line: bytes | None = None) -> None:
    """Raise ForeignFileError if `path` exists, the lab did not write it and
    `force` is off; FileWriteError if it is a folder or not a regular file,
    or standard output."""
    check_not_standard_output(path)
    try:
        st = path.stat()
    except FileNotFoundError:
        return
    except OSError as e:
        raise FileWriteError(f"{_where(path)}: cannot write here ({e.strerror})") from None
    if stat.S_ISDIR(st.st_mode):
        raise FileWriteError(f"{_where(path)}: is a folder")
    if not stat.S_ISREG(st.st_mode):
        raise FileWriteError(f"{_where(path)}: is not a regular file; not replacing it")
    if not force and not written_by_lab(path, first_line):
        raise ForeignFileError(
            f"{_where(path)}: exists and was not written by the lab; not replacing it "
            "(choose another name, or pass --force)")


def check_folder(path: Path) -> None:
    """Raise FileWriteError unless a file could be made at `path`: its folder
    exists and is writable, or can be made (nothing but folders on the way)."""
    check_not_standard_output(path)
    folder = path.parent if str(path.parent) else Path(".")
    probe = folder
    while True:
        try:
            st = probe.stat()
        except FileNotFoundError:
            if probe.parent == probe:
                break
            probe = probe.parent
            continue
        except OSError as e:
            raise FileWriteError(f"{_where(path)}: cannot write here ({e.strerror})") from None
        if not stat.S_ISDIR(st.st_mode):
            raise FileWriteError(f"{_where(path)}: cannot write here "
                                 f"({_where(probe)} is a file, not a folder)")
        if not os.access(probe, os.W_OK | os.X_OK):
            raise FileWriteError(f"{_where(path)}: cannot write here "
                                 f"({_where(probe)} is not writable)")
        return
