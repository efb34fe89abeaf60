"""Bad input, failed saves and missing pieces: never a traceback, never a lost file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from app import cli, files
from app.files import write_stream
from app.model.scene import Scene
from app.scenefiles import presets
from app.scenefiles.images import ImageWriteError, load_scene_from_png, save_png
from app.scenefiles.presets import PresetError
from tests.conftest import PRESETS, ROOT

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
    real_loads = presets.tomllib.loads
    monkeypatch.setattr(presets.tomllib, "loads",
                        lambda text: parsed.append(len(text)) or real_loads(text))
    with pytest.raises(PresetError, match="at most 1 MiB"):
        presets.load(big)
    assert parsed == [], "the 10 MiB file was parsed before it was refused"
    deep = "x = " + "[" * 5000 + "]" * 5000
    with pytest.raises(PresetError):
        presets.loads(deep, "deep.toml")
    assert parsed == [len(deep)], "control: a small file is parsed"


def test_save_to_read_only_folder_is_one_clear_line(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """A folder the lab may not write into: one line, whoever runs the suite.
    As a user, a folder chmod'ed read-only; as root (who writes into those),
    sysfs, which refuses a new file to anyone; and, for both, a read-only
    file system as the kernel reports it (EROFS from the temporary file)."""
    image = np.zeros((2, 2, 3), np.uint8)
    save_png(tmp_path / "ok.png", image, Scene())  # control: a writable folder is fine
    assert load_scene_from_png(tmp_path / "ok.png") == Scene()
    if os.geteuid() != 0:
        folder = tmp_path / "ro"
        folder.mkdir()
        folder.chmod(0o500)
    else:
        folder = Path("/sys")
    with pytest.raises(ImageWriteError, match=r"cannot write here \(") as caught:
        save_png(folder / "x.png", image, Scene())
    assert "\n" not in str(caught.value) and not (folder / "x.png").exists()
    import tempfile

    def read_only(*args: Any, **kwargs: Any) -> Any:
        raise OSError(30, "Read-only file system")

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    with pytest.raises(ImageWriteError, match=r"cannot write here \(Read-only file system\)"):
        save_png(tmp_path / "y.png", image, Scene())
    assert not (tmp_path / "y.png").exists()


def test_a_failed_write_keeps_the_old_file(tmp_path: Path) -> None:
    target = tmp_path / "shot.png"
    save_png(target, np.zeros((4, 4, 3), np.uint8), Scene(title="old"))
    before = target.read_bytes()

    def disk_full(f: Any) -> None:
        f.write(b"partial")
        raise OSError(28, "No space left on device")

    with pytest.raises(ImageWriteError, match="No space left on device"):
        write_stream(target, disk_full)
    assert target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["shot.png"], "no temporary file left"


SAVER = """
import sys, numpy as np
from pathlib import Path
from app.scenefiles.images import save_png
from app.model.scene import Scene
target = Path(sys.argv[1])
rng = np.random.default_rng(0)
print("ready", flush=True)
i = 0
while True:
    i += 1
    pixels = rng.integers(0, 255, (256, 256, 3), dtype=np.uint8)
    save_png(target, pixels, Scene(title=f"save {i}"))
"""


def test_killing_a_save_at_any_moment_leaves_a_whole_file(tmp_path: Path) -> None:
    target = tmp_path / "shot.png"
    rng = np.random.default_rng(1)
    for _ in range(25):
        proc = subprocess.Popen([sys.executable, "-c", SAVER, str(target)], cwd=ROOT,
                                stdout=subprocess.PIPE, text=True)
        assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
        time.sleep(float(rng.uniform(0.0, 0.15)))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        if target.exists():
            with Image.open(target) as image:
                image.load()  # a truncated PNG raises here
            assert load_scene_from_png(target).title.startswith("save ")
    assert target.exists(), "some save should have completed in 25 tries"


@pytest.mark.usefixtures("first_context_use")  # as in a fresh process
def test_no_opengl_is_one_line_naming_the_package(monkeypatch: pytest.MonkeyPatch,
                                                  tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    import moderngl

    def no_egl(**_: Any) -> None:
        raise Exception("libEGL.so: cannot open shared object file")

    monkeypatch.setattr(moderngl, "create_standalone_context", no_egl)
    status = cli.main(["render", "phong-full", "-o", str(tmp_path / "x.png")])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 1
    assert len(err) == 1 and "libegl1" in err[0] and "libEGL.so" in err[0]
    assert not (tmp_path / "x.png").exists()


def test_headless_commands_need_no_display(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    run = subprocess.run([sys.executable, "-m", "app", "render", "course-init", "-o",
                          str(tmp_path / "c.png"), "--size", "32x32"],
                         env=env, cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
