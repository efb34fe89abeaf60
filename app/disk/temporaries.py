"""The write path's temporary files that are written but not yet renamed, and
the signal handlers that remove them (app.files stages and commits; this
module makes, remembers and cleans up).

Every temporary is born here (`new`), and from that moment until it is renamed
(`renamed`) or removed (`drop`) SIGINT, SIGTERM and SIGHUP remove it first:
the handlers are installed with the first live temporary and put back with
the last, so no writer (a staged save, a batch, ffmpeg writing a video to a
path) can forget them. A handler does what the signal did before: a Python
handler (SIGINT's KeyboardInterrupt) unwinds through the writer, which drops
its temporary; the default action first removes every live temporary, then
ends the process by that signal. Signal handlers can be set from the main
thread only: a temporary made in another thread relies on the main thread's
handlers, if any, and on the exception path.
"""
from __future__ import annotations

import contextlib
import os
import signal
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path
from types import FrameType
from typing import Any

SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))


# Temporaries written but not yet renamed, in any thread.
live: set[str] = set()
_holding: set[str] = set()  # those whose birth installed (or shared) the handlers
_lock = threading.RLock()  # re-entrant: a handler may run while its thread holds it
_installed = False
_previous: dict[int, Any] = {}


def new(directory: Path, prefix: str, suffix: str) -> tuple[int, str]:
    """A new temporary file in `directory` (tempfile.mkstemp's descriptor and
    name), live from the moment it exists. The signals are held back while it
    is made, so none can fall between the file and its record."""
    main = threading.current_thread() is threading.main_thread()
    with _signals_held():
        if main:
            _hold()
        try:
            fd, name = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=directory)
        except BaseException:
            if main:
                _let_go()
            raise
        with _lock:
            live.add(name)
            if main:
                _holding.add(name)
    return fd, name


def renamed(tmp: str) -> None:
    """The temporary is in place under its target's name: no longer ours to remove."""
    with _lock:
        live.discard(tmp)
        if tmp in _holding:
            _holding.discard(tmp)
            _let_go()


def drop(tmp: str) -> None:
    """Remove a temporary (gone already is fine) and forget it."""
    with contextlib.suppress(OSError):
        os.unlink(tmp)
    renamed(tmp)


def remove_live_temporaries() -> None:
    for tmp in list(live):
        drop(tmp)


def _hold() -> None:
    global _installed
    with _lock:
        if not _holding and not _installed:
            for s in SIGNALS:
                previous = signal.getsignal(s)
                if previous is None:
                    continue  # a handler set outside Python: it cannot be put back
                _previous[s] = previous
                signal.signal(s, _on_signal)
            _installed = True


def _let_go() -> None:
    """The last holder gone: the handlers as they were. From another thread
    (where signal.signal is refused) they stay, harmless with nothing live,
    until the main thread next lets go."""
    global _installed
    with _lock:
        if _holding or not _installed:
            return
        if threading.current_thread() is not threading.main_thread():
            return
        for s, previous in list(_previous.items()):
            signal.signal(s, previous)
        _previous.clear()
        _installed = False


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
def _signals_held() -> Iterator[None]:
    """SIGINT, SIGTERM and SIGHUP delivered only after the block (where the
    system can hold them back; the handler then runs as soon as it ends)."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    before = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)
