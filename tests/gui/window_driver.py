"""The lab in a window, driven through tests/gui/window_steps.py only: a run
of its own (tests/gui/test_window_pixels.py), so that the Test Engine's
one-minute watchdog on the main run (tests/gui/driver.py) is not shared.

    python tests/gui/window_driver.py OUT_DIR
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.gui import driver  # noqa: E402
from tests.gui.window_steps import STEPS  # noqa: E402

if __name__ == "__main__":
    driver.STEPS = STEPS
    # Smaller than the main run's window: the checks render and measure the
    # view again at its size, and a third of the pixels is a third of the time.
    driver.WINDOW = (960, 540)
    raise SystemExit(driver.main(Path(sys.argv[1]).resolve()))
