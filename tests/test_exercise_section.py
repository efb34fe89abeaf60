"""The Exercise section's New from template button, without a window: every
click says what it did (it used to do nothing, silently, until an exercise
was chosen, and an empty File wrote nothing and opened the working folder)."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.gui.panel_exercise import ExercisePanel


def test_new_from_template_says_why_it_wrote_nothing(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    panel = ExercisePanel()
    panel.new_from_template()
    assert panel.message.startswith("Choose an exercise first")
    panel.choose("diffuse")
    assert panel.path_text == str(tmp_path / "diffuse.glsl")
    panel.path_text = "  "
    panel.new_from_template()
    assert panel.message.startswith("Type the file")
    panel.path_text = str(tmp_path)
    panel.new_from_template()
    assert "is a folder" in panel.message and str(tmp_path / "diffuse.glsl") in panel.message
    assert list(tmp_path.iterdir()) == []
    panel.path_text = str(tmp_path / "diffuse.glsl")
    panel.new_from_template()
    assert panel.message == f"Template written to {tmp_path / 'diffuse.glsl'}"
    assert (tmp_path / "diffuse.glsl").read_text().startswith("// lightlab exercise: diffuse")
