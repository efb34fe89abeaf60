"""Mechanism 4, every number and string the loader meets has an answer:
integers of any length, floats beyond the float range, ASCII-digit indices,
text that is not UTF-8, a byte-order mark, a degenerate camera; and `show`
prints only TOML that loads back."""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.presets import PresetError
from tests.conftest import PRESETS, ROOT
from tests.files_support import one_line_error, run_cli

BASE = presets.load(PRESETS / "phong-full.toml")


@pytest.mark.parametrize("value", ["1" + "0" * 400, "-" + "9" * 5000, "1e400", "-1e400",
                                   "inf", "nan", "[1" + "0" * 400 + ", 0, 0]"])
def test_numbers_of_any_size_are_one_line(value: str) -> None:
    code, _, err = run_cli("show", "phong-full", "--set", f"material.shininess={value}")
    assert code == 2
    assert "shininess" in one_line_error(err) and len(err) < 300


def test_a_huge_integer_in_a_file_is_one_line(tmp_path: Path) -> None:
    path = tmp_path / "autosave.toml"
    path.write_text("[[objects]]\n[objects.material]\nshininess = 1" + "0" * 400 + "\n")
    with pytest.raises(PresetError, match=r"shininess: expected a number in .* a 401-digit"):
        presets.load(path)
    path.write_text("title = 'x'\nx = " + "7" * 6000 + "\n")  # beyond int()'s digit limit
    with pytest.raises(PresetError, match="is not valid TOML"):
        presets.load(path)


@pytest.mark.parametrize("index", ["²", "٣", "\uff11", "-1", "0x1", " 0"])
def test_indices_are_ascii_digits(index: str) -> None:
    with pytest.raises(PresetError, match="expected a list index"):
        presets.apply_override(BASE, f"objects[{index}].material.kd=0.5")
    assert presets.apply_override(BASE, "objects[0].material.kd=0.5").objects[0].material.kd \
        == (0.5, 0.5, 0.5)


def test_bytes_that_are_not_utf8_are_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "latin1.toml"
    bad.write_bytes(b"title = 'caf\xe9'\n")
    with pytest.raises(PresetError, match="is not UTF-8 text"):
        presets.load(bad)
    # An argument that is not UTF-8 reaches Python as a lone surrogate.
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = subprocess.run([sys.executable.encode(), b"-m", b"app", b"show", b"phong-full",
                          b"--set", b"title=caf\xe9"], capture_output=True, env=env,
                         cwd=ROOT, timeout=60)
    assert run.returncode == 2
    line = one_line_error(run.stderr.decode())
    assert "UTF-8" in line and "title" in line


def test_a_byte_order_mark_is_accepted(tmp_path: Path) -> None:
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + (PRESETS / "phong-full.toml").read_bytes())
    assert presets.load(path) == BASE


@pytest.mark.parametrize("camera", [
    {"projection": "orthographic", "ortho_height": 1e-300},
    {"projection": "orthographic", "ortho_height": 1e-31},
])
def test_a_degenerate_camera_is_one_line(camera: dict[str, object]) -> None:
    data = presets.to_dict(BASE)
    data["camera"] = {**data["camera"], **camera}
    with pytest.raises(PresetError, match=r"camera\.ortho_height: makes the projection degenerate"):
        presets.from_dict(data, "cam.toml")


@pytest.mark.parametrize("camera", [
    {"near": 100.0, "far": 100.00000000000001},
    {"near": 1e-4, "far": 1e9},
    {"projection": "orthographic", "ortho_height": 1e-6},
    {"eye": [1e9, 1e9, 1e9], "far": 1e9},
    {"fov_y": 179.0}, {"fov_y": 1.0},
])
def test_an_extreme_camera_that_is_accepted_renders_without_a_warning(
        renderer: Renderer, camera: dict[str, object]) -> None:
    data = presets.to_dict(BASE)
    data["camera"] = {**data["camera"], **camera}
    scene = presets.from_dict(data, "cam.toml")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pixels = renderer.render_image(scene, 16, 16)
    assert pixels.shape == (16, 16, 3)


text_values = st.one_of(
    st.text(st.characters(codec="utf-8"), max_size=20),
    st.integers().map(str), st.floats().map(repr),
    st.text(st.characters(codec="utf-8"), max_size=12).map(lambda t: repr(t)),
)
keys = st.sampled_from(["title", "material.shininess", "material.kd", "light.type",
                        "camera.fov_y", "camera.eye", "objects[0].mesh", "background"])


@settings(max_examples=150, deadline=None, derandomize=True)
@given(key=keys, value=text_values)
def test_show_prints_only_toml_that_loads_back(key: str, value: str) -> None:
    try:
        scene = presets.apply_override(BASE, f"{key}={value}")
    except PresetError as e:
        assert "\n" not in str(e) and "\x1b" not in str(e)
        return
    assert presets.loads(presets.dumps(scene), "shown") == scene


def test_a_missing_file_is_named_as_the_user_gave_it() -> None:
    """Issue 17 item 7: `show nosuch.png` names nosuch.png, not presets/nosuch.png.toml."""
    for name in ("nosuch.png", "nosuch.toml", "sub/nosuch"):
        code, _, err = run_cli("show", name)
        assert code == 2 and one_line_error(err) == f"lightlab: error: {name}: no such file"
    code, _, err = run_cli("show", "nosuch")  # a bare word is a preset's name
    assert code == 2 and "presets/nosuch.toml: no such file" in one_line_error(err)
