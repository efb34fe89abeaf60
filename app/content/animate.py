"""Animations: a scene in motion, rendered frame by frame offscreen and encoded.

Motions (any number at once, applied in order to each frame's scene):
- OrbitLight(n): light n circles the scene once about the vertical (y) axis
  through the camera's target: a directional light's direction turns, a point
  or spot light's position (and a spot's axis) goes round;
- OrbitCamera(): the eye circles the target once about the camera's up axis;
- a sweep.Vary over time: the value runs from START on the first frame to STOP
  on the last, evenly or evenly in log.

A circle is a loop, so its frames are spaced by 1/frames of a turn (the last
frame is not the first one again); a value sweep includes both ends.

MP4 (H.264) and WebM (VP9) are encoded by the ffmpeg binary imageio-ffmpeg
ships, streamed frame by frame; GIF through Pillow. Every output is written to
a temporary file beside the target and renamed over it (app.files), so an
interrupted encode leaves no half file.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from app.content.sweep import Vary, overlap, spaced, with_value
from app.model.scene import Light, LightType, Scene, Vec3
from app.scenefiles.presets import PresetError

FORMATS = (".mp4", ".webm", ".gif")
MAX_FRAMES = 10_000
# A GIF is assembled in memory by Pillow: past this many pixels in all, say so
# rather than run out of memory (100 frames at 1280x720 is 92 million).
MAX_GIF_PIXELS = 400_000_000
MAX_GIF_FPS = 50


@dataclass(frozen=True)
class OrbitLight:
    index: int


@dataclass(frozen=True)
class OrbitCamera:
    pass


Motion = OrbitLight | OrbitCamera | Vary


def _turn(v: Vec3, angle: float, centre: Vec3 = (0.0, 0.0, 0.0)) -> Vec3:
    """v turned by `angle` radians about the y axis through `centre` (right-handed)."""
    c, s = math.cos(angle), math.sin(angle)
    x, y, z = (v[0] - centre[0], v[1] - centre[1], v[2] - centre[2])
    return (c * x + s * z + centre[0], y + centre[1], -s * x + c * z + centre[2])


def _about(v: Vec3, axis: Vec3, angle: float) -> Vec3:
    """Rodrigues' rotation of v about the unit `axis`."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    p = np.asarray(v, dtype=np.float64)
    out = (p * math.cos(angle) + np.cross(a, p) * math.sin(angle)
           + a * float(a @ p) * (1.0 - math.cos(angle)))
    return (float(out[0]), float(out[1]), float(out[2]))


def check_motions(scene: Scene, motions: Sequence[Motion]) -> None:
    if not motions:
        raise PresetError("animate", "", "expected a motion: --orbit-light N, "
                          "--orbit-camera or --vary key.path=START:STOP[:log]")
    seen: list[Motion] = []
    for m in motions:
        # The same motion twice: the second would silently undo or double the first.
        if isinstance(m, OrbitLight) and m in seen:
            raise PresetError("--orbit-light", str(m.index), "is given twice")
        if isinstance(m, Vary) and any(isinstance(v, Vary) and overlap(v.path, m.path)
                                       for v in seen):
            raise PresetError("--vary", m.path, "varies a value another --vary already varies")
        seen.append(m)
        if isinstance(m, OrbitLight):
            if not 0 <= m.index < len(scene.lights):
                raise PresetError("--orbit-light", str(m.index),
                                  f"the scene has lights 0 ... {len(scene.lights) - 1}")
            if scene.lights[m.index].type is LightType.AMBIENT:
                raise PresetError("--orbit-light", str(m.index),
                                  "an ambient light has no direction to turn")


def frame_scene(scene: Scene, motions: Sequence[Motion], frame: int, frames: int) -> Scene:
    """The scene at `frame` of `frames`."""
    turn = 2.0 * math.pi * frame / frames
    for m in motions:
        if isinstance(m, OrbitLight):
            lights = list(scene.lights)
            lights[m.index] = _orbit(lights[m.index], turn, scene.camera.target)
            scene = dataclasses.replace(scene, lights=tuple(lights))
        elif isinstance(m, OrbitCamera):
            cam = scene.camera
            offset = tuple(e - t for e, t in zip(cam.eye, cam.target, strict=True))
            turned = _about((offset[0], offset[1], offset[2]), cam.up, turn)
            eye = (turned[0] + cam.target[0], turned[1] + cam.target[1],
                   turned[2] + cam.target[2])
            scene = dataclasses.replace(scene, camera=dataclasses.replace(cam, eye=eye))
        else:
            start, stop = m.values[0], m.values[-1]
            value = float(spaced(start, stop, frames, m.log)[frame]) if frames > 1 else start
            scene = with_value(scene, m.path, value)
    return scene


def _orbit(light: Light, angle: float, centre: Vec3) -> Light:
    if light.type is LightType.DIRECTIONAL:
        return dataclasses.replace(light, direction=_turn(light.direction, angle))
    return dataclasses.replace(light, position=_turn(light.position, angle, centre),
                               direction=_turn(light.direction, angle))


