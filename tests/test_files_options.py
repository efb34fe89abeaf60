"""Mechanism 6, options are checked against the machine before anything is
allocated: --samples against GL_MAX_SAMPLES, --size against the largest
renderbuffer and viewport and the memory budget of one render."""

from __future__ import annotations

from pathlib import Path

import moderngl
import pytest

from app.render import gl_limits
from app.render.gl_limits import OptionError, check_render
from tests.files_support import digests, one_line_error, run_cli


def test_samples_above_the_contexts_limit_are_one_line(tmp_path: Path,
                                                       gl_context: moderngl.Context) -> None:
    most = int(gl_context.info["GL_MAX_SAMPLES"])
    code, _, err = run_cli("render", "phong-full", "-o", str(tmp_path / "x.png"),
                           "--size", "16x16", "--samples", str(most * 2))
    assert code == 2
    line = one_line_error(err)
    assert f"--samples {most * 2}" in line and "GL_MAX_SAMPLES" in line and f"0 ... {most}" in line
    assert digests(tmp_path) == {}
    # The largest it supports renders.
    code, _, err = run_cli("render", "phong-full", "-o", str(tmp_path / "x.png"),
                           "--size", "16x16", "--samples", str(most))
    assert code == 0, err


def test_a_size_beyond_the_memory_budget_is_one_line(tmp_path: Path,
                                                     gl_context: moderngl.Context) -> None:
    most = int(gl_context.info["GL_MAX_SAMPLES"])
    code, _, err = run_cli("render", "phong-full", "-o", str(tmp_path / "x.png"),
                           "--size", "8192x8192", "--samples", str(most))
    assert code == 2
    line = one_line_error(err)
    assert "MiB" in line and f"{gl_limits.MEMORY_BUDGET >> 20} MiB" in line
    assert digests(tmp_path) == {}


class _FakeContext:
    def __init__(self, **info: object) -> None:
        self.info = {"GL_RENDERER": "a small GPU", "GL_MAX_SAMPLES": 8,
                     "GL_MAX_RENDERBUFFER_SIZE": 16384, "GL_MAX_VIEWPORT_DIMS": (16384, 8192),
                     **info}


@pytest.mark.parametrize(("size", "samples", "says"), [
    ((16384, 16), 8, None), ((8192, 8192), 0, None), ((16385, 16), 0, "at most 16384x8192"),
    ((16, 8193), 0, "GL_MAX_VIEWPORT_DIMS"), ((16, 16), 9, "GL_MAX_SAMPLES"),
    ((16, 16), -1, "0 ... 8"), ((8192, 8192), 2, "budget for one render is 1024 MiB"),
    ((16, 16), 3, "--samples 3: expected 0, 1 or a power of two"), ((16, 16), 6, "power of two"),
    ((16, 16), 1, None),
])
def test_each_limit_is_named(size: tuple[int, int], samples: int, says: str | None) -> None:
    if says is None:
        check_render(_FakeContext(), *size, samples)
        return
    with pytest.raises(OptionError, match=says):
        check_render(_FakeContext(), *size, samples)


def test_an_msaa_render_counts_its_resolve_buffer() -> None:
    """With samples, one render holds the multisampled colour and depth for
    each sample *and* the single-sample pair it resolves into, then the
    read-back and the picture: (1 + samples) x 8 + 7 bytes a pixel."""
    assert gl_limits.render_bytes(100, 10, 0) == 1000 * (8 + 7)
    assert gl_limits.render_bytes(100, 10, 1) == 1000 * (8 + 7)
    assert gl_limits.render_bytes(100, 10, 4) == 1000 * (5 * 8 + 7)
    # 8 samples: 79 bytes a pixel. 4096 x 2900 is 895 MiB, within the 1 GiB;
    # 4096 x 3400 is 1049 MiB, refused, where forgetting the resolve buffer
    # (71 bytes a pixel) would make it 943 MiB and let it through.
    check_render(_FakeContext(), 4096, 2900, 8)
    with pytest.raises(OptionError, match="needs 1049 MiB"):
        check_render(_FakeContext(), 4096, 3400, 8)


def test_a_context_without_msaa_still_draws_one_sample() -> None:
    """GL_MAX_SAMPLES 0 (no multisampling): --samples 0 and 1 both mean a
    plain render, and only 2 and up are refused."""
    ctx = _FakeContext(GL_MAX_SAMPLES=0)
    check_render(ctx, 16, 16, 0)
    check_render(ctx, 16, 16, 1)
    with pytest.raises(OptionError, match=r"--samples 2: a small GPU supports 0 \.\.\. 0"):
        check_render(ctx, 16, 16, 2)


@pytest.mark.parametrize("command", [
    ["sweep", "--vary", "material.shininess=1:9:2"], ["animate", "--orbit-camera", "--seconds",
                                                      "0.1"]], ids=lambda c: c[0])
def test_sweep_and_animate_check_samples_against_the_context_too(
        tmp_path: Path, gl_context: moderngl.Context, command: list[str]) -> None:
    # Before: moderngl's "the number of samples is invalid" as a traceback.
    most = int(gl_context.info["GL_MAX_SAMPLES"])
    if most * 2 not in (2, 4, 8):
        pytest.skip(f"GL_MAX_SAMPLES is {most}: every choice of --samples is supported")
    suffix = ".png" if command[0] == "sweep" else ".gif"
    code, _, err = run_cli(command[0], "phong-full", *command[1:], "-o",
                           str(tmp_path / f"x{suffix}"), "--size", "16x16",
                           "--samples", str(most * 2))
    assert code == 2
    line = one_line_error(err)
    assert f"--samples {most * 2}" in line and "GL_MAX_SAMPLES" in line
    assert digests(tmp_path) == {}
