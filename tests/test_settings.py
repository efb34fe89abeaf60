"""The GUI's per-user settings (app/state/settings.py): round trip, where the
file lives, and a bad file set aside instead of stopping the lab."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from app.state import settings
from app.state.settings import Settings


def test_settings_round_trip(tmp_path: Path) -> None:
    where = tmp_path / "conf" / "settings.toml"
    saved = Settings(ui_scale=2.0, window_size=(1920, 1080), window_pos=(40, -20)) \
        .with_file(tmp_path / "a.toml").with_file(tmp_path / "b.toml") \
        .with_file(tmp_path / "a.toml")
    settings.save(saved, where)
    loaded, problem = settings.load(where)
    assert problem is None
    assert loaded == saved
    # The most recent first, each once, and its folder is the last folder.
    assert loaded.recent_files == (str((tmp_path / "a.toml").resolve()),
                                   str((tmp_path / "b.toml").resolve()))
    assert loaded.last_folder == str(tmp_path.resolve())


def test_no_file_gives_the_defaults(tmp_path: Path) -> None:
    assert settings.load(tmp_path / "none.toml") == (Settings(), None)


def test_the_file_lives_in_the_users_config_folder(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(settings.ENV_FILE, raising=False)
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    assert settings.path() == tmp_path / "lightlab" / "settings.toml"
    monkeypatch.setenv(settings.ENV_FILE, str(tmp_path / "t.toml"))
    assert settings.path() == tmp_path / "t.toml"


@pytest.mark.parametrize("text", ["ui_scale = [", "ui_scale = 7.0",
                                  "window_size = [10, 10]", "recent_files = 3",
                                  "\xff\xfe"])
def test_a_bad_file_is_set_aside_not_fatal(tmp_path: Path, text: str) -> None:
    where = tmp_path / "settings.toml"
    where.write_bytes(text.encode("latin-1"))
    loaded, problem = settings.load(where)
    assert loaded == Settings()
    assert problem is not None and "\n" not in problem and str(where) in problem
    assert not where.exists()
    kept = list(tmp_path.glob("settings.toml.bad-*"))
    assert len(kept) == 1 and kept[0].read_bytes() == text.encode("latin-1")
    assert kept[0].name in problem


def test_an_oversized_file_is_set_aside(tmp_path: Path) -> None:
    where = tmp_path / "settings.toml"
    where.write_bytes(b"#" * (settings.MAX_BYTES + 1))
    loaded, problem = settings.load(where)
    assert loaded == Settings() and problem is not None and "larger than" in problem
    assert len(list(tmp_path.glob("settings.toml.bad-*"))) == 1


def test_the_lab_saves_its_scale_window_and_file_at_exit(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from app.gui.app import Lab
    from app.state.state import AppState, load_preset

    where = tmp_path / "settings.toml"
    monkeypatch.setenv(settings.ENV_FILE, str(where))
    document = tmp_path / "lecture.toml"
    lab = Lab(AppState.from_scene(load_preset("phong-full"), path=document))
    lab.settings = Settings()
    lab.state.ui_scale = 1.5

    class Window:
        def geometry(self) -> tuple[tuple[int, int], tuple[int, int]]:
            return (1920, 1080), (10, 20)

    lab.window = Window()
    lab.before_exit()
    saved, problem = settings.load()
    assert problem is None
    assert (saved.ui_scale, saved.window_size, saved.window_pos) == (1.5, (1920, 1080), (10, 20))
    assert saved.recent_files == (str(document.resolve()),)
    # A lab without settings (the tests' labs) writes none.
    where.unlink()
    Lab(AppState.from_scene(load_preset("phong-full"))).before_exit()
    assert not where.exists()


def test_a_hand_written_file_is_set_aside_and_the_settings_saved(tmp_path: Path) -> None:
    """A settings file without the lab's first line was refused by write_file
    at every exit: the settings were never saved again. Now it is kept beside
    itself and the new settings written."""
    where = tmp_path / "settings.toml"
    where.write_text("ui_scale = 2.0\n")
    loaded, problem = settings.load(where)
    assert problem is None and loaded.ui_scale == 2.0
    said = settings.save(replace(loaded, ui_scale=1.5), where)
    assert said is not None and "\n" not in said
    kept = list(tmp_path.glob("settings.toml.old-*"))
    assert len(kept) == 1 and kept[0].read_text() == "ui_scale = 2.0\n" and kept[0].name in said
    assert settings.load(where) == (replace(loaded, ui_scale=1.5), None)
    assert settings.save(replace(loaded, ui_scale=1.0), where) is None, "now the lab's file"
