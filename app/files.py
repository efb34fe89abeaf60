"""The one write path: every file the lab writes goes through this module.

Writing (no other module opens a file for writing):

- `write_file(path, bytes | str, force=False)` and `write_stream(path, fn,
  force=False)`: the data goes to a temporary file with a short name
  (`.ll-XXXXXXXX.tmp`, so any target name the file system accepts works)
  in the target's folder, is fsync'ed, then renamed over the target. A crash
  leaves the old file or the new one, never a truncated one. The temporary
  is removed on any exception, and on SIGINT, SIGTERM and SIGHUP: every
  temporary is made by app.disk.temporaries.new, whose handlers are
  installed while any is live (that module says how each signal ends).
- `write_via_temp_path(path, fn)`: the same for a tool that writes to a path
  itself (ffmpeg): `fn(tmp)` fills a temporary with the target's suffix.
- Foreign files: a file that exists and that the lab did not write is never
  replaced unless `force=True` (`--force` on the command line; in the GUI,
  the user's answer to a question). `ForeignFileError` says so in one line.
- `png_bytes(pixels, texts)`: a PNG encoded in memory (Pillow), for
  `write_file`; `app.scenefiles.images.save_png` adds the scene chunk.

How the lab recognises its own files, and the checks of a target before it is
written (foreign files, folders, "-" for standard output): app.disk.targets,
re-exported here.

Batches (`Plan`): resolve and check every target before the first write.

    plan = files.Plan(force=args.force)
    for source, target in jobs:
        plan.add(target, source=str(source))  # two sources, one target: error naming both
    # plan.add(target, source, first_line=CSV_HEADER): an earlier run's file
    # is known by the first line this run will write (a CSV without a marker).
    plan.check()                 # foreign files, unwritable folders: before any work
    with plan:                   # writes are staged (temporary files) ...
        for ...: plan.write_file(target, data)   # or plan.write_stream(target, fn)
    # ... and renamed over their targets when the block ends without an error.

If the block raises, the staged files whose target did not exist are
renamed into place (new files, nothing replaced), the staged replacements
are dropped (every file that existed before the batch stays byte-identical),
and `BatchError` (a FileWriteError: exit status 2 on the CLI) says what was
written: "...; written before it stopped: o/a.png, o/b.png; nothing else
changed". A failing rename at the end is reported the same way.

Reading (the readers live in app.disk.reading, re-exported here):

- `read_limited(path, max_bytes) -> bytes`: refuses FIFOs, devices and folders
  and files over `max_bytes` by their size before reading a byte;
  `FileReadError` (a one-line OSError) otherwise.
- `set_aside(path, reason="bad") -> Path`: rename a file the lab could not
  use to `NAME.REASON-YYYYMMDD-HHMMSS` in the same folder (never deleted),
  so a bad autosave or settings file never stops the lab from starting.
- `printable(text)` (from app.disk.messages): a user's file name, key or value
  for a one-line message, control characters escaped (`has_control(text)`
  tells whether any is left).
- `move_aside(path, target) -> bool`: a rename that never replaces a file;
  `silence(fd)`: point stdout/stderr at /dev/null once a pipe's reader left.

For a new command (sweep, animate, grade): build a Plan of every output,
`check()` it before the work, write inside `with plan:`, add `--force`
(passed as `Plan(force=...)`), and catch nothing: `lightlab` turns
FileWriteError into its one-line error with exit status 2.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import errno
import io
import os
from collections.abc import Callable
from pathlib import Path
from types import TracebackType
from typing import BinaryIO

import numpy as np

# Re-exported: one import for the writers and readers that quote paths.
from app.disk import temporaries
from app.disk.messages import has_control as has_control
from app.disk.messages import printable as printable

# Re-exported: the readers' home is app.disk.reading (app.disk.pngfile reads through it
# without importing this module); callers keep using files.read_limited & co.
from app.disk.reading import FileReadError as FileReadError
from app.disk.reading import file_size as file_size
from app.disk.reading import open_regular as open_regular
from app.disk.reading import read_limited as read_limited

# Re-exported: the checks of a target (whose file it is, "-") live in app.disk.targets.
from app.disk.targets import FIRST_LINE_BYTES as FIRST_LINE_BYTES
from app.disk.targets import MARK as MARK
from app.disk.targets import PNG_KEY_PREFIX as PNG_KEY_PREFIX
from app.disk.targets import PNG_MARK as PNG_MARK
from app.disk.targets import STANDARD_OUTPUT as STANDARD_OUTPUT
from app.disk.targets import FileWriteError as FileWriteError
from app.disk.targets import ForeignFileError as ForeignFileError
from app.disk.targets import check_folder as check_folder
from app.disk.targets import check_not_standard_output as check_not_standard_output
from app.disk.targets import check_target as check_target
from app.disk.targets import lab_header as lab_header
from app.disk.targets import written_by_lab as written_by_lab
from app.disk.temporaries import remove_live_temporaries as remove_live_temporaries

Writer = Callable[[BinaryIO], object]
# write_file's shape, and Plan.write_file's: for functions that can write either way.
FileWriter = Callable[[Path, "bytes | str"], None]

TEMP_PREFIX, TEMP_SUFFIX = ".ll-", ".tmp"


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a batch; its text says what was written before it stopped."""


