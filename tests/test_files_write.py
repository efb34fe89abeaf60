"""Mechanism 1, the one write path: atomic writes, temporaries removed on any
exception and on SIGINT/SIGTERM/SIGHUP, foreign files never replaced without
force; a folder that cannot be written is one line, a full disk keeps the old
file, and a save killed at any moment leaves a whole file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
import pytest
from PIL import Image

from app import files
from app.files import FileWriteError, ForeignFileError, write_stream
from app.model.scene import Scene
from app.scenefiles import presets
from app.scenefiles.images import ImageWriteError, load_scene_from_png, save_png
from tests.conftest import ROOT
from tests.files_support import temporaries


def test_a_write_replaces_the_whole_file_with_ordinary_permissions(tmp_path: Path) -> None:
    target = tmp_path / "a.toml"
    files.write_file(target, files.lab_header("test") + "x = 1\n")
    files.write_file(target, files.lab_header("test") + "x = 2\n")
    assert target.read_text().endswith("x = 2\n")
    umask = os.umask(0)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask
    assert temporaries(tmp_path) == []


def test_any_name_the_file_system_accepts_works(tmp_path: Path) -> None:
    # 255 bytes: the longest name ext4 takes; a "NAME.tmp" temporary would not fit.
    target = tmp_path / ("é" * 125 + "x.png")
    assert len(target.name.encode()) == 255
    save_png(target, np.zeros((2, 2, 3), np.uint8), Scene(title="long"))
    assert target.exists()
    assert temporaries(tmp_path) == []


def test_an_exception_in_the_writer_leaves_no_temporary(tmp_path: Path) -> None:
    def broken(f: BinaryIO) -> None:
        f.write(b"half")
        raise RuntimeError("the encoder failed")

    with pytest.raises(RuntimeError):
        files.write_stream(tmp_path / "x.png", broken)
    assert list(tmp_path.iterdir()) == []


def _photo(path: Path) -> None:
    Image.new("RGB", (3, 3), (200, 10, 10)).save(path)


@pytest.mark.parametrize("kind", ["photo.png", "notes.md", "data.csv", "lesson.toml"])
def test_a_foreign_file_is_replaced_only_with_force(tmp_path: Path, kind: str) -> None:
    target = tmp_path / kind
    if kind.endswith(".png"):
        _photo(target)
    else:
        target.write_text("my own header,first line\n1,2\n")
    before = target.read_bytes()
    with pytest.raises(ForeignFileError, match=r"not written by the lab.*--force"):
        files.write_file(target, "a,b\n1,2\n")
    assert target.read_bytes() == before
    assert not files.written_by_lab(target)
    files.write_file(target, "a,b\n1,2\n", force=True)
    assert target.read_bytes() == b"a,b\n1,2\n"
    assert temporaries(tmp_path) == []


def test_the_labs_own_files_are_recognised(tmp_path: Path) -> None:
    shot = tmp_path / "shot.png"
    save_png(shot, np.zeros((2, 2, 3), np.uint8), Scene(title="one"))
    save_png(shot, np.zeros((2, 2, 3), np.uint8), Scene(title="two"))  # no force needed
    plot = tmp_path / "plot.png"
    files.write_file(plot, files.png_bytes(np.zeros((2, 2, 3), np.uint8),
                                           {files.PNG_MARK: "test"}))
    toml = tmp_path / "scene.toml"
    files.write_file(toml, files.lab_header("a scene") + presets.dumps(Scene()))
    csv = tmp_path / "sweep.csv"
    files.write_file(csv, "mesh,error\nsphere,1\n")  # new: no marker needed
    for path in (shot, plot, toml):
        assert files.written_by_lab(path), path
    # A CSV is the lab's when its header is the one about to be written ...
    files.write_file(csv, "mesh,error\nteapot,2\n")
    # ... and someone else's when it is not.
    with pytest.raises(ForeignFileError):
        files.write_file(csv, "other,header\n")
    assert presets.loads(toml.read_text()) == Scene()


def test_the_labs_mark_counts_on_the_first_line_only(tmp_path: Path) -> None:
    """A user's file that mentions the lab further down (notes quoting a
    saved file, a copied header) is not the lab's: only the first line marks."""
    notes = tmp_path / "notes.toml"
    notes.write_text("# my notes\n" + files.lab_header("a scene") + "x = 1\n")
    assert not files.written_by_lab(notes)
    with pytest.raises(ForeignFileError):
        files.write_file(notes, files.lab_header("a scene") + "x = 2\n")
    assert notes.read_text().startswith("# my notes\n")


