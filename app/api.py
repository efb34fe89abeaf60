"""Lighting Lab from Python: for notebooks and scripts (docs/api.md).

    from app import api
    teapot = api.load("teapot-brass").set("material.shininess", 200)
    pixels = teapot.render(640, 480)          # (480, 640, 3) uint8
    teapot.image().save(...)                  # a PIL image; or teapot.save("t.png")
    sheet = teapot.sweep("material.shininess=1:1000:7:log").sheet
    teapot.animate("t.mp4", orbit_light=0, seconds=4)

A Scene here wraps the lab's own frozen app.model.scene.Scene (`.model`): every
change returns a new Scene, and `set` takes the same key paths as `--set`
(app.scenefiles.presets.apply_override), checked by the same rules, so a mistake is the
same one-line PresetError the command line prints. In Jupyter a Scene shows
itself as its picture (`_repr_png_`).
"""

from __future__ import annotations

import dataclasses
import io
import threading
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w
from PIL import Image

from app.model import scene as model
from app.model.budgets import check_reference_size, check_size
from app.model.scene import (
    Camera,
    Frequency,
    Light,
    LightType,
    Material,
    Projection,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Transform,
)
from app.scenefiles import presets
from app.scenefiles.presets import PresetError

__all__ = [
    "Camera", "Frequency", "Lecture", "Light", "LightType", "Material", "PresetError",
    "Projection", "Scene", "SceneObject", "Shading", "Sides", "SpecularModel", "Sweep",
    "Transform", "build", "lecture", "load", "mesh_object", "use_renderer",
]

PREVIEW_SIZE = (384, 288)  # what a notebook shows


_RENDERER: list[Any] = []  # the one renderer the API draws with


def use_renderer(renderer: Any) -> None:
    """Draw with `renderer` (an app.render.renderer.Renderer on a context of
    your own, current when the API draws) instead of a headless one the API
    makes. Needed where the process already has a GL context: moderngl does
    not switch contexts, so a second one made behind the first one's back
    would leave it not current."""
    _RENDERER[:] = [renderer]
    _THREAD[:] = [threading.get_ident()]


_THREAD: list[int] = []  # the thread the API's GL context is current on


def _renderer() -> Any:
    """The renderer given to use_renderer, or one offscreen renderer of the
    API's own (EGL, no window), made on first use. A GL context is current on
    one thread: a render from another says so in one line, rather than
    moderngl's "cannot create renderbuffer"."""
    here = threading.get_ident()
    if _THREAD and _THREAD[0] != here:
        raise PresetError("api", "render", "the API draws on the thread that first drew "
                          "(a GL context is current on one thread); render from that thread")
    if not _RENDERER:
        from app.render.context import headless_context
        from app.render.renderer import Renderer

        _RENDERER.append(Renderer(headless_context()))
    _THREAD[:] = [here]
    return _RENDERER[0]


def load(name: str | Path) -> Scene:
    """A preset by name, a .toml file or a lab PNG."""
    from app.cli_args import load_scene

    return Scene(load_scene(name))


def build(*objects: SceneObject, lights: Sequence[Light] | None = None,
          **fields: Any) -> Scene:
    """A scene made in code: its objects, its lights (default: OpenGL's
    GL_LIGHT0) and any other Scene field (camera=, shading=, background=, title=)."""
    kwargs = dict(fields)
    if objects:
        kwargs["objects"] = tuple(objects)
    if lights is not None:
        kwargs["lights"] = tuple(lights)
    scene = model.Scene(**kwargs)
    # Through the same validation as a preset: a bad value is a PresetError.
    return Scene(presets.from_dict(presets.to_dict(scene), "api.build"))


def mesh_object(path: str | Path, **fields: Any) -> SceneObject:
    """An object drawing a mesh file (OBJ, PLY, STL, OFF, glTF/GLB); anything
    else is a PresetError (app.scenefiles.opening says what it is)."""
    from app.geometry.mesh_files import file_object
    from app.scenefiles.opening import MeshFile, open_path

    if not isinstance(open_path(Path(path)), MeshFile):
        raise PresetError(str(path), "", "is not a mesh file (OBJ, PLY, STL, OFF, glTF/GLB); "
                          "lightlab.load() opens a scene")
    return file_object(path, **fields)