class BatchError(FileWriteError):
    """A batch stopped midway; the message lists what was written."""


def _where(path: Path) -> str:
    return printable(path)


def _first_line(payload: bytes) -> bytes:
    return payload[:FIRST_LINE_BYTES].split(b"\n", 1)[0]


# ---------------------------------------------------------------- writing


def write_file(path: Path, data: bytes | str, *, force: bool = False) -> None:
    """Write `data` (text as UTF-8) to `path` atomically; a foreign file in
    the way is refused unless `force`."""
    payload = data.encode("utf-8") if isinstance(data, str) else data
    check_target(path, force=force, first_line=_first_line(payload))
    write_stream(path, lambda f: f.write(payload), force=True)


def write_stream(path: Path, write: Writer, *, force: bool = False) -> None:
    """Write through `write(fileobj)` into a temporary file beside `path`,
    flush it to disk, then rename it over `path`."""
    if not force:
        check_target(path)
    _commit(_stage(path, write), path)


def _through_link(path: Path) -> Path:
    """The file a symbolic link names: a write replaces that file and keeps the
    user's link (renaming over the link itself turned it into a plain file)."""
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def _temporary(path: Path, suffix: str) -> tuple[int, str]:
    """A live temporary beside `path` (app.disk.temporaries.new: the signals
    remove it until it is renamed), with an ordinary file's permissions."""
    check_not_standard_output(path)  # the last gate every write passes, --force or not
    directory = path.parent if str(path.parent) else Path(".")
    try:
        directory.mkdir(parents=True, exist_ok=True)
        # A short temporary name: any target name the file system accepts
        # must work, and a long target name plus a suffix might not.
        fd, tmp = temporaries.new(directory, TEMP_PREFIX, suffix)
    except OSError as e:
        raise FileWriteError(f"{_where(path)}: cannot write here ({e.strerror})") from None
    try:
        # mkstemp makes the file private (0600); the lab's files are ordinary files.
        os.chmod(tmp, 0o666 & ~_umask())
    except BaseException:
        os.close(fd)
        temporaries.drop(tmp)
        raise
    return fd, tmp


def _stage(path: Path, write: Writer) -> str:
    """The temporary file, written and fsync'ed; live until renamed."""
    path = _through_link(path)
    fd, tmp = _temporary(path, TEMP_SUFFIX)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
    except OSError as e:
        temporaries.drop(tmp)
        raise FileWriteError(f"{_where(path)}: could not be written ({e.strerror})") from None
    except BaseException:
        temporaries.drop(tmp)
        raise
    return tmp


def _commit(tmp: str, path: Path) -> None:
    try:
        os.replace(tmp, _through_link(path))
    except OSError as e:
        temporaries.drop(tmp)
        raise FileWriteError(f"{_where(path)}: could not be written ({e.strerror})") from None
    except BaseException:
        temporaries.drop(tmp)
        raise
    temporaries.renamed(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def png_bytes(pixels: np.ndarray, texts: dict[str, str] | None = None) -> bytes:
    """An RGB uint8 (height, width, 3) array as PNG bytes, with iTXt chunks."""
    from PIL import Image, PngImagePlugin

    info = PngImagePlugin.PngInfo()
    for key, value in (texts or {}).items():
        info.add_itxt(key, value)
    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(pixels), mode="RGB").save(
        buffer, format="PNG", pnginfo=info)
    return buffer.getvalue()