def test_a_folder_or_a_fifo_in_the_way_is_refused(tmp_path: Path) -> None:
    (tmp_path / "dir.png").mkdir()
    with pytest.raises(FileWriteError, match="is a folder"):
        files.write_file(tmp_path / "dir.png", b"x", force=True)
    os.mkfifo(tmp_path / "pipe.png")
    with pytest.raises(FileWriteError, match="not a regular file"):
        files.write_file(tmp_path / "pipe.png", b"x", force=True)


SLOW_SAVE = """
import signal, sys, time
from pathlib import Path
from app import files
# The dispositions a lab started from a terminal has: a runner started in the
# background (nohup, `&`) hands its children SIGINT and SIGHUP ignored, and
# an ignored signal would leave this save running to its end.
signal.signal(signal.SIGINT, signal.default_int_handler)
signal.signal(signal.SIGHUP, signal.SIG_DFL)
signal.signal(signal.SIGTERM, signal.SIG_DFL)
target, writer = Path(sys.argv[1]), sys.argv[2]
def slow(f):
    for _ in range(10_000):
        f.write(b"x" * (1 << 16))
        f.flush()
        if _ == 2:
            print("writing", flush=True)
        time.sleep(0.005)
if writer == "write_stream":
    files.write_stream(target, slow, force=True)
else:  # as ffmpeg writes a video for animate: to the temporary's path
    def tool(tmp):
        with tmp.open("ab") as f:
            slow(f)
    files.write_via_temp_path(target, tool)
"""


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP],
                         ids=lambda s: s.name)
@pytest.mark.parametrize(("writer", "name"), [("write_stream", "big.png"),
                                              ("write_via_temp_path", "clip.mp4")])
def test_a_signal_during_a_large_save_leaves_no_temporary(
        tmp_path: Path, sig: signal.Signals, writer: str, name: str) -> None:
    """Every writer's temporary is made where the handlers are (before:
    write_via_temp_path installed none, and SIGTERM or SIGHUP during animate
    left .ll-XXXXXXXX.mp4 behind)."""
    target = tmp_path / name
    target.write_bytes(b"the old file")  # replaced only by a whole new one
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-c", SLOW_SAVE, str(target), writer], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "writing"
    assert len(list(tmp_path.glob(".ll-*"))) == 1, "the save is under way"
    time.sleep(0.05)
    proc.send_signal(sig)
    proc.wait(timeout=20)
    # The process ends by the signal, as it would without the lab's handlers
    # (SIGINT through Python's KeyboardInterrupt, which exits by SIGINT).
    assert proc.returncode == -sig
    assert list(tmp_path.glob(".ll-*")) == []
    assert target.read_bytes() == b"the old file"


def test_handlers_are_put_back_after_a_write(tmp_path: Path) -> None:
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    files.write_file(tmp_path / "x.csv", "a\n")
    assert {s: signal.getsignal(s) for s in before} == before


# ---------------------------------------------------------------- failed and killed saves


