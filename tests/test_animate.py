"""`lightlab animate`: motion rendered offscreen, encoded, and read back by imageio."""

from __future__ import annotations

import math
from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pytest

from app import files
from app.content import animate, sweep
from app.render.renderer import Renderer
from app.scenefiles import presets
from tests.helpers import lightlab

CLIP_TIMEOUT_S = 180  # a clip is many renders and an encode: longer than one render


def test_an_mp4_of_an_orbiting_light_reads_back_frame_for_frame(
    tmp_path: Path, renderer: Renderer
) -> None:
    out = tmp_path / "o.mp4"
    run = lightlab("animate", "teapot-brass", "--orbit-light", "0", "--seconds", "1",
                   "--fps", "12", "--size", "96x64", "--samples", "0", "-o", str(out),
                   timeout=CLIP_TIMEOUT_S)
    assert run.returncode == 0, run.stderr
    assert "animate [" in run.stderr, "a progress bar"
    frames = imageio.mimread(out, memtest=False)
    assert len(frames) == 12 and frames[0].shape == (64, 96, 3)
    # Frame k is the scene with the light turned k/12 of a circle, within what
    # H.264 at CRF 18 loses.
    scene = presets.load(presets.find("teapot-brass"))
    for k in (0, 3, 7):
        expected = renderer.render_image(animate.frame_scene(scene, [animate.OrbitLight(0)],
                                                             k, 12), 96, 64)
        error = np.abs(frames[k].astype(int) - expected.astype(int)).mean()
        assert error < 3.0, (k, error)
    assert np.abs(frames[0].astype(int) - frames[6].astype(int)).mean() > 3.0, "it moves"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".ll-")], "no temp left"


@pytest.mark.parametrize("suffix", [".webm", ".gif"])
def test_webm_and_gif(tmp_path: Path, suffix: str) -> None:
    out = tmp_path / f"clip{suffix}"
    run = lightlab("animate", "course-init", "--orbit-camera", "--vary",
                   "material.shininess=1:200:log", "--seconds", "0.5", "--fps", "10",
                   "--size", "64x48", "-o", str(out), timeout=CLIP_TIMEOUT_S)
    assert run.returncode == 0, run.stderr
    frames = imageio.mimread(out, memtest=False)
    assert len(frames) == 5 and frames[0].shape[:2] == (48, 64)


def test_an_existing_file_is_kept_unless_forced(tmp_path: Path) -> None:
    out = tmp_path / "mine.gif"
    out.write_bytes(b"a user's own file")
    run = lightlab("animate", "course-init", "--orbit-light", "0", "--seconds", "0.2",
                   "--size", "32x32", "-o", str(out), timeout=CLIP_TIMEOUT_S)
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert out.read_bytes() == b"a user's own file"


def test_the_motions_by_their_geometry() -> None:
    scene = presets.load(presets.find("course-init"))  # light 0: direction (-1, -1, -1)
    quarter = animate.frame_scene(scene, [animate.OrbitLight(0)], 1, 4)
    # A quarter turn about +y, right-handed: (x, y, z) -> (z, y, -x).
    assert quarter.lights[0].direction == pytest.approx((-1.0, -1.0, 1.0))
    half = animate.frame_scene(scene, [animate.OrbitCamera()], 2, 4)
    eye, target = np.array(scene.camera.eye), np.array(scene.camera.target)
    assert np.linalg.norm(np.array(half.camera.eye) - target) == \
        pytest.approx(np.linalg.norm(eye - target))
    assert np.array(half.camera.eye) - target == pytest.approx(-(eye - target), abs=1e-12)
    vary = [sweep.parse_vary("material.shininess=1:100:log", default_steps=2)]
    values = [animate.frame_scene(scene, vary, k, 5).objects[0].material.shininess
              for k in range(5)]
    assert values == pytest.approx([1.0, math.sqrt(10), 10.0, 10 * math.sqrt(10), 100.0])


def test_bad_requests_are_one_line_errors(tmp_path: Path) -> None:
    for args, words in [
        (["--orbit-light", "0", "--size", "33x32"], "needs an even width and height"),
        (["--seconds", "1"], "expected a motion"),
        (["--orbit-light", "5"], "the scene has lights 0 ... 0"),
    ]:
        run = lightlab("animate", "course-init", *args, "-o", str(tmp_path / "x.mp4"),
                       timeout=CLIP_TIMEOUT_S)
        assert run.returncode == 2 and words in run.stderr, run.stderr
        assert run.stderr.count("\n") == 1
    assert not list(tmp_path.iterdir())


def test_a_failed_encode_leaves_the_old_file(tmp_path: Path) -> None:
    out = tmp_path / "clip.mp4"
    out.write_bytes(b"old")

    def broken(tmp: Path) -> None:
        assert tmp.suffix == ".mp4" and tmp.parent == tmp_path
        tmp.write_bytes(b"half")  # stands for ffmpeg, which writes the file itself
        raise RuntimeError("ffmpeg died")

    with pytest.raises(RuntimeError):
        files.write_via_temp_path(out, broken)
    assert out.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["clip.mp4"]


def test_motions_and_rates_that_would_mislead_are_refused() -> None:
    base = presets.load(presets.find("course-init"))
    # Before: each was accepted, and the clip was not what was asked for.
    with pytest.raises(presets.PresetError, match="--orbit-light: 0: is given twice"):
        animate.check_motions(base, [animate.OrbitLight(0), animate.OrbitLight(0)])
    with pytest.raises(presets.PresetError, match="another --vary already varies"):
        animate.check_motions(base, [sweep.parse_vary("material.shininess=1:9", default_steps=2),
                                     sweep.parse_vary("objects[0].material.shininess=9:1",
                                                      default_steps=2)])
    animate.check_motions(base, [sweep.parse_vary("material.kd=0:1", default_steps=2),
                                 sweep.parse_vary("material.ks=0:1", default_steps=2)])
    # A GIF's delays are hundredths of a second: 240 fps played at 10.
    with pytest.raises(presets.PresetError, match="a GIF plays at most 50 frames per second"):
        animate.check_output(Path("c.gif"), (8, 8), 48, fps=240)
    animate.check_output(Path("c.gif"), (8, 8), 10, fps=50)
    animate.check_output(Path("c.mp4"), (8, 8), 48, fps=240)
    # --fps below 1 is what the message says it is (it blamed --seconds: "0 frames").
    with pytest.raises(presets.PresetError, match=r"--fps: 0\.001: expected 1 \.\.\. 240"):
        animate.frame_count(1.0, 0.001)


def test_a_duration_of_no_whole_frame_and_a_light_past_the_last_are_refused() -> None:
    with pytest.raises(presets.PresetError, match="0 frames"):
        animate.frame_count(0.01, 24.0)  # 0.24 of a frame rounds to none
    assert animate.frame_count(0.03, 24.0) == 1
    scene = presets.load(presets.find("course-init"))
    count = len(scene.lights)
    animate.check_motions(scene, [animate.OrbitLight(count - 1)])
    with pytest.raises(presets.PresetError, match=rf"the scene has lights 0 \.\.\. {count - 1}"):
        animate.check_motions(scene, [animate.OrbitLight(count)])
