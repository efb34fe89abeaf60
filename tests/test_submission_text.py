"""A submission's text as the checker reads it (app/grading/submission.py),
without compiling anything: line ends, comments, line numbers. The GPU side
of the same reading is tests/test_submissions.py's."""

from __future__ import annotations

import pytest

from app.grading import submission
from app.grading.submission import SubmissionError

DIFFUSE = {"diffuse": "float diffuse(vec3 N, vec3 L)"}


def test_windows_and_old_mac_line_ends_are_one_line_end_each() -> None:
    text = "a\r\nb\rc\nd"
    assert submission.normalise(text, "s.glsl") == "a\nb\nc\nd"
    # The line a refusal names is the line the student's editor shows.
    bad = "float diffuse(vec3 N, vec3 L) {\r\n  return 0.0;\r\n}\r\nuniform float x;\r\n"
    with pytest.raises(SubmissionError, match=r"^s\.glsl:4: 'uniform' declarations"):
        submission.check(bad, "s.glsl", DIFFUSE)


def test_an_unterminated_block_comment_runs_to_the_end_as_the_compiler_reads_it() -> None:
    """GLSL reads everything after an unclosed /* as comment; so does the
    checker (one reading for all), keeping each line break for the numbers."""
    assert submission.strip_comments("a /* b\nc") == "a     \n "
    assert submission.strip_comments("a /* b */ c // d\ne") == "a         c     \ne"
    text = "float diffuse(vec3 N, vec3 L) {\n  return 0.0;\n}\n/* note\n#define X\nuniform y;"
    found = submission.check(text, "s.glsl", DIFFUSE)
    assert [(d.name, d.line) for d in found] == [("diffuse", 1)]