def test_save_to_read_only_folder_is_one_clear_line(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """A folder the lab may not write into: one line, whoever runs the suite.
    As a user, a folder chmod'ed read-only; as root (who writes into those),
    sysfs, which refuses a new file to anyone; and, for both, a read-only
    file system as the kernel reports it (EROFS from the temporary file)."""
    image = np.zeros((2, 2, 3), np.uint8)
    save_png(tmp_path / "ok.png", image, Scene())  # control: a writable folder is fine
    assert load_scene_from_png(tmp_path / "ok.png") == Scene()
    if os.geteuid() != 0:
        folder = tmp_path / "ro"
        folder.mkdir()
        folder.chmod(0o500)
    else:
        folder = Path("/sys")
    with pytest.raises(ImageWriteError, match=r"cannot write here \(") as caught:
        save_png(folder / "x.png", image, Scene())
    assert "\n" not in str(caught.value) and not (folder / "x.png").exists()
    import tempfile

    def read_only(*args: Any, **kwargs: Any) -> Any:
        raise OSError(30, "Read-only file system")

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    with pytest.raises(ImageWriteError, match=r"cannot write here \(Read-only file system\)"):
        save_png(tmp_path / "y.png", image, Scene())
    assert not (tmp_path / "y.png").exists()


def test_a_failed_write_keeps_the_old_file(tmp_path: Path) -> None:
    target = tmp_path / "shot.png"
    save_png(target, np.zeros((4, 4, 3), np.uint8), Scene(title="old"))
    before = target.read_bytes()

    def disk_full(f: Any) -> None:
        f.write(b"partial")
        raise OSError(28, "No space left on device")

    with pytest.raises(ImageWriteError, match="No space left on device"):
        write_stream(target, disk_full)
    assert target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["shot.png"], "no temporary file left"


# A saver that stops at a chosen moment of its second save, says so, and waits
# to be killed there. The moments are forced through the write path's own calls
# (the temporary's write, its fsync, the rename), so the test kills each one
# for certain instead of hoping that a timed kill lands in it.
SAVER = """
import os, sys, time, numpy as np
from pathlib import Path
from app import files
from app.scenefiles.images import save_png
from app.model.scene import Scene
target, moment = Path(sys.argv[1]), sys.argv[2]
armed = False

def pause(at):
    if armed and at == moment:
        print(f"paused {at}", flush=True)
        time.sleep(600)

real_fdopen, real_fsync, real_replace = os.fdopen, os.fsync, os.replace

class HalfWriter:
    # The temporary's writes: half of the bytes reach the disk, then the pause.
    def __init__(self, f): self.f = f
    def write(self, data):
        half = len(data) // 2
        self.f.write(data[:half]); self.f.flush()
        pause("mid-write")
        return self.f.write(data[half:]) + half
    def __getattr__(self, name): return getattr(self.f, name)
    def __enter__(self): return self
    def __exit__(self, *exc): return self.f.__exit__(*exc)

def fsync(fd):
    pause("before-fsync")
    real_fsync(fd)

def replace(src, dst):
    pause("before-rename")
    real_replace(src, dst)
    pause("after-rename")

files.os.fdopen = lambda fd, mode: HalfWriter(real_fdopen(fd, mode))
files.os.fsync, files.os.replace = fsync, replace
rng = np.random.default_rng(0)
save_png(target, rng.integers(0, 255, (256, 256, 3), dtype=np.uint8), Scene(title="save 1"))
armed = True
print("saved once", flush=True)
save_png(target, rng.integers(0, 255, (256, 256, 3), dtype=np.uint8), Scene(title="save 2"))
print("not paused", flush=True)
"""


@pytest.mark.parametrize(("moment", "survivor"), [
    ("mid-write", "save 1"), ("before-fsync", "save 1"), ("before-rename", "save 1"),
    ("after-rename", "save 2")])
def test_killing_a_save_at_any_moment_leaves_a_whole_file(
        tmp_path: Path, moment: str, survivor: str) -> None:
    target = tmp_path / "shot.png"
    proc = subprocess.Popen([sys.executable, "-c", SAVER, str(target), moment], cwd=ROOT,
                            stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "saved once"
        # readline blocks until the saver reaches the moment: no timing involved.
        assert proc.stdout.readline().strip() == f"paused {moment}"
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    with Image.open(target) as image:
        image.load()  # a truncated PNG raises here
        assert image.size == (256, 256)
    assert load_scene_from_png(target).title == survivor


def test_a_tool_that_fails_without_an_errno_is_still_one_clear_line(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from types import SimpleNamespace

    from app.files import FileWriteError, write_via_temp_path

    def ffmpeg_gone(tmp: Path) -> None:  # imageio-ffmpeg's broken pipe: no strerror
        tmp.write_bytes(b"half a video")
        raise OSError("[Errno 32] Broken pipe\n\nFFMPEG COMMAND:\nffmpeg -y ...")

    target = tmp_path / "clip.mp4"
    with pytest.raises(FileWriteError) as caught:
        write_via_temp_path(target, ffmpeg_gone)
    assert str(caught.value).endswith("clip.mp4: could not be written ([Errno 32] Broken pipe)")
    # Before: "could not be written (None)" on a full disk.
    monkeypatch.setattr(files.os, "statvfs", lambda _: SimpleNamespace(f_bavail=0))
    with pytest.raises(FileWriteError, match=r"could not be written \(No space left on device\)"):
        write_via_temp_path(target, ffmpeg_gone)
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_write_through_a_symbolic_link_keeps_the_link(tmp_path: Path) -> None:
    # Before: the rename replaced the user's link with a plain file.
    real = tmp_path / "renders" / "real.png"
    real.parent.mkdir()
    save_png(real, np.zeros((2, 2, 3), np.uint8), Scene())
    link = tmp_path / "latest.png"
    link.symlink_to(real)
    save_png(link, np.full((4, 4, 3), 200, np.uint8), Scene())
    assert link.is_symlink() and link.resolve() == real.resolve()
    assert Image.open(real).size == (4, 4)
    assert temporaries(tmp_path) == []