@dataclass(frozen=True, eq=False)
class Sweep:
    base: Scene
    sheet: np.ndarray  # the labelled contact sheet, uint8 RGB
    scenes: tuple[Scene, ...]  # each tile's scene, row by row
    images: tuple[np.ndarray, ...]  # each tile's pixels

    def save(self, path: str | Path, *, force: bool = False) -> Path:
        """The sheet as a lab PNG (it reopens as the base scene)."""
        from app.scenefiles.images import save_png

        save_png(Path(path), self.sheet, self.base.model, replace_foreign=force)
        return Path(path)

    def _repr_png_(self) -> bytes:
        buffer = io.BytesIO()
        Image.fromarray(self.sheet, mode="RGB").save(buffer, format="PNG")
        return buffer.getvalue()


class Scene:
    """A lab scene: change it, render it, sweep it, animate it."""

    def __init__(self, scene: model.Scene | None = None) -> None:
        self.model = scene if scene is not None else model.Scene()

    def __repr__(self) -> str:
        return f"<lightlab Scene {self.model.title!r}: {len(self.model.objects)} objects, " \
               f"{len(self.model.lights)} lights>"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scene) and other.model == self.model

    __hash__ = None  # type: ignore[assignment]

    # ------------------------------------------------------------ changing

    def set(self, path: str, value: Any) -> Scene:
        """The scene with one value changed: `path` as --set spells it
        (material.shininess, lights[1].color, camera.eye, shading.frequency)."""
        plain = list(value) if isinstance(value, tuple) else value
        if isinstance(plain, Path):
            plain = str(plain)
        try:
            text = tomli_w.dumps({"v": plain}).split("=", 1)[1].strip()
        except (TypeError, ValueError, RecursionError):
            raise PresetError("api.set", path, f"expected a value a preset can hold (a number, "
                              f"a string, a list), got {type(value).__name__}") from None
        return Scene(presets.apply_override(self.model, f"{path}={text}", "api.set"))

    def replace(self, **fields: Any) -> Scene:
        """The scene with whole fields replaced (objects=, lights=, camera=, ...)."""
        return Scene(presets.from_dict(
            presets.to_dict(dataclasses.replace(self.model, **fields)), "api.replace"))

    def add(self, obj: SceneObject) -> Scene:
        return self.replace(objects=(*self.model.objects, obj))

    def toml(self) -> str:
        """The scene as a preset file would say it, defaults filled in."""
        return presets.dumps(self.model)

    # ------------------------------------------------------------ pictures

    def render(self, width: int = 512, height: int = 512, *, samples: int = 0,
               dtype: str = "u8") -> np.ndarray:
        """(height, width, 3): uint8, or float32 with dtype="f32". The same
        image `lightlab render` writes."""
        from app.geometry.mesh_files import check_files
        from app.render.gl_limits import check_render

        check_size(width, height, "api.render")
        if dtype not in ("u8", "f32"):
            raise PresetError("api.render", "dtype", f'expected "u8" or "f32", got {dtype!r}')
        check_files(self.model)
        renderer = _renderer()
        check_render(renderer.ctx, width, height, samples)  # the driver's own limits
        pixels: np.ndarray = renderer.render_image(self.model, width, height,
                                                   dtype=dtype, samples=samples)
        return pixels

    def reference(self, width: int = 256, height: int = 256) -> Any:
        """The float64 reference renderer's image of the same triangles: its
        `.color` is (h, w, 3) in [0, 1], `.interior()` the pixels away from
        silhouettes (app.reference.render.ReferenceImage)."""
        from app.reference import render as reference

        check_reference_size(width, height, "api.reference")  # before a byte is allocated
        return reference.render(self.model, width, height)

    def image(self, width: int = 512, height: int = 512, *, samples: int = 0) -> Image.Image:
        return Image.fromarray(self.render(width, height, samples=samples), mode="RGB")

    def save(self, path: str | Path, width: int = 512, height: int = 512, *,
             samples: int = 0, force: bool = False) -> Path:
        """A lab PNG: it carries the scene, so `lightlab open` restores it."""
        from app.scenefiles.images import save_png

        out = Path(path)
        if out.suffix.lower() != ".png":  # as `lightlab render -o` says
            raise PresetError(str(out), "", "a lab picture is a .png file (it carries its scene)")
        save_png(out, self.render(width, height, samples=samples), self.model,
                 replace_foreign=force)
        return out

    def _repr_png_(self) -> bytes:
        buffer = io.BytesIO()
        self.image(*PREVIEW_SIZE).save(buffer, format="PNG")
        return buffer.getvalue()

    # ------------------------------------------------------------ sweeps and clips

    def sweep(self, *varies: str, size: tuple[int, int] = (256, 256),
              samples: int = 0) -> Sweep:
        """One or two `key.path=START:STOP[:N][:log]` ranges: a row or a grid."""
        from app.content import sweep

        sheet, layout, images = sweep.run_sweep(
            self.model, [sweep.parse_vary(v) for v in varies], size,
            lambda s, w, h: _renderer().render_image(s, w, h, samples=samples),
            progress_label=None)
        return Sweep(self, sheet, tuple(Scene(t.scene) for t in layout), tuple(images))

    def frames(self, seconds: float = 4.0, fps: float = 25.0, *,
               orbit_light: int | Sequence[int] = (), orbit_camera: bool = False,
               vary: str | Sequence[str] = (), size: tuple[int, int] = (640, 360),
               samples: int = 4) -> Iterator[np.ndarray]:
        """The clip's frames, one (h, w, 3) uint8 array at a time."""
        from app.content import animate

        motions = self._motions(orbit_light, orbit_camera, vary)
        count = animate.frame_count(seconds, fps)
        width, height = size
        return animate.render_frames(
            self.model, motions, count,
            lambda s, _: _renderer().render_image(s, width, height, samples=samples))

    def animate(self, path: str | Path, seconds: float = 4.0, fps: float = 25.0, *,
                orbit_light: int | Sequence[int] = (), orbit_camera: bool = False,
                vary: str | Sequence[str] = (), size: tuple[int, int] = (640, 360),
                samples: int = 4) -> Path:
        """Write a .mp4, .webm or .gif clip (atomically); returns its path."""
        from app.content import animate

        out = Path(path)
        count = animate.frame_count(seconds, fps)
        animate.check_output(out, size, count, fps)
        frames = self.frames(seconds, fps, orbit_light=orbit_light, orbit_camera=orbit_camera,
                             vary=vary, size=size, samples=samples)
        animate.encode(out, frames, size, fps)
        return out

    def _motions(self, orbit_light: int | Sequence[int], orbit_camera: bool,
                 vary: str | Sequence[str]) -> list[Any]:
        from app.content import animate, sweep

        lights = [orbit_light] if isinstance(orbit_light, int) else list(orbit_light)
        varies = [vary] if isinstance(vary, str) else list(vary)
        motions: list[Any] = [animate.OrbitLight(n) for n in lights]
        if orbit_camera:
            motions.append(animate.OrbitCamera())
        motions += [sweep.parse_vary(v, default_steps=2) for v in varies]
        animate.check_motions(self.model, motions)
        return motions