# ---------------------------------------------------------------- batches


class Plan:
    """Every target of a batch, checked before the first write; the writes
    staged and renamed into place together (module docstring)."""

    def __init__(self, *, force: bool = False) -> None:
        self.force = force
        self.targets: dict[Path, str] = {}  # target (absolute) -> the source that makes it
        self._named: dict[Path, Path] = {}  # target (absolute) -> as the user named it
        self._first: dict[Path, bytes] = {}  # the first line the target will start with
        self.written: list[Path] = []
        self._staged: list[tuple[str, Path, bool]] = []  # (temporary, target, existed)
        # Folders known to be there (when checked, or made by this batch), and
        # those it made: one that vanishes is not made again (_folder_for).
        self._seen: set[Path] = set()
        self._made: list[Path] = []

    def add(self, target: Path, source: str = "", first_line: str | None = None) -> None:
        """A target and what makes it; `first_line` (a CSV's header, a title),
        if known, lets check() recognise the lab's earlier output by it."""
        check_not_standard_output(target)
        key = Path(os.path.abspath(target))
        other = self.targets.get(key)
        if other is not None and other != source:
            raise FileWriteError(
                f"{_where(target)}: both {printable(other)} and {printable(source)} would be "
                "written to this one file; give them separate output folders")
        self.targets[key] = source
        self._named.setdefault(key, Path(target))
        if first_line is not None:
            self._first[key] = first_line.encode("utf-8")

    def check(self) -> None:
        """Foreign files in the way and unwritable folders, all before any work."""
        for key, target in self._named.items():
            clash = next((p for p in key.parents if p in self._named), None)
            if clash is not None:  # sweep -o s.png --tiles s.png: found only when renaming
                raise FileWriteError(f"{_where(self._named[clash])}: would be both a file and "
                                     f"the folder of {_where(target)}; give them other names")
        for key, target in self._named.items():
            check_folder(target)
            check_target(target, force=self.force, first_line=self._first.get(key))
            folder = key.parent
            while not folder.is_dir() and folder.parent != folder:
                folder = folder.parent
            self._seen.add(folder)  # the nearest folder there now: its going is noticed

    def write_file(self, target: Path, data: bytes | str) -> None:
        payload = data.encode("utf-8") if isinstance(data, str) else data
        self.write_stream(target, lambda f: f.write(payload), _first_line(payload))

    def write_stream(self, target: Path, write: Writer, first_line: bytes | None = None) -> None:
        key = Path(os.path.abspath(target))
        if key not in self.targets:
            self.add(target)
        named = self._named[key]
        existed = key.exists()
        if existed:
            check_target(named, force=self.force,
                         first_line=first_line or self._first.get(key))
        self._folder_for(key)
        self._staged.append((_stage(named, write), named, existed))

    def _folder_for(self, key: Path) -> None:
        """The target's folder, made once if the batch needs it. A folder that
        was there (when checked, or made by this batch) and is gone is not made
        again: someone removed the output midway, and the batch stops in one
        line (a sweep made its emptied tiles folder again and left it)."""
        missing: list[Path] = []
        folder = key.parent
        while not folder.is_dir() and folder.parent != folder:
            if folder in self._seen:
                raise FileWriteError(f"{_where(folder)}: was removed while the command ran; "
                                     "not making it again")
            missing.append(folder)
            folder = folder.parent
        for made in reversed(missing):
            try:
                made.mkdir()
            except FileExistsError:
                pass  # made since, or a file: _stage says which
            except OSError as e:
                raise FileWriteError(f"{_where(made)}: cannot make this folder "
                                     f"({e.strerror})") from None
            else:
                self._made.append(made)
            self._seen.add(made)

    def __enter__(self) -> Plan:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 tb: TracebackType | None) -> None:
        failed: FileWriteError | None = None
        try:
            # Without an error every staged file goes into place; after one,
            # only the finished new files: an old file is never replaced by a
            # failed run.
            self._commit(lambda existed: error is None or not existed)
        except FileWriteError as e:
            failed = e
        finally:
            self._drop_staged()
            if error is not None or failed is not None:
                self._remove_made_folders()
        cause = error if error is not None else failed
        if isinstance(cause, Exception):
            raise BatchError(f"{printable(cause)}; {self.summary()}") from cause
        if isinstance(cause, KeyboardInterrupt):  # Ctrl-C: say what is on disk now
            raise Interrupted(self.summary()) from cause

    def summary(self) -> str:
        if not self.written:
            return "nothing was written"
        names = ", ".join(printable(p) for p in self.written)
        return f"written before it stopped: {names}; nothing else changed"

    def _commit(self, keep: Callable[[bool], bool]) -> None:
        while self._staged:
            tmp, target, existed = self._staged[0]
            if not keep(existed):
                self._staged.pop(0)
                temporaries.drop(tmp)
                continue
            _commit(tmp, target)
            self._staged.pop(0)
            self.written.append(target)

    def _remove_made_folders(self) -> None:
        """The folders this batch made and left empty, after a failure: a
        failed run leaves nothing behind (rmdir removes only an empty one)."""
        for folder in reversed(self._made):
            with contextlib.suppress(OSError):
                folder.rmdir()

    def _drop_staged(self) -> None:
        for tmp, _, _ in self._staged:
            temporaries.drop(tmp)
        self._staged.clear()


