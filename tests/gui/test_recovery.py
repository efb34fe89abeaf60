"""Crash recovery in the real lab (tests/gui/recovery_driver.py): a kill -9
after an edit leaves a recovery file that loads; the next start offers it,
Restore brings the scene back, Discard sets the file aside; a clean exit
removes the session's own file. The same run checks F5 (reload shaders)."""

from __future__ import annotations

import os
import re
import select
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from app.model.scene import Scene
from app.scenefiles import presets
from app.state import recovery
from tests.gui.conftest import StateFactory
from tests.gui.runner import run_driver

ROOT = Path(__file__).resolve().parents[2]
DRIVER = Path(__file__).with_name("recovery_driver.py")
TIMEOUT_S = 90
# Beyond the largest pid Linux can hand out (2^22): never a live process.
DEAD_PID = 4_194_400


def _env(display: str, state_dir: Path) -> dict[str, str]:
    return {**os.environ, "DISPLAY": display, "PYTHONPATH": str(ROOT),
            recovery.ENV_DIR: str(state_dir)}


@pytest.fixture(scope="module")
def crashed(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("crash")
    state_dir = out / "state"
    # stderr to a file: a pipe nobody reads could fill and stall the lab.
    err = (out / "stderr.txt").open("w")
    proc = subprocess.Popen([sys.executable, str(DRIVER), "crash", str(out), str(state_dir)],
                            env=_env(display, state_dir), cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=err, bufsize=0)
    assert proc.stdout is not None
    deadline = time.monotonic() + TIMEOUT_S
    found: re.Match[str] | None = None
    seen = b""
    # The test engine's own log shares stdout (with colour codes): look for
    # the driver's line anywhere in it, and never block past the deadline.
    while found is None and time.monotonic() < deadline and proc.poll() is None:
        ready, _, _ = select.select([proc.stdout], [], [], 1.0)
        if ready:
            seen += os.read(proc.stdout.fileno(), 65536)
            found = re.search(r"autosaved (\S+)\n", seen.decode("utf-8", "replace"))
    alive = proc.poll() is None
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    err.close()
    assert found is not None and alive, (
        f"the lab did not autosave:\n{(out / 'stderr.txt').read_text()[-3000:]}")
    return {"out": out, "state_dir": state_dir, "pid": proc.pid, "file": Path(found.group(1)),
            "expected": presets.load(out / "expected.toml")}


def test_a_kill_after_an_edit_leaves_a_recovery_file_that_loads(
        crashed: dict[str, Any]) -> None:
    path: Path = crashed["file"]
    assert path.parent == crashed["state_dir"]
    assert path.name == f"session-{crashed['pid']}.toml"
    assert presets.load(path) == crashed["expected"]
    assert crashed["expected"].title == "work before the crash"
    assert [p.name for p in path.parent.iterdir()] == [path.name], "no temporary file left"


@pytest.fixture(scope="module")
def restored(crashed: dict[str, Any], display: str) -> dict[str, Any]:
    state_dir: Path = crashed["state_dir"]
    # An older leftover too, of another crashed session: answered Discard.
    older = state_dir / f"session-{DEAD_PID}.toml"
    older.write_text(presets.dumps(Scene(title="an older crash")))
    then = time.time() - 3600
    os.utime(older, (then, then))
    out = crashed["out"] / "restore"
    out.mkdir()
    results = run_driver(display, DRIVER, "restore", out, state_dir,
                         results=out / "results.json", timeout_s=TIMEOUT_S,
                         env={recovery.ENV_DIR: str(state_dir)})
    assert "exception" not in results, results["exception"]
    assert not results["engine_error"] and results["engine"] is None, results["_log"]
    results["older"] = older
    return results


def test_restore_brings_the_crashed_scene_back(crashed: dict[str, Any],
                                               restored: dict[str, Any]) -> None:
    assert restored["offered"][0] == str(crashed["file"]), "the newest leftover first"
    assert restored["asked"] and restored["asked_again"] and restored["prompt_done"]
    assert presets.loads(restored["scene"], "restored") == crashed["expected"]
    assert restored["dirty"], "restored work is unsaved work"
    assert restored["undo_returns_to_preset"]
    assert not crashed["file"].exists(), "the restored file was taken over"
    assert restored["own_file_after_restore"], "written at once under the new session"


def test_discard_keeps_the_file_aside(restored: dict[str, Any]) -> None:
    older: Path = restored["older"]
    assert not older.exists()
    aside = list(older.parent.glob(f"discarded-*-{DEAD_PID}.toml"))
    assert len(aside) == 1 and presets.load(aside[0]).title == "an older crash"


def test_a_clean_exit_removes_the_recovery_file(restored: dict[str, Any]) -> None:
    assert not restored["own_file_after_exit"]
    state_dir = restored["older"].parent
    assert not list(state_dir.glob("session-*.toml"))


def test_f5_with_a_broken_shader_shows_the_log_and_keeps_the_picture(
        restored: dict[str, Any]) -> None:
    assert restored["log_shown"]
    assert f"mesh.frag:{restored['broken_line']}:" in restored["log_text"]
    assert restored["broken_status"].startswith("Shaders not reloaded")
    assert f"mesh.frag:{restored['broken_line']}:" in restored["broken_status"]
    assert restored["kept_picture"]


def test_f5_with_a_fixed_shader_draws_with_it(restored: dict[str, Any]) -> None:
    assert restored["fixed_status"].startswith("Shaders reloaded")
    assert restored["log_closed"]
    assert restored["halved"] <= 1.0


# ---------------------------------------------------------------- without a window


class _Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def test_the_state_folder(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv(recovery.ENV_DIR, raising=False)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "xdg"))
    assert recovery.state_dir() == tmp_path / "xdg" / "lightlab"
    monkeypatch.delenv("XDG_STATE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert recovery.state_dir() == tmp_path / "home" / ".local" / "state" / "lightlab"
    monkeypatch.setenv(recovery.ENV_DIR, str(tmp_path / "tests"))
    assert recovery.state_dir() == tmp_path / "tests"


def test_autosave_only_when_dirty_changed_and_due(new_state: StateFactory, tmp_path: Path) -> None:
    from dataclasses import replace

    clock = _Clock()
    rec = recovery.Recovery(tmp_path, interval_s=5.0, pid=123, clock=clock)
    state = new_state()
    clock.now = 10.0
    assert not rec.tick(state) and not rec.path.exists(), "clean: nothing to save"
    state.edit(replace(state.scene, background=(0.3, 0.2, 0.1)))
    clock.now = 12.0
    assert not rec.tick(state), "not due yet (5 s after the last look)"
    clock.now = 15.5
    assert rec.tick(state) and presets.load(rec.path) == state.scene
    clock.now = 30.0
    assert not rec.tick(state), "unchanged since the last autosave: not written again"
    assert rec.writes == 1
    state.undo()  # back to the preset: nothing to recover any more
    clock.now = 40.0
    rec.tick(state)
    assert not rec.path.exists()
    state.redo()
    clock.now = 50.0
    assert rec.tick(state) and rec.path.exists()
    rec.finish()
    assert not rec.path.exists()


def test_a_failed_autosave_is_said_once_and_keeps_going(new_state: StateFactory, tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    from dataclasses import replace

    from app import files

    def full(*_: Any) -> None:
        raise OSError(28, "No space left on device")

    clock = _Clock()
    rec = recovery.Recovery(tmp_path, interval_s=1.0, pid=5, clock=clock)
    state = new_state()
    state.edit(replace(state.scene, background=(0.3, 0.2, 0.1)))
    monkeypatch.setattr(files.os, "fsync", full)
    clock.now = 2.0
    assert not rec.tick(state)
    assert state.status.startswith("Autosave failed") and "No space" in state.status
    state.status = "something else"
    clock.now = 4.0
    rec.tick(state)
    assert state.status == "something else", "said once"
    monkeypatch.undo()
    clock.now = 6.0
    assert rec.tick(state) and rec.error is None


def test_leftovers_are_dead_sessions_only(tmp_path: Path) -> None:
    text = presets.dumps(Scene(title="x"))
    (tmp_path / f"session-{os.getpid()}.toml").write_text(text)  # alive: this process
    (tmp_path / "session-1.toml").write_text(text)  # init: alive
    (tmp_path / f"session-{DEAD_PID}.toml").write_text(text)
    (tmp_path / f"session-{DEAD_PID + 1}.toml").write_text("broken = [")
    (tmp_path / "notes.toml").write_text(text)
    found = recovery.leftovers(tmp_path, own_pid=os.getpid())
    assert sorted(f.pid for f in found) == [DEAD_PID, DEAD_PID + 1]
    broken = next(f for f in found if f.pid == DEAD_PID + 1)
    assert broken.scene is None and broken.error and "is not valid TOML" in broken.error
    assert recovery.leftovers(tmp_path / "missing") == []


def test_discard_renames_and_never_deletes(tmp_path: Path) -> None:
    path = tmp_path / f"session-{DEAD_PID}.toml"
    path.write_text("title = 'mine'\n")
    first = recovery.set_aside(path)
    path.write_text("title = 'again'\n")
    second = recovery.set_aside(path)
    assert first != second and not path.exists()
    assert {first.read_text(), second.read_text()} == {"title = 'mine'\n", "title = 'again'\n"}
