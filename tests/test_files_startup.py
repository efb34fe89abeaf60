"""Mechanism 7, the lab always starts: a bad file read at start is set aside
with a renamed suffix and a status line (app.files.set_aside, also used for
the settings file), and the lab opens anyway."""

from __future__ import annotations

from pathlib import Path

import pytest

from app import files
from app.files import FileReadError
from app.model.scene import Scene
from app.scenefiles import presets
from app.state import recovery
from app.state.state import AppState, load_preset

DEAD_PID = 4_000_000  # above pid_max: never a live process


def test_set_aside_renames_and_never_overwrites(tmp_path: Path) -> None:
    path = tmp_path / "settings.toml"
    path.write_text("one")
    first = files.set_aside(path)
    path.write_text("two")
    second = files.set_aside(path)
    assert first != second and not path.exists()
    assert first.name.startswith("settings.toml.bad-")
    assert {first.read_text(), second.read_text()} == {"one", "two"}


def test_read_limited_is_the_one_guarded_read(tmp_path: Path) -> None:
    path = tmp_path / "settings.toml"
    path.write_bytes(b"x" * 100)
    assert files.read_limited(path, 100) == b"x" * 100
    with pytest.raises(FileReadError, match="is 101 bytes; at most 100 bytes") as caught:
        path.write_bytes(b"x" * 101)
        files.read_limited(path, 100)
    assert caught.value.reason == "is 101 bytes; at most 100 bytes"


@pytest.mark.parametrize("content", [
    b"[[objects]]\n[objects.material]\nshininess = 1" + b"0" * 400 + b"\n",  # issue 11's example
    b"\xff\xfe not text", b"broken = [", b"x = " + b"9" * 6000,
])
def test_a_bad_autosave_is_set_aside_and_the_lab_opens(tmp_path: Path, content: bytes) -> None:
    bad = tmp_path / f"session-{DEAD_PID}.toml"
    bad.write_bytes(content)
    good = tmp_path / f"session-{DEAD_PID + 1}.toml"
    good.write_text(presets.dumps(Scene(title="kept work")))
    found = recovery.leftovers(tmp_path, own_pid=1)
    prompt = recovery.RecoveryOffer(recovery.Recovery(tmp_path, pid=2), found)
    state = AppState.from_scene(load_preset("phong-full"), preset_name="phong-full")
    assert [item.path for item in prompt.queue] == [good], "only the good one is offered"
    aside = sorted(tmp_path.glob(f"session-{DEAD_PID}.toml.bad-*"))
    assert len(aside) == 1 and aside[0].read_bytes() == content and not bad.exists()
    # The status line says so on the first frame (the modal itself needs a window).
    prompt.queue.clear()
    prompt.take_notice(state)
    assert state.status.startswith(f"Recovery file set aside as {aside[0].name} ")
    assert "could not be read" in state.status and not files.has_control(state.status)
