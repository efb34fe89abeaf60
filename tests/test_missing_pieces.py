"""Missing pieces (no display, no EGL, OpenGL older than 3.3, no imgui-bundle):
one line saying what is missing and what provides it, a non-zero exit, no
traceback; and the headless commands need no display."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import moderngl
import pytest

from app import cli
from app.render.context import NoOpenGLError
from tests.conftest import ROOT


def _one_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert "Traceback" not in err[0]
    return err[0]


def test_the_lab_without_a_display(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["LIGHTLAB_STATE_DIR"] = str(tmp_path)
    run = subprocess.run([sys.executable, "-m", "app"], env=env, cwd=ROOT,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == cli.EXIT_ENVIRONMENT
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in run.stderr, run.stderr
    assert "DISPLAY" in lines[0] and "xvfb" in lines[0]
    assert not list(tmp_path.iterdir()), "nothing autosaved by a lab that never opened"


def test_headless_commands_need_no_display(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    run = subprocess.run([sys.executable, "-m", "app", "render", "course-init", "-o",
                          str(tmp_path / "c.png"), "--size", "32x32"],
                         env=env, cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr


class _OldContext:
    def __init__(self) -> None:
        self.version_code = 310
        self.info = {"GL_VERSION": "3.1 Mesa 22.3.6", "GL_RENDERER": "an old card"}


def test_a_window_below_opengl_3_3(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    """hello_imgui made a window whose context is older than 3.3 (its own
    request for 3.3 core was ignored): post_init refuses it in one line."""
    from app.gui import app as gui_app

    monkeypatch.setattr(moderngl, "create_context", lambda *a, **k: _OldContext())
    with pytest.raises(NoOpenGLError, match=r"needs OpenGL 3\.3.*3\.1 Mesa.*libgl1-mesa-dri"):
        gui_app.attach_context()

    def fake_run(params: Any, *_: Any, **__: Any) -> None:
        params.callbacks.post_init()  # what the runner calls once the window exists

    from app.gui import runner

    monkeypatch.setattr(runner.immapp, "run", fake_run)
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setenv("LIGHTLAB_STATE_DIR", str(tmp_path))
    assert cli.main([]) == cli.EXIT_ENVIRONMENT
    line = _one_line(capsys)
    assert "OpenGL 3.3" in line and "3.1 Mesa" in line and "libgl1-mesa-dri" in line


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


@pytest.mark.usefixtures("first_context_use")  # as in a fresh process
@pytest.mark.parametrize("message", ["eglCreateContext failed (0x3009)",
                                     "The version required is not supported"])
def test_headless_below_opengl_3_3(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                   capsys: pytest.CaptureFixture[str], message: str) -> None:
    def old_gl(**_: Any) -> None:
        raise Exception(message)  # what glcontext raises when 3.3 cannot be had

    monkeypatch.setattr(moderngl, "create_standalone_context", old_gl)
    assert cli.main(["render", "phong-full", "-o", str(tmp_path / "x.png")]) == 1
    line = _one_line(capsys)
    assert "OpenGL 3.3" in line and message in line and "libgl1-mesa-dri" in line
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("missing", ["No module named 'imgui_bundle'",
                                     "libGL.so.1: cannot open shared object file"])
def test_the_lab_without_its_libraries(monkeypatch: pytest.MonkeyPatch, missing: str,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    import builtins

    real_import = builtins.__import__

    def failing_import(name: str, *args: Any, **kwargs: Any) -> Any:
        if name in ("app.gui.runner", "app.gui.app"):  # what the CLI imports, and what that needs
            raise ImportError(missing)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", failing_import)
    assert cli.main([]) == cli.EXIT_ENVIRONMENT
    line = _one_line(capsys)
    assert missing in line
    assert ("apt-get install libgl1" if "libGL" in missing else "pip install imgui-bundle") in line
