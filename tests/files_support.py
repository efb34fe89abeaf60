"""Helpers for the tests of app/files.py's mechanisms (tests/test_files_*.py)."""

from __future__ import annotations

import contextlib
import hashlib
import io
from pathlib import Path

from app import cli, files


def run_cli(*args: str) -> tuple[int, str, str]:
    """`lightlab ARGS` in this process: (exit status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(list(args))
    return code, out.getvalue(), err.getvalue()


def one_line_error(err: str) -> str:
    """The single error line of a failed command: the only line but for a
    batch's progress bar before it, with no control character in it."""
    lines = [line for line in err.splitlines() if " [" not in line or "error" in line]
    assert len(lines) == 1 and lines[0].startswith("lightlab: error: "), err
    assert not files.has_control(lines[0]), repr(err)
    return lines[0]


def digests(folder: Path) -> dict[str, str]:
    """sha256 of every file under `folder`, by relative name (temporaries included)."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def temporaries(folder: Path) -> list[Path]:
    return sorted(folder.rglob(".ll-*.tmp"))
