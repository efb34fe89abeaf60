"""What the scene loader (app.scenefiles.presets) answers to every value a
file or `--set` gives it (mechanism 4 of docs/robustness.md): a bad value is
one line naming the file, the key and what was expected; integers of any
length, floats beyond the float range, ASCII-digit indices, text that is not
UTF-8, a byte-order mark and a degenerate camera each have an answer; the
extreme values that are valid load (and render without a warning); `show`
prints only TOML that loads back.

The shipped presets themselves are tests/test_presets.py's; random TOML trees,
bytes and `--set` assignments are fuzzed in tests/test_robustness.py.
"""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.model.limits import MIN_NEAR, MIN_SCALE
from app.model.scene import Frequency
from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.presets import PresetError
from tests.conftest import PRESETS, ROOT
from tests.files_support import one_line_error, run_cli

BASE = presets.load(PRESETS / "phong-full.toml")


# ---------------------------------------------------------------- one line naming file and key


BAD = [
    ("title = 3", "title: expected a string, got 3"),
    ("colour = 1", "colour: unknown key"),
    ("[shading]\nfrequency = 'smooth'",
     "shading.frequency: expected one of 'flat', 'gouraud', 'phong', got 'smooth'"),
    ("[[lights]]\ndirection = [0, 0, 0]",
     "lights[0].direction: expected a non-zero vector, got [0, 0, 0]"),
    ("[[lights]]\ncolor = [1, 1]", "lights[0].color: expected an RGB colour [r, g, b] or a number"),
    ("[[lights]]\nspot_cutoff = 120",
     "lights[0].spot_cutoff: expected a number in [0, 90], got 120"),
    ("[[lights]]\nintensity = nan", "lights[0].intensity: expected a finite number, got nan"),
    ("[[lights]]\nenabled = 1", "lights[0].enabled: expected true or false, got 1"),
    ("[[lights]]\ntype = 'point'\nattenuation = [0, 0, 0]",
     "lights[0].attenuation: expected at least one of kc, kl, kq to be positive"),
    ("[[objects]]\nmaterial = { kd = -0.5 }",
     "objects[0].material.kd[0]: expected a number in [0, 1], got -0.5"),
    ("[[objects]]\nmaterial = { shininess = inf }",
     "objects[0].material.shininess: expected a finite number, got inf"),
    ("[[objects]]\nmesh = 'cone'", "objects[0].mesh: expected one of sphere, cube, torus"),
    ("[[objects]]\nresolution = 2", "objects[0].resolution: expected 0 (the default) or 3"),
    ("[[objects]]\ntransform = { scale = [1, 0, 1] }",
     "objects[0].transform.scale[1]: expected a number in (0, 1e+06], got 0"),
    ("objects = []", "objects: expected at least one object"),
    ("[camera]\neye = [0, 0, 0]", "camera.target: expected a point other than camera.eye"),
    ("[camera]\nup = [0, 0, 1]", "camera.up: expected a direction not parallel to the view"),
    ("[camera]\nnear = 2.0\nfar = 1.0", "camera.far: expected more than near (2)"),
    ("lights = 3", "lights: expected a list of tables, got 3"),
    ("[shading\n", "is not valid TOML"),
    ("\n".join(["[[lights]]"] * 9), "lights: at most 8 lights, got 9"),
]


def assert_one_line_error(tmp_path: Path, text: str, message: str) -> None:
    """Loading `text` as a preset file fails with one line: the file, then `message`."""
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(PresetError) as err:
        presets.load(path)
    line = str(err.value)
    assert line.startswith(f"{path}: "), line
    assert message in line, line
    assert "\n" not in line


@pytest.mark.parametrize(("text", "message"), BAD, ids=[m.split(":")[0] for _, m in BAD])
def test_bad_preset_names_file_key_and_expectation(
    tmp_path: Path, text: str, message: str
) -> None:
    assert_one_line_error(tmp_path, text, message)


