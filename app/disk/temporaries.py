"""The write path's temporary files that are written but not yet renamed, and
the signal handlers that remove them (app.files stages and commits; this
module only remembers and cleans up)."""
from __future__ import annotations

import contextlib
import os
import signal
import threading
from collections.abc import Iterator
from types import FrameType
from typing import Any

SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))


# Temporaries written but not yet renamed, in any thread.
live: set[str] = set()
_guard_lock = threading.Lock()
_guard_depth = 0
_previous: dict[int, Any] = {}


def remove_live_temporaries() -> None:
    for tmp in list(live):
        drop(tmp)


def _on_signal(signum: int, frame: FrameType | None) -> None:
    previous = _previous.get(signum, signal.SIG_DFL)
    if callable(previous):
        # e.g. Python's KeyboardInterrupt for SIGINT: the exception unwinds
        # through the writers, which remove their temporaries on the way.
        previous(signum, frame)
    elif previous != signal.SIG_IGN:
        remove_live_temporaries()
        # The default action (end the process by this signal), as if the lab
        # had never caught it.
        signal.signal(signum, signal.SIG_DFL)
        os.kill(os.getpid(), signum)


@contextlib.contextmanager
def guard_signals() -> Iterator[None]:
    """Handlers that remove live temporaries, installed only while writing
    (signal handlers can be set from the main thread only; writes from other
    threads rely on the main thread's guard or on the exception path)."""
    global _guard_depth
    main = threading.current_thread() is threading.main_thread()
    if main:
        with _guard_lock:
            _guard_depth += 1
            if _guard_depth == 1:
                for s in SIGNALS:
                    previous = signal.getsignal(s)
                    if previous is None:
                        continue  # a handler set outside Python: it cannot be put back
                    _previous[s] = previous
                    signal.signal(s, _on_signal)
    try:
        yield
    finally:
        if main:
            with _guard_lock:
                _guard_depth -= 1
                if _guard_depth == 0:
                    for s, previous in list(_previous.items()):
                        signal.signal(s, previous)
                    _previous.clear()


def drop(tmp: str) -> None:
    """Remove a temporary (gone already is fine) and forget it."""
    with contextlib.suppress(OSError):
        os.unlink(tmp)
    live.discard(tmp)
