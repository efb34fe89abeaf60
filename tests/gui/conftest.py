"""The GUI tests' display: the user's own, or an Xvfb started for the session.

When DISPLAY is unset, a private Xvfb is started on a free display number
(app.gui.xvfb) and stopped at the end; without Xvfb installed the GUI tests are
skipped, saying so.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

from app.gui.xvfb import private_display
from tests.gui.runner import run_driver

if TYPE_CHECKING:
    from app.state.state import AppState


@pytest.fixture(scope="session")
def display() -> Iterator[str]:
    if os.environ.get("DISPLAY"):
        yield os.environ["DISPLAY"]
        return
    if shutil.which("Xvfb") is None:
        pytest.skip("the GUI tests need a display: DISPLAY is unset and Xvfb is not installed "
                    "(apt-get install xvfb)")
    with private_display() as display:
        yield display


@pytest.fixture(scope="session", autouse=True)
def user_presets_folder(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Save As proposes the user's presets folder: in tests, a temporary one
    (inherited by the lab's subprocesses), never the real home's."""
    from app.scenefiles.user_presets import ENV

    before = os.environ.get(ENV)
    os.environ[ENV] = str(tmp_path_factory.mktemp("user-presets"))
    yield
    if before is None:
        os.environ.pop(ENV, None)
    else:
        os.environ[ENV] = before


# driver.py's one run of the lab, shared by test_gui.py and test_gui_instruments.py.
LAB_DRIVER = Path(__file__).with_name("driver.py")
LAB_RUN_TIMEOUT_S = 120


@pytest.fixture(scope="session")
def lab_run(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("gui")
    return run_driver(display, LAB_DRIVER, out, results=out / "results.json",
                      timeout_s=LAB_RUN_TIMEOUT_S)


StateFactory = Callable[..., "AppState"]


@pytest.fixture
def new_state() -> StateFactory:
    """A fresh AppState on a shipped preset (phong-full unless named), as the
    lab starts on it: `new_state()`, `new_state("course-init")`."""
    from app.state.state import AppState, load_preset

    def make(name: str = "phong-full") -> AppState:
        return AppState.from_scene(load_preset(name), preset_name=name)

    return make