def test_missing_file_and_non_utf8(tmp_path: Path) -> None:
    with pytest.raises(PresetError, match="no such file"):
        presets.load(tmp_path / "nope.toml")
    raw = tmp_path / "latin1.toml"
    raw.write_bytes(b'title = "caf\xe9"')
    with pytest.raises(PresetError, match="not UTF-8"):
        presets.load(raw)


def test_overrides() -> None:
    scene = presets.load(PRESETS / "phong-full.toml")
    changed = presets.apply_override(scene, "material.shininess=200")
    assert changed.objects[0].material.shininess == 200.0
    assert changed.objects[1] == scene.objects[1]
    assert presets.apply_override(scene, "shading.frequency=gouraud").shading.frequency \
        is Frequency.GOURAUD
    assert presets.apply_override(scene, "lights[0].color=[1, 0, 0]").lights[0].color \
        == (1.0, 0.0, 0.0)
    assert dataclasses.replace(scene, title="x") == presets.apply_override(scene, "title=x")


@pytest.mark.parametrize(("assignment", "message"), [
    ("material.shininess=-1",
     "--set: objects[0].material.shininess: expected a number in [0, 100000]"),
    ("material.shine=3", "objects[0].material.shine: unknown key"),
    ("lights[5].intensity=2", "lights[5].intensity: no such key"),
    ("shininess", "expected key.path=value"),
])
def test_bad_overrides(assignment: str, message: str) -> None:
    scene = presets.load(PRESETS / "phong-full.toml")
    with pytest.raises(PresetError, match=message.replace("[", r"\[").replace("+", r"\+")):
        presets.apply_override(scene, assignment)


# ---------------------------------------------------------------- out of range, NaN, zero


SPOT = "[[lights]]\ntype = 'spot'\nposition = [0, 2, 0]\ndirection = [0, -1, 0]\n"
POINT = "[[lights]]\ntype = 'point'\n"

OUT_OF_RANGE = [
    # negative coefficients
    ("[[objects]]\nmaterial = { ka = [0.1, -0.2, 0.1] }",
     "objects[0].material.ka[1]: expected a number in [0, 1], got -0.2"),
    ("[[objects]]\nmaterial = { ks = -1 }",
     "objects[0].material.ks[0]: expected a number in [0, 1]"),
    ("[[objects]]\nmaterial = { shininess = -1 }",
     "objects[0].material.shininess: expected a number in [0, 100000], got -1"),
    ("[[objects]]\nmaterial = { emission = -0.1 }", "objects[0].material.emission[0]: expected"),
    (POINT + "attenuation = [1, -0.5, 0]",
     "lights[0].attenuation[1]: expected a number in [0, 1e+06], got -0.5"),
    ("[[lights]]\nintensity = -2", "lights[0].intensity: expected a number in [0, 1e+06], got -2"),
    ("[[lights]]\ncolor = [1, -1, 1]", "lights[0].color[1]: expected a number in [0, 1e+06]"),
    (SPOT + "spot_exponent = -3", "lights[0].spot_exponent: expected a number in [0, 10000]"),
    ("[shading]\nglobal_ambient = -0.2", "shading.global_ambient[0]: expected a number in [0"),
    # NaN and infinity, wherever a number goes
    ("[[objects]]\nmaterial = { kd = [0.5, nan, 0.5] }",
     "objects[0].material.kd[1]: expected a finite number, got nan"),
    (POINT + "position = [0, nan, 0]", "lights[0].position[1]: expected a finite number, got nan"),
    (POINT + "attenuation = [inf, 0, 0]", "lights[0].attenuation[0]: expected a finite number"),
    ("[camera]\neye = [0, 0, -inf]", "camera.eye[2]: expected a finite number, got -inf"),
    (SPOT + "spot_cutoff = nan", "lights[0].spot_cutoff: expected a finite number, got nan"),
    # zero directions
    (SPOT.replace("[0, -1, 0]", "[0, 0, 0]"),
     "lights[0].direction: expected a non-zero vector, got [0, 0, 0]"),
    ("[[lights]]\ndirection = [1e-13, 0, 0]", "lights[0].direction: expected a non-zero vector"),
    ("[camera]\nup = [0, 0, 0]", "camera.up: expected a non-zero vector, got [0, 0, 0]"),
    ("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]", "camera.target: expected a point other"),
    # the cone: [0, 90] (GL's 180, "no cone", is a point light here)
    (SPOT + "spot_cutoff = -1", "lights[0].spot_cutoff: expected a number in [0, 90], got -1"),
    (SPOT + "spot_cutoff = 90.5", "lights[0].spot_cutoff: expected a number in [0, 90], got 90.5"),
    (SPOT + "spot_cutoff = 180", "lights[0].spot_cutoff: expected a number in [0, 90], got 180"),
    # attenuation that is zero everywhere: 1/0 at every distance
    (SPOT + "attenuation = [0, 0, 0]",
     "lights[0].attenuation: expected at least one of kc, kl, kq to be positive"),
    # depth and the normal matrix
    ("[camera]\nnear = 0.0", "camera.near: expected a number in [0.0001, 1e+06], got 0"),
    ("[camera]\nnear = 1e-5", "camera.near: expected a number in [0.0001, 1e+06], got 1e-05"),
    ("[[objects]]\ntransform = { scale = [1, 1e-9, 1] }",
     "objects[0].transform.scale[1]: expected at least 1e-06 (the normal matrix divides by it)"),
]


