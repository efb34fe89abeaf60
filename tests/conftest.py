"""Shared fixtures: one headless EGL context for the session, GL errors checked
around every test that draws (as moderngl's own suite does)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import moderngl
import pytest

from app.render.context import as_if_first_use, headless_context
from app.render.renderer import Renderer

ROOT = Path(__file__).resolve().parent.parent
PRESETS = ROOT / "presets"


@pytest.fixture(scope="session")
def gl_context() -> moderngl.Context:
    # The process's one headless context (app.render.context): commands run
    # in-process by the tests draw through the same one.
    return headless_context()


@pytest.fixture(scope="session")
def session_renderer(gl_context: moderngl.Context) -> Renderer:
    return Renderer(gl_context)


@pytest.fixture
def renderer(session_renderer: Renderer) -> Iterator[Renderer]:
    ctx = session_renderer.ctx
    assert ctx.error == "GL_NO_ERROR", "a GL error was pending before the test"
    yield session_renderer
    assert ctx.error == "GL_NO_ERROR", "the test left a GL error"


@pytest.fixture
def first_context_use() -> Iterator[None]:
    """The test runs as if no headless context had been made yet (as in a
    fresh process); the session's context is back for the next test."""
    with as_if_first_use():
        yield


@pytest.fixture(autouse=True, scope="session")
def _no_user_settings(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """No test reads, sets aside or writes the user's own GUI settings
    (app/state/settings.py): they all get one file of their own (subprocesses
    inherit it)."""
    import os

    from app.state.settings import ENV_FILE

    before = os.environ.get(ENV_FILE)
    os.environ[ENV_FILE] = str(tmp_path_factory.mktemp("settings") / "settings.toml")
    yield
    if before is None:
        os.environ.pop(ENV_FILE, None)
    else:
        os.environ[ENV_FILE] = before
