"""Mechanism 5, one line is one line: a user's file name, key or value is
quoted with control characters escaped, so it can neither split the message
nor drive the terminal."""

from __future__ import annotations

from pathlib import Path

import pytest

from app import files
from app.files import printable
from app.scenefiles import presets
from app.scenefiles.presets import PresetError
from tests.conftest import PRESETS
from tests.files_support import one_line_error, run_cli

FORGED = "x\nlightlab: rendered 10 images\r\x1b[2K\x1b[32mOK\x07\x9b\u2028"


def test_printable_escapes_every_control_character() -> None:
    out = printable(FORGED + "\udcff")
    assert not files.has_control(out) and "\\n" in out and "\\x1b" in out and "\\udcff" in out
    assert printable("plain é ✓ name.toml") == "plain é ✓ name.toml"
    # Every bidirectional control, the right-to-left override U+202E first
    # among them (it shows "gpj.exe" as "exe.jpg"), by its code.
    for code in (0x200E, 0x200F, *range(0x202A, 0x202F), *range(0x2066, 0x206A)):
        assert printable(chr(code)) == f"\\u{code:04x}", hex(code)


def test_a_file_name_cannot_forge_a_line(tmp_path: Path) -> None:
    path = tmp_path / f"{FORGED}.toml"
    path.write_text("broken = [")
    code, _, err = run_cli("show", str(path))
    assert code == 2
    line = one_line_error(err)
    assert "\\x1b[32m" in line and "is not valid TOML" in line


@pytest.mark.parametrize("assignment", [f"{FORGED}=1", f"title={FORGED}",
                                        f"material.shininess='{FORGED}'"])
def test_keys_and_values_cannot_forge_a_line(assignment: str) -> None:
    code, _, err = run_cli("show", "phong-full", "--set", assignment)
    if code == 0:  # a title may hold any text: shown as TOML, escaped by TOML
        return
    assert code == 2
    one_line_error(err)


def test_a_preset_error_is_escaped_wherever_it_is_shown(tmp_path: Path) -> None:
    raw = (PRESETS / "phong-full.toml").read_text() + f'\n[camera]\nprojection = "{FORGED!r}"\n'
    with pytest.raises(PresetError) as caught:
        presets.loads(raw.replace("\\", "\\\\"), FORGED)
    assert not files.has_control(str(caught.value))


def test_the_names_a_command_prints_on_success_are_one_line_each(tmp_path: Path) -> None:
    # Before: `render -o $'a\nb.png'` printed two lines, and an ESC in a name
    # reached the terminal as an escape sequence.
    for name in ("a\nb.png", "c\x1b[31m.png"):
        code, out, err = run_cli("render", "phong-full", "-o", str(tmp_path / name),
                                 "--size", "8x8")
        assert code == 0, err
        assert out.count("\n") == 1 and not files.has_control(out[:-1]), repr(out)
        assert (tmp_path / name).is_file()
    template = tmp_path / "new\rline.glsl"
    code, out, err = run_cli("exercise", "new", "diffuse", "-o", str(template))
    assert code == 0 and out == printable(template) + "\n", repr(out)
    code, out, err = run_cli("grade", str(template))
    first = out.splitlines()[0]
    assert first.startswith(printable(template) + ": diffuse: FAIL"), repr(out)
