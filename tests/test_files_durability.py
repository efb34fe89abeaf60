"""Durability tested the way it fails (issue 27): a write is durable when its
data is complete in the file when fsync is called, and the rename that puts
it in place comes after. A spy on os.fsync reads the file's size and inode
at that moment (os.fstat on the descriptor being synced), a spy on
os.replace the file being renamed, and both the target's content then; for
the one write path (write_file, write_stream, a Plan's batch) and for
write_via_temp_path (a tool that writes to a path itself). And the
unwritable-folder branch of check_folder, which os.access decides and which
running as root never reaches, is reached by making os.access say no.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, BinaryIO

import pytest

from app import files
from app.files import FileWriteError, Plan, write_file, write_stream, write_via_temp_path
from tests.files_support import digests, one_line_error, run_cli

Event = tuple[Any, ...]


def _spy(monkeypatch: pytest.MonkeyPatch, target: Path) -> list[Event]:
    """Records ("fsync", inode, size, target's bytes) and ("replace", inode,
    size, destination, target's bytes), each taken at the moment of the call."""
    events: list[Event] = []
    real_fsync, real_replace = os.fsync, os.replace

    def now() -> bytes | None:
        return target.read_bytes() if target.exists() else None

    def fsync(fd: int) -> None:
        st = os.fstat(fd)
        events.append(("fsync", st.st_ino, st.st_size, now()))
        real_fsync(fd)

    def replace(src: Any, dst: Any) -> None:
        st = os.stat(src)
        events.append(("replace", st.st_ino, st.st_size, Path(dst), now()))
        real_replace(src, dst)

    monkeypatch.setattr(files.os, "fsync", fsync)
    monkeypatch.setattr(files.os, "replace", replace)
    return events


def _synced_then_renamed(events: list[Event], target: Path, data: bytes,
                         old: bytes | None) -> None:
    assert [e[0] for e in events] == ["fsync", "replace"], events
    (_, synced, size, at_sync), (_, renamed, renamed_size, destination, at_rename) = events
    assert size == len(data), f"fsync saw {size} of {len(data)} bytes: data not yet written"
    assert synced == renamed, "the file synced is the file renamed"
    assert renamed_size == len(data) and destination == target
    assert at_sync == old and at_rename == old, "the target is untouched until the rename"
    assert target.read_bytes() == data


@pytest.mark.parametrize("size", [300, 100_000], ids=["buffered", "large"])
def test_write_file_syncs_all_its_data_then_renames(tmp_path: Path, size: int,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """300 bytes sit in the file object's buffer until flushed: an fsync
    before the flush syncs an empty file (fstat says 0 at that moment)."""
    target = tmp_path / "scene.toml"
    write_file(target, files.lab_header("old") + "old = 1\n")
    old = target.read_bytes()
    data = (files.lab_header("new") + "x" * size + "\n").encode()
    events = _spy(monkeypatch, target)
    write_file(target, data)
    _synced_then_renamed(events, target, data, old)


def test_a_stream_of_small_writes_is_synced_whole(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    """A writer that writes many small pieces (a PNG's chunks, a CSV's
    rows): the last of them are still buffered when it returns."""
    target = tmp_path / "rows.csv"
    rows = [f"{i},{i * i}\n".encode() for i in range(5000)]
    data = files.lab_header("rows").encode() + b"".join(rows)

    def write(f: BinaryIO) -> None:
        f.write(data[:len(data) - len(b"".join(rows))])
        for row in rows:
            f.write(row)

    events = _spy(monkeypatch, target)
    write_stream(target, write)
    _synced_then_renamed(events, target, data, None)


def test_a_batch_syncs_every_file_before_the_first_rename(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    data = {a: files.lab_header("a").encode() + b"a" * 500,
            b: files.lab_header("b").encode() + b"b" * 700}
    events = _spy(monkeypatch, a)
    with Plan() as plan:
        for target in data:
            plan.add(target)
        plan.check()
        for target, payload in data.items():
            plan.write_file(target, payload)
    assert [e[0] for e in events] == ["fsync", "fsync", "replace", "replace"], events
    synced = {e[1]: e[2] for e in events if e[0] == "fsync"}
    renamed = {e[1]: (e[2], e[3]) for e in events if e[0] == "replace"}
    assert synced.keys() == renamed.keys()
    assert sorted(synced.values()) == sorted(len(p) for p in data.values())
    assert {dst: size for size, dst in renamed.values()} == {t: len(p) for t, p in data.items()}
    assert all(t.read_bytes() == p for t, p in data.items())


def test_write_via_temp_path_syncs_what_the_tool_wrote_then_renames(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The tool (ffmpeg) writes to the temporary path itself, in pieces; the
    lab then syncs that file, whole, and renames it over the target."""
    target = tmp_path / "clip.mp4"
    target.write_bytes(b"the old clip")
    old = target.read_bytes()
    data = bytes(range(256)) * 400
    seen: list[Path] = []

    def tool(tmp: Path) -> None:
        seen.append(tmp)
        assert tmp.parent == tmp_path and tmp.suffix == ".mp4"
        with tmp.open("wb") as f:
            f.write(data[:1000])
            f.write(data[1000:])

    events = _spy(monkeypatch, target)
    write_via_temp_path(target, tool)
    _synced_then_renamed(events, target, data, old)
    assert not seen[0].exists() and sorted(p.name for p in tmp_path.iterdir()) == ["clip.mp4"]


# ---------------------------------------------------------------- a folder that says no


def _refuse(monkeypatch: pytest.MonkeyPatch, folder: Path) -> list[Path]:
    """os.access answers no for `folder` (what it answers a user for a
    folder without write permission), and the truth for anything else."""
    asked: list[Path] = []
    real = os.access

    def access(path: Any, mode: int, *args: Any, **kwargs: Any) -> bool:
        if Path(path) == folder:
            asked.append(Path(path))
            return False
        return real(path, mode, *args, **kwargs)

    monkeypatch.setattr(files.os, "access", access)
    return asked


def test_an_unwritable_folder_is_refused_before_anything_is_written(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    folder = tmp_path / "shared"
    folder.mkdir()
    (folder / "kept.txt").write_text("someone's file\n")
    before = digests(tmp_path)
    # Control: os.access truthful, the same check passes.
    files.check_folder(folder / "x.png")
    asked = _refuse(monkeypatch, folder)
    with pytest.raises(FileWriteError) as caught:
        files.check_folder(folder / "x.png")
    message = str(caught.value)
    assert asked == [folder]
    assert "\n" not in message
    assert message.endswith(f"x.png: cannot write here ({folder} is not writable)")
    # A folder still to be made under it: the nearest existing one is asked.
    with pytest.raises(FileWriteError, match=r"is not writable\)$"):
        files.check_folder(folder / "new" / "deeper" / "x.png")
    # A batch says it too, and that it wrote nothing.
    with pytest.raises(FileWriteError, match=r"is not writable\); nothing was written$"), \
            Plan() as plan:
        plan.add(folder / "a.png")
        plan.check()
    assert digests(tmp_path) == before, "nothing written"


def test_a_render_into_an_unwritable_folder_is_one_line_and_writes_nothing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "out"
    out.mkdir()
    code, _, err = run_cli("render", "course-init", "-o", str(out), "--size", "16x16")
    assert code == 0, err  # control: the same command writes while os.access agrees
    before = digests(tmp_path)
    _refuse(monkeypatch, out)
    code, _, err = run_cli("render", "course-init", "phong-full", "-o", str(out),
                           "--size", "16x16")
    assert code == 2
    line = one_line_error(err)
    assert line.endswith(f"cannot write here ({out} is not writable)"), line
    assert digests(tmp_path) == before, "nothing written, nothing changed"


def test_a_file_where_a_folder_should_be_is_named(tmp_path: Path) -> None:
    notes = tmp_path / "notes"
    notes.write_text("not a folder\n")
    with pytest.raises(FileWriteError) as caught:
        files.check_folder(notes / "x.png")
    assert str(caught.value).endswith(f"cannot write here ({notes} is a file, not a folder)")
    # Further down, the kernel says it first (stat: ENOTDIR).
    with pytest.raises(FileWriteError, match=r"x\.png: cannot write here \(Not a directory\)$"):
        files.check_folder(notes / "deeper" / "x.png")
    assert notes.read_text() == "not a folder\n"
