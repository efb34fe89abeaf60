"""Mechanism 2, batches: every target checked before the first write; a batch
that fails midway says what it wrote and replaced nothing that existed."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from app import files
from app.files import BatchError, FileWriteError, Plan
from app.scenefiles.images import load_scene_from_png
from tests.conftest import PRESETS, ROOT
from tests.files_support import digests, one_line_error, run_cli, temporaries

SMALL = ("--size", "16x16")


def test_a_foreign_third_target_stops_the_batch_before_the_first_write(tmp_path: Path) -> None:
    out = tmp_path / "o"
    out.mkdir()
    Image.new("RGB", (4, 4)).save(out / "warn-spotlight.png")  # someone's own picture
    before = digests(tmp_path)
    code, _, err = run_cli("render", "course-init", "phong-full", "warn-spotlight",
                           "-o", str(out), *SMALL)
    assert code == 2
    line = one_line_error(err)
    assert "warn-spotlight.png" in line and "not written by the lab" in line
    assert digests(tmp_path) == before, "nothing written, nothing changed"
    # With --force all three are written.
    code, _, err = run_cli("render", "course-init", "phong-full", "warn-spotlight",
                           "-o", str(out), *SMALL, "--force")
    assert code == 0, err
    assert load_scene_from_png(out / "warn-spotlight.png").title


def test_two_presets_with_one_name_are_an_error_naming_both(tmp_path: Path) -> None:
    for folder, preset in (("A", "phong-full"), ("B", "course-init")):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "lesson.toml").write_bytes((PRESETS / f"{preset}.toml").read_bytes())
    before = digests(tmp_path)
    a, b = str(tmp_path / "A" / "lesson.toml"), str(tmp_path / "B" / "lesson.toml")
    code, _, err = run_cli("render", a, b, "-o", str(tmp_path / "out"), *SMALL)
    assert code == 2
    line = one_line_error(err)
    assert a in line and b in line and "lesson.png" in line
    assert digests(tmp_path) == before and not (tmp_path / "out").exists()


def test_the_same_preset_twice_is_rendered_once(tmp_path: Path) -> None:
    code, _, err = run_cli("render", "phong-full", "phong-full", "-o",
                             str(tmp_path / "o"), *SMALL)
    assert code == 0, err
    assert [p.name for p in (tmp_path / "o").iterdir()] == ["phong-full.png"]


def test_an_unwritable_folder_is_found_before_rendering(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("in the way")
    before = digests(tmp_path)
    code, _, err = run_cli("render", "phong-full", "course-init", "-o",
                           str(tmp_path / "file" / "shots"), *SMALL)
    assert code == 2 and "cannot write here" in one_line_error(err)
    assert digests(tmp_path) == before


def _batch_stopped_at_its_third_save(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                     error: BaseException) -> tuple[int, str, dict[str, str]]:
    """A three-preset render into o/, where an earlier run left course-init.png
    (the lab's, so the batch may replace it, but a failed batch must not), with
    the third file's save raising `error`: (exit status, stderr, digests before)."""
    out = tmp_path / "o"
    code, _, err = run_cli("render", "course-init", "-o", str(out / "course-init.png"),
                           "--size", "8x8")
    assert code == 0, err
    before = digests(tmp_path)
    calls = {"n": 0}
    real = files.os.fsync

    def fail_on_third(fd: int) -> None:
        calls["n"] += 1
        if calls["n"] == 3:
            raise error
        real(fd)

    monkeypatch.setattr(files.os, "fsync", fail_on_third)
    code, _, err = run_cli("render", "course-init", "phong-full", "warn-spotlight",
                           "-o", str(out), *SMALL)
    return code, err, before


def _nothing_replaced(tmp_path: Path, before: dict[str, str]) -> None:
    after = digests(tmp_path)
    assert after["o/course-init.png"] == before["o/course-init.png"], "the old file is kept"
    assert set(after) == {"o/course-init.png", "o/phong-full.png"}
    assert temporaries(tmp_path) == []


def test_a_failure_midway_lists_what_was_written_and_replaces_nothing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    code, err, before = _batch_stopped_at_its_third_save(
        tmp_path, monkeypatch, OSError(28, "No space left on device"))
    assert code == 2
    line = one_line_error(err)
    assert "No space left on device" in line
    assert "written before it stopped" in line and "phong-full.png" in line
    _nothing_replaced(tmp_path, before)


def test_plan_unit(tmp_path: Path) -> None:
    plan = Plan()
    plan.add(tmp_path / "a.png", "one")
    plan.add(tmp_path / "a.png", "one")  # the same source again: fine
    with pytest.raises(FileWriteError, match="both one and two"):
        plan.add(tmp_path / "." / "a.png", "two")
    plan.check()
    with plan:
        plan.write_file(tmp_path / "a.png", files.png_bytes(np.zeros((1, 1, 3), np.uint8),
                                                            {files.PNG_MARK: "t"}))
        assert not (tmp_path / "a.png").exists(), "staged until the batch ends"
    assert plan.written == [tmp_path / "a.png"] and files.written_by_lab(tmp_path / "a.png")
    files.write_file(tmp_path / "old.csv", "x\nold\n")
    failing = Plan()
    with pytest.raises(BatchError, match=r"boom; written before it stopped: \S*new.csv;"), \
            failing:
        failing.write_file(tmp_path / "old.csv", "x\nnew\n")
        failing.write_file(tmp_path / "new.csv", "x\n")
        raise RuntimeError("boom")
    assert (tmp_path / "new.csv").exists(), "a finished new file is kept"
    assert (tmp_path / "old.csv").read_text() == "x\nold\n", "a replacement is not"
    assert temporaries(tmp_path) == []
    with pytest.raises(BatchError, match="nothing was written"), Plan():
        raise RuntimeError("before any write")


def test_report_checks_its_targets_before_the_sweep(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    from app.render import context

    def no_sweep(*_: Any) -> None:
        raise AssertionError("the sweep started before its targets were checked")

    monkeypatch.setattr(context, "headless_context", no_sweep)
    (tmp_path / "sweep.md").write_text("# my notes\n")
    before = digests(tmp_path)
    code, _, err = run_cli("report", "--quick", "-o", str(tmp_path))
    assert code == 2 and "sweep.md" in one_line_error(err) and "--force" in err
    assert digests(tmp_path) == before
    assert os.listdir(tmp_path) == ["sweep.md"]


def test_an_earlier_reports_files_are_the_labs(tmp_path: Path) -> None:
    """The committed docs/report (a full run) may be replaced by the next run."""
    import shutil

    from app.measure import report as rp

    for name in (rp.CSV_NAME, rp.MARKDOWN_NAME, rp.PLOT_NAME):
        shutil.copy(ROOT / "docs" / "report" / name, tmp_path / name)
    rp.report_plan(rp.FULL, tmp_path).check()
    rp.report_plan(rp.QUICK, tmp_path).check()
    (tmp_path / rp.CSV_NAME).write_text("my,own,columns\n")
    with pytest.raises(FileWriteError, match=r"sweep\.csv"):
        rp.report_plan(rp.QUICK, tmp_path).check()


def test_a_rename_that_fails_at_the_end_leaves_no_temporary(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = files.os.replace
    calls = {"n": 0}

    def second_fails(src: str, dst: Path) -> None:
        calls["n"] += 1
        if calls["n"] == 2:
            raise OSError(5, "Input/output error")
        real(src, dst)

    monkeypatch.setattr(files.os, "replace", second_fails)
    says = r"two\.csv: could not be written \(Input/output error\); written before it stopped: "
    with pytest.raises(BatchError, match=says + r"\S*one\.csv;"), Plan() as plan:
        for name in ("one", "two", "three"):
            plan.write_file(tmp_path / f"{name}.csv", "x\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["one.csv"]


def test_ctrl_c_midway_says_what_was_written_and_replaces_nothing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # The third file's save interrupted, as SIGINT would.
    code, err, before = _batch_stopped_at_its_third_save(tmp_path, monkeypatch,
                                                         KeyboardInterrupt())
    # Before: exit 130 and not a word about which files were on disk.
    assert code == 130
    lines = [line for line in err.splitlines() if " [" not in line]
    assert len(lines) == 1 and lines[0].startswith("lightlab: interrupted; written before it "
                                                   "stopped: "), err
    assert "phong-full.png" in lines[0] and lines[0].endswith("nothing else changed")
    _nothing_replaced(tmp_path, before)


def test_a_target_that_is_also_another_targets_folder_is_found_before_the_work(
        tmp_path: Path) -> None:
    # Before: `sweep -o s.png --tiles s.png` rendered every tile, made a folder
    # s.png for them, then failed to write the sheet over it ("Is a directory").
    code, _, err = run_cli("sweep", "course-init", "--vary", "material.shininess=1:9:2",
                           "-o", str(tmp_path / "s.png"), "--tiles", str(tmp_path / "s.png"),
                           "--size", "8x8")
    assert code == 2
    line = one_line_error(err)
    assert "s.png: would be both a file and the folder of" in line, line
    assert "sweep [" not in err and list(tmp_path.iterdir()) == []