def frame_count(seconds: float, fps: float) -> int:
    if not (seconds > 0 and math.isfinite(seconds)):
        raise PresetError("--seconds", str(seconds), "expected a duration above 0")
    if not (1 <= fps <= 240):  # as the message says (0.001 fps made "0 frames; --seconds")
        raise PresetError("--fps", str(fps), "expected 1 ... 240 frames per second")
    exact = seconds * fps  # a number first: round(inf) would be an OverflowError
    if not exact <= MAX_FRAMES + 0.5:
        raise PresetError("--seconds", f"{seconds:g}", f"{exact:.3g} frames at {fps:g} fps; "
                          f"at most {MAX_FRAMES}")
    frames = round(exact)
    if frames < 1:
        raise PresetError("--seconds", str(seconds), f"{frames} frames; at most {MAX_FRAMES}")
    return frames


def check_output(path: Path, size: tuple[int, int], frames: int,
                 fps: float | None = None) -> None:
    suffix = path.suffix.lower()
    if suffix == ".gif" and fps is not None and fps > MAX_GIF_FPS:
        # A GIF's delays are in hundredths of a second, and players show a
        # delay under 2 as 10: --fps 240 made a GIF that played at 10 fps.
        raise PresetError("--fps", f"{fps:g}", f"a GIF plays at most {MAX_GIF_FPS} frames per "
                          "second (its delays are in hundredths of a second); use .mp4 or .webm")
    if suffix not in FORMATS:
        raise PresetError(str(path), "", f"expected a {', '.join(FORMATS)} file")
    width, height = size
    if suffix != ".gif" and (width % 2 or height % 2):
        raise PresetError(str(path), "", f"{suffix} video needs an even width and height, "
                          f"got {width}x{height}")
    if suffix == ".gif" and width * height * frames > MAX_GIF_PIXELS:
        raise PresetError(str(path), "", f"{frames} frames at {width}x{height} is too much "
                          "for a GIF; use .mp4 or .webm, or a smaller --size")


def render_frames(scene: Scene, motions: Sequence[Motion], frames: int,
                  render: Callable[[Scene, int], np.ndarray]) -> Iterator[np.ndarray]:
    """Each frame's pixels, in order; `render(scene, index)` draws one."""
    for index in range(frames):
        yield render(frame_scene(scene, motions, index, frames), index)


def encode(path: Path, frames: Iterator[np.ndarray], size: tuple[int, int],
           fps: float) -> int:
    """Write the frames to `path` atomically; the number of frames written."""
    from app.files import write_via_temp_path

    count = 0

    def video(tmp: Path) -> None:
        nonlocal count
        import imageio_ffmpeg  # type: ignore[import-untyped]

        codec, params = (("libx264", ["-crf", "18", "-preset", "medium"])
                         if tmp.suffix.lower() == ".mp4"
                         else ("libvpx-vp9", ["-crf", "30", "-b:v", "0", "-row-mt", "1"]))
        writer = imageio_ffmpeg.write_frames(
            str(tmp), size, fps=fps, codec=codec, quality=None, macro_block_size=1,
            pix_fmt_out="yuv420p", output_params=params)
        writer.send(None)  # start ffmpeg
        try:
            for pixels in frames:
                writer.send(np.ascontiguousarray(pixels))
                count += 1
        finally:
            writer.close()

    if path.suffix.lower() == ".gif":
        from PIL import Image

        from app.files import write_stream

        images = [Image.fromarray(np.ascontiguousarray(p), mode="RGB") for p in frames]
        write_stream(path, lambda f: images[0].save(
            f, format="GIF", save_all=True, append_images=images[1:],
            duration=round(1000.0 / fps), loop=0))
        return len(images)
    write_via_temp_path(path, video)
    return count


def bench_figures(ctx: object, frames: int = 50, size: tuple[int, int] = (1280, 720),
                  samples: int = 4) -> dict[str, object]:
    """Frames per second of `lightlab animate teapot-brass --orbit-light 0` at
    `size`: drawing and reading back alone, and with the H.264 encode."""
    import tempfile
    import time

    from app.render.renderer import Renderer
    from app.scenefiles import presets

    renderer = Renderer(ctx)  # type: ignore[arg-type]
    scene = presets.load(presets.find("teapot-brass"))
    motions = [OrbitLight(0)]
    width, height = size

    def draw(s: Scene, _: int) -> np.ndarray:
        return renderer.render_image(s, width, height, samples=samples)

    draw(scene, 0)  # compile and allocate outside the timing
    start = time.perf_counter()
    for _ in render_frames(scene, motions, frames, draw):
        pass
    render_s = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        encode(Path(folder) / "bench.mp4", render_frames(scene, motions, frames, draw),
               size, 25.0)
        total_s = time.perf_counter() - start
    return {"size": f"{width}x{height}", "samples": samples, "frames": frames,
            "render_fps": round(frames / render_s, 1),
            "render_and_encode_fps": round(frames / total_s, 1)}