def lecture(name: str | Path) -> Lecture:
    """A lecture by name (`lightlab lecture list`) or file: docs/lectures.md."""
    from app.content import lectures

    return Lecture(lectures.load(lectures.find(str(name))))


class Lecture:
    """A lecture's steps, to step through and draw as the lab and its slides do.

        talk = api.lecture("lighting")
        talk.scene(3)                   # step 3's Scene (steps count from 1)
        talk.picture(3, 640, 360)       # its picture, labels drawn, as `lecture render`
        talk.export("l.pdf", notes=True)
    """

    def __init__(self, model: Any) -> None:
        self.model = model  # app.content.lectures.Lecture

    def __repr__(self) -> str:
        return f"<lightlab Lecture {self.model.title!r}: {len(self)} steps>"

    def __len__(self) -> int:
        return len(self.model.steps)

    @property
    def title(self) -> str:
        return str(self.model.title)

    def headings(self) -> list[str]:
        return [s.heading for s in self.model.steps]

    def _step(self, number: int) -> Any:
        if not 1 <= number <= len(self):
            raise PresetError(self.model.name, "step", f"expected 1 ... {len(self)}, got {number}")
        return self.model.steps[number - 1]

    def scene(self, number: int) -> Scene:
        return Scene(self._step(number).scene)

    def caption(self, number: int) -> str:
        return str(self._step(number).caption)

    def picture(self, number: int, width: int = 1280, height: int = 720, *,
                samples: int = 0) -> np.ndarray:
        from app.content import slides

        return slides.step_picture(
            self._step(number),
            lambda s, w, h: Scene(s).render(w, h, samples=samples), (width, height))

    def export(self, path: str | Path, *, notes: bool = False, size: tuple[int, int] = (1280, 720),
               samples: int = 0, force: bool = False) -> Path:
        """The slides as a PDF (atomically; a file the lab did not write needs force)."""
        from app import files
        from app.content import slides

        out = Path(path)
        if out.suffix.lower() != ".pdf":
            raise PresetError(str(out), "", "the slides are a .pdf file")
        files.check_target(out, force=force)
        pages = (slides.slide(s, self.picture(s.number, *size, samples=samples), notes=notes)
                 for s in self.model.steps)
        files.write_file(out, slides.pdf_bytes(pages), force=True)
        return out