@pytest.mark.parametrize(("text", "message"), OUT_OF_RANGE,
                         ids=[m.split(":")[0] + " " + m[-12:] for _, m in OUT_OF_RANGE])
def test_invalid_input_is_one_clear_line(tmp_path: Path, text: str, message: str) -> None:
    assert_one_line_error(tmp_path, text, message)


@pytest.mark.parametrize(("assignment", "message"), [
    ("material.shininess=nan", "--set: objects[0].material.shininess: expected a finite number"),
    ("light.direction=[0, 0, 0]", "--set: lights[0].direction: expected a non-zero vector"),
    ("light.spot_cutoff=91", "--set: lights[0].spot_cutoff: expected a number in [0, 90]"),
    ("material.kd=-0.1", "--set: objects[0].material.kd[0]: expected a number in [0, 1]"),
])
def test_overrides_are_validated_too(assignment: str, message: str) -> None:
    with pytest.raises(PresetError) as err:
        presets.apply_override(presets.from_dict({}), assignment)
    assert message in str(err.value), str(err.value)


GOOD = [
    SPOT + "spot_cutoff = 0",
    SPOT + "spot_cutoff = 90\nspot_exponent = 1e3",
    "[[objects]]\nmaterial = { shininess = 1e5, kd = 1, ks = 1 }",
    "[[objects]]\nmaterial = { shininess = 1e-6 }",
    POINT + "attenuation = [0, 0, 1]\nintensity = 1e6",
    POINT + "attenuation = [1e6, 1e6, 1e6]\nintensity = 1e-8",
    f"[camera]\nnear = {MIN_NEAR}\nfar = 1e6",
    f"[[objects]]\ntransform = {{ scale = [1000, 1, {MIN_SCALE}] }}",
    "\n".join(["[[lights]]\nintensity = 1e6"] * 8),
]


@pytest.mark.parametrize("text", GOOD, ids=range(len(GOOD)))
def test_extreme_valid_values_load(text: str) -> None:
    presets.loads(text, "good.toml")


# ---------------------------------------------------------------- any number, any string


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


def test_a_very_long_key_is_shown_by_its_start_and_length() -> None:
    # Before: a 100,000-character --set key made a 100 KB error line.
    key = "objects[0]." + "b" * 100_000
    with pytest.raises(PresetError) as caught:
        presets.apply_override(presets.load(presets.find("course-init")), f"{key}=1")
    message = str(caught.value)
    assert len(message) < 400 and "objects[0].bbb" in message, message[:400]
    assert "(100,011 characters)" in message