# ---------------------------------------------------------------- reading


def set_aside(path: Path, reason: str = "bad") -> Path:
    """Rename `path` to NAME.REASON-STAMP beside it (a number added if taken)
    and return the new path; the file is never deleted."""
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    for n in range(1000):
        target = path.with_name(f"{path.name}.{reason}-{stamp}{f'-{n}' if n else ''}")
        if move_aside(path, target):
            return target
    raise FileWriteError(f"{_where(path)}: no free name to set it aside")


def move_aside(path: Path, target: Path) -> bool:
    """Rename `path` to `target` unless `target` exists (False then): never
    over a file, even one that appeared a moment ago."""
    if target.exists():
        return False
    try:
        os.link(path, target)
    except FileExistsError:
        return False
    except OSError:  # a file system without hard links
        if target.exists():
            return False
        os.rename(path, target)
        return True
    os.unlink(path)
    return True


def silence(fd: int) -> None:
    """Point descriptor `fd` (stdout, stderr) at /dev/null: the reader of a
    pipe went away, and what is left to say goes nowhere."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, fd)
    os.close(devnull)


def write_via_temp_path(path: Path, write: Callable[[Path], object]) -> None:
    """For a library that must write to a path itself (ffmpeg): `write(tmp)`
    fills a temporary file beside `path` (with the same suffix, which such
    tools read the format from); it is then flushed to disk and renamed over
    `path`. A failed or interrupted write (an exception, or SIGINT, SIGTERM
    and SIGHUP, as for every temporary) leaves `path` as it was."""
    path = _through_link(path)
    fd, name = _temporary(path, path.suffix)
    os.close(fd)
    tmp = Path(name)
    try:
        write(tmp)
        with tmp.open("rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        temporaries.drop(name)
        raise FileWriteError(f"{printable(path)}: could not be written "
                             f"({_tool_failure(e, path.parent)})") from None
    except BaseException:
        temporaries.drop(name)
        raise
    temporaries.renamed(name)


def _tool_failure(error: OSError, directory: Path) -> str:
    """Why a tool writing to a path failed, in a few words. ffmpeg's end of the
    pipe breaks with no errno of ours (strerror None: the message said
    "could not be written (None)"); a full disk is the usual reason, so the
    folder's free space is asked before falling back to the error's first line."""
    if error.strerror:
        return error.strerror
    with contextlib.suppress(OSError):
        if os.statvfs(directory).f_bavail == 0:
            return os.strerror(errno.ENOSPC)
    first = (str(error).strip().splitlines() or [type(error).__name__])[0]
    return printable(first[:160])
