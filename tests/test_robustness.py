"""Bad input of any shape, fuzzed: any TOML tree, any bytes, any `--set`
assignment, any PNG-shaped bytes, a preset cut anywhere, a huge or deeply
nested file is a scene or one clear line, never a traceback.

The neighbours: each value's own answer is tests/test_preset_values.py's;
failed and killed saves, tests/test_files_write.py's; missing pieces (no
display, no EGL, old OpenGL), tests/test_missing_pieces.py's; a long session
of edits, tests/test_soak.py's.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app import files
from app.disk import toml_text
from app.model.scene import Scene
from app.scenefiles import presets
from app.scenefiles.images import load_scene_from_png
from app.scenefiles.presets import PresetError
from tests.conftest import PRESETS

KEYS = ["title", "lights", "objects", "camera", "shading", "material", "type", "color",
        "position", "direction", "kd", "ks", "shininess", "mesh", "resolution", "transform",
        "scale", "frequency", "terms", "attenuation", "spot_cutoff", "eye", "near", "far"]
# TOML has no null: the tree's leaves are the scalars a file can hold.
toml_scalars = st.one_of(
    st.booleans(), st.integers(-10**20, 10**20),
    # Integers of any length (a float holds up to about 1.8e308).
    st.integers(10**300, 10**400), st.integers(-10**400, -10**300),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.text(st.characters(codec="utf-8", categories=["Cc", "Zl", "Zp", "Nd"]), max_size=6),
    st.sampled_from(["point", "spot", "phong", "sphere", "teapot", "two"]),
)
toml_values = st.recursive(
    toml_scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.dictionaries(st.sampled_from(KEYS) | st.text(max_size=6), inner, max_size=4),
    ),
    max_leaves=25,
)
trees = st.dictionaries(st.sampled_from(KEYS), toml_values, max_size=6)


# Unique keys drawn from a short list make hypothesis reject some dictionaries;
# that is the strategy's shape, not a sign of a weak test.
@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(trees)
def test_any_toml_tree_is_a_scene_or_one_clear_error(tree: dict[str, Any]) -> None:
    try:
        text = tomli_w.dumps(tree)
    except (TypeError, ValueError):
        return  # not representable as TOML (e.g. NaN keys): nothing a file could hold
    try:
        scene = presets.loads(text, "fuzz.toml")
    except PresetError as e:
        assert str(e).startswith("fuzz.toml"), e
        assert not files.has_control(str(e)), repr(str(e))
    else:
        assert isinstance(scene, Scene)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.binary(max_size=300))
def test_any_bytes_are_a_scene_or_one_clear_error(raw: bytes) -> None:
    try:
        presets.loads(raw, "junk.toml")
    except PresetError as e:
        assert not files.has_control(str(e)), repr(str(e))


override_keys = st.one_of(
    st.sampled_from(["material.shininess", "light.intensity", "title", "camera.eye",
                     "objects[0].material.kd", "lights[0].type", "background"]),
    # List indices in every kind of digit, and keys with control characters.
    st.builds(lambda d, rest: f"objects[{d}]{rest}",
              st.text(st.characters(categories=["Nd", "No"]), min_size=1, max_size=3),
              st.sampled_from([".mesh", ".material.ks", ""])),
    st.text(max_size=10),
)
override_values = st.one_of(
    st.integers(-10**500, 10**500).map(str),
    st.text(max_size=12),  # control characters included
    st.binary(max_size=8).map(lambda b: b.decode("utf-8", "surrogateescape")),
    st.floats().map(repr), st.just("1e400"), st.just("[1, 2, 3]"),
)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(key=override_keys, value=override_values)
def test_any_override_is_a_scene_or_one_clear_error(key: str, value: str) -> None:
    base = presets.load(PRESETS / "phong-full.toml")
    try:
        scene = presets.apply_override(base, f"{key}={value}")
    except PresetError as e:
        assert str(e).startswith("--set") and not files.has_control(str(e)), repr(str(e))
    else:
        assert presets.loads(presets.dumps(scene), "shown") == scene


@settings(max_examples=200, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.binary(max_size=200))
def test_any_png_shaped_bytes_are_a_scene_or_one_clear_error(tmp_path: Path, raw: bytes) -> None:
    path = tmp_path / "junk.png"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDR" + raw)
    try:
        load_scene_from_png(path)
    except PresetError as e:
        assert str(e).startswith(str(path)) and not files.has_control(str(e))


@pytest.mark.parametrize("path", sorted(PRESETS.glob("*.toml")), ids=lambda p: p.stem)
def test_truncated_presets(path: Path) -> None:
    raw = path.read_bytes()
    for cut in range(0, len(raw), max(1, len(raw) // 40)):
        try:
            presets.loads(raw[:cut], "cut.toml")
        except PresetError as e:
            assert "\n" not in str(e)


def test_huge_and_deep_files_are_refused_quickly(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    """Refused by their size before any parsing (not by a timer: speed is
    `lightlab bench`'s), and a deep nesting is a PresetError, not a RecursionError."""
    big = tmp_path / "big.toml"
    big.write_bytes(b"# " + b"x" * (10 << 20))
    parsed: list[int] = []
    real_loads = toml_text.tomllib.loads
    monkeypatch.setattr(toml_text.tomllib, "loads",
                        lambda text: parsed.append(len(text)) or real_loads(text))
    with pytest.raises(PresetError, match="at most 1 MiB"):
        presets.load(big)
    assert parsed == [], "the 10 MiB file was parsed before it was refused"
    deep = "x = " + "[" * 5000 + "]" * 5000
    with pytest.raises(PresetError, match="nested more than 16 deep"):
        presets.loads(deep, "deep.toml")
    assert parsed == [], "the deep file was parsed before it was refused"
    shallow = "[[objects]]\nmaterial.kd = [1, 0, 0]\n"
    presets.loads(shallow, "shallow.toml")
    assert parsed == [len(shallow)], "control: a small file is parsed"
