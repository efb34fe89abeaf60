"""The GUI tests' display: the user's own, or an Xvfb started for the session.

When DISPLAY is unset, a private Xvfb is started on a free display number
(app.gui.xvfb) and stopped at the end; without Xvfb installed the GUI tests are
skipped, saying so.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator

import pytest

from app.gui.xvfb import private_display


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
    from app.user_presets import ENV

    before = os.environ.get(ENV)
    os.environ[ENV] = str(tmp_path_factory.mktemp("user-presets"))
    yield
    if before is None:
        os.environ.pop(ENV, None)
    else:
        os.environ[ENV] = before
