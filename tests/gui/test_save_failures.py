"""Saving and opening from the GUI when things go wrong, without a window:
a full disk or a folder without write permission (simulated: the suite runs
as root, who writes anywhere) is one clear status line, the old file stays
whole and the edits stay in memory; any bytes opened keep the scene."""

from __future__ import annotations

import errno
import os
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app import files
from app.gui.dialogs import Dialogs
from app.scenefiles import images, presets
from app.state import documents
from app.state.state import AppState, load_preset


def _edited_state(saved_to: Path) -> AppState:
    state = AppState.from_scene(load_preset("phong-full"), preset_name="phong-full")
    assert documents.save_to(state, saved_to)
    obj = state.scene.objects[0]
    state.edit(replace(state.scene, objects=(
        replace(obj, material=replace(obj.material, shininess=321.0)), *state.scene.objects[1:])))
    assert state.dirty
    return state


def _disk_full(*_: Any) -> None:
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def _no_permission(*_: Any, **__: Any) -> Any:
    raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))


@pytest.mark.parametrize("failure", ["disk full", "read-only folder"])
def test_a_failed_save_keeps_the_file_and_the_edits(tmp_path: Path, failure: str,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "lesson.toml"
    state = _edited_state(target)
    old_bytes = target.read_bytes()
    edited, undo_depth = state.scene, len(state.history.undo_stack)
    if failure == "disk full":
        # The data is written, then the flush to disk finds no space.
        monkeypatch.setattr(files.os, "fsync", _disk_full)
        expected = "No space left on device"
    else:
        monkeypatch.setattr(tempfile, "mkstemp", _no_permission)
        expected = "Permission denied"
    # Ctrl+S on a .toml the user saved: in place, through documents.save_to.
    Dialogs(native=False).save(state)
    assert state.status.startswith("Not saved:") and expected in state.status
    assert str(target) in state.status and "edits are kept" in state.status
    assert "\n" not in state.status
    assert state.scene == edited and state.dirty, "the edits stay in memory"
    assert len(state.history.undo_stack) == undo_depth and state.path == target
    assert target.read_bytes() == old_bytes, "the old file is whole"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lesson.toml"], "no temporary left"
    # Once the disk has room again, the same save succeeds.
    monkeypatch.undo()
    Dialogs(native=False).save(state)
    assert not state.dirty and presets.load(target) == edited


def test_saves_go_through_the_one_write_path(tmp_path: Path,
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[Path] = []
    real = files.write_file

    def spy(path: Path, data: bytes, **options: bool) -> None:
        calls.append(path)
        real(path, data, **options)

    monkeypatch.setattr(documents, "write_file", spy)
    state = AppState.from_scene(load_preset("phong-full"), preset_name="phong-full")
    assert documents.save_to(state, tmp_path / "a")  # the suffix is added
    assert calls == [tmp_path / "a.toml"]


def test_a_folder_that_cannot_be_made_is_one_line(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("")
    state = AppState.from_scene(load_preset("phong-full"), preset_name="phong-full")
    before = state.scene
    assert not documents.save_to(state, tmp_path / "file" / "sub" / "x.toml")
    assert state.status.startswith("Not saved:") and "cannot write here" in state.status
    assert state.scene == before


@settings(max_examples=150, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(raw=st.binary(max_size=400), suffix=st.sampled_from([".toml", ".png", ".TOML", ""]))
def test_opening_any_bytes_keeps_the_scene_or_opens_one(raw: bytes, suffix: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / f"dropped{suffix}"
        path.write_bytes(raw)
        state = AppState.from_scene(load_preset("phong-full"), preset_name="phong-full")
        before = state.scene
        if documents.open_path(state, path):
            assert state.path in (path, None)
        else:
            assert state.scene == before and state.status.startswith("Not opened:")
            assert "\n" not in state.status


def test_opening_a_png_that_is_not_the_labs_keeps_the_scene(tmp_path: Path) -> None:
    from PIL import Image, PngImagePlugin

    info = PngImagePlugin.PngInfo()
    info.add_itxt(images.SCENE_CHUNK, "objects = 'not a list'")  # the chunk, but not a scene
    bad = tmp_path / "forged.png"
    Image.new("RGB", (2, 2)).save(bad, pnginfo=info)
    state = AppState.from_scene(load_preset("phong-full"), preset_name="phong-full")
    before = state.scene
    assert not documents.open_path(state, bad)
    assert state.scene == before and "forged.png" in state.status


def test_a_broken_preset_in_the_picker_keeps_the_scene(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """A preset file edited badly (or deleted) after the picker listed it."""
    state = AppState.from_scene(load_preset("phong-full"), preset_name="phong-full")
    before = state.scene
    (tmp_path / "edited.toml").write_text("[[lights]]\ntype = 'laser'\n")
    monkeypatch.setattr(presets, "preset_dir", lambda: tmp_path)
    for name, says in (("edited", "lights[0].type"), ("deleted", "no such file")):
        assert not documents.open_preset(state, name)
        assert says in state.status
        assert state.scene == before and state.preset_name == "phong-full"
        assert state.status.startswith("Not opened:") and f"{name}.toml" in state.status
