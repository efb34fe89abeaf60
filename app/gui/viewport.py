"""The 3D view: the core renderer's frame in a texture, shown as an ImGui image,
and the mouse gestures on it (orbit, pan, zoom, pick an object, drag a light).

The frame is drawn by Renderer.draw, the same path `lightlab render` takes, and
only when something it depends on changed, so an idle lab costs nothing.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import moderngl
import numpy as np
from imgui_bundle import imgui

from app.gui import view_labels
from app.model import paths
from app.model.scene import Scene
from app.model.variants import variant_for
from app.render.compositing import Compositor
from app.render.glyphs import LightGlyphs
from app.render.programs import ShaderCompileError
from app.render.renderer import DrawStats, Renderer
from app.render.targets import FrameTimer, ViewTarget, image_texture, keep_binding
from app.render.vectors import OverlayLines
from app.state import camera_control, instruments, picking, warmup
from app.state.instruments import SplitMode
from app.state.state import AppState
from app.teaching import probe as probing


@dataclass
class FrameStats:
    cpu_draw_ms: float = 0.0  # CPU time of Renderer.draw + glyphs (submission)
    gpu_ms: float = 0.0  # GL timer query around the same
    triangles: int = 0
    variant: str = ""
    compile_seconds: float = 0.0
    redraws: int = 0


# Motion resolution: the frame budget the view aims for while the scene changes
# every frame (60 fps, GUI included), the smallest scale it may drop to, and how
# soon after the last redraw a change counts as continuing motion.
MOTION_BUDGET_MS = 1000.0 / 60.0
MIN_MOTION_SCALE = 0.3
MOTION_WINDOW_S = 0.1


class Viewport:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.renderer = Renderer(ctx)
        self.glyphs = LightGlyphs(ctx)
        self.lines = OverlayLines(ctx)
        self.compositor = Compositor(ctx)
        self._view = ViewTarget(ctx)
        # The split view's two halves, each a whole view drawn by Renderer.draw.
        self._halves = (ViewTarget(ctx), ViewTarget(ctx))
        self._split_drag = False
        self.sources: tuple[str, str, str] | None = None  # (variant, vertex, fragment)
        # The timer query is read one frame late, after the swap: reading it
        # at once would wait for the GPU (llvmpipe's threads) before ImGui
        # could even start building the frame.
        self._timer = FrameTimer(ctx)
        self._drawn_key: tuple[object, ...] | None = None
        self.stats = FrameStats()
        self._drag: str | None = None  # "orbit", "pan", "light"
        self._handle: picking.Handle | None = None
        self._warm_source: tuple[Scene, int] | None = None
        self._warm_queue: list[Scene] = []
        self._warm_pending = False  # the neighbours of _warm_source are still to be made
        self._warm_since = 0.0  # when _warm_source became the scene on show
        self._warmed: set[tuple[object, ...]] = set()
        self._press = (0.0, 0.0)
        self._moved = False
        # The reduced-resolution target used during motion, and its state.
        self._motion = ViewTarget(ctx, smooth=True)
        self.motion_scale = 1.0
        self.reduced = False  # the texture on show is the reduced one
        self._last_redraw = 0.0
        self._state: AppState | None = None
        self._heatmap: moderngl.Texture | None = None  # Measure's error heat map

    @property
    def size(self) -> tuple[int, int]:
        return self._view.size

    @property
    def texture(self) -> moderngl.Texture | None:
        return self._view.texture

    @property
    def framebuffer(self) -> moderngl.Framebuffer | None:
        return self._view.framebuffer

    @property
    def drawn_scene(self) -> Scene | None:
        """The scene the view's frame now shows (None before the first frame
        and after `invalidate`)."""
        if self._drawn_key is None:
            return None
        scene = self._drawn_key[0]
        assert isinstance(scene, Scene)
        return scene

    def invalidate(self) -> None:
        """Draw the next frame afresh even if nothing it depends on changed
        (after F5 reloads the shaders, or a lost GL state)."""
        self._drawn_key = None

    def warm_up_done(self, state: AppState) -> bool:
        """True when every neighbouring variant of the scene on show has been
        compiled (nothing is queued or waiting for the scene to hold still)."""
        return not self._warm_queue and not self._warm_pending \
            and self._warm_source == (state.scene, state.selected_light)

    def _resize(self, width: int, height: int) -> None:
        if self._view.ensure(width, height):
            self._drawn_key = None

    def render(self, state: AppState, width: int, height: int,
               frame_ms: float = 0.0, *, full: bool = False) -> None:
        """Draw the frame into the texture if the scene, size or overlays changed.

        `frame_ms` is the whole app's last frame time: while the scene changes
        frame after frame, the view scales its resolution to keep that within
        MOTION_BUDGET_MS; a frame with no change is drawn again at full size."""
        width, height = max(width, 1), max(height, 1)
        if self._timer.pending:
            self.stats = replace(self.stats, gpu_ms=self._timer.elapsed_ms)
        self._resize(width, height)
        key = (state.scene, width, height, state.show_glyphs, state.selected_light,
               state.ui_scale, _instrument_key(state))
        changed = key != self._drawn_key
        if not changed and not self.reduced:
            return
        self._state = state
        now = time.perf_counter()
        # A change soon after the last one is motion (a drag, the animation):
        # draw it at the adapted motion scale. A frame that holds still after
        # reduced ones is drawn again at full resolution.
        moving = (changed and not full and state.motion_resolution
                  and now - self._last_redraw < MOTION_WINDOW_S)
        if moving:
            self._adapt_motion_scale(frame_ms)
        if changed:
            self._last_redraw = now
        target = self._target(width, height, self.motion_scale if moving else 1.0)
        assert target is not None
        start = time.perf_counter()
        try:
            # hello_imgui draws ImGui into the window's framebuffer afterwards:
            # give it back exactly the binding and viewport it had.
            with keep_binding(self.ctx), self._timer.time():
                stats, plain = self._draw_view(state, target)
                # The Code view's GLSL: the program just drawn with (already
                # compiled, so this is a cache lookup).
                compiled = self.renderer.programs.get(stats.variant)
                self.sources = (stats.variant.label(), compiled.vertex.text,
                                compiled.fragment.text)
                self._update_probe(state, target, plain)
                self._draw_overlays(state, target)
                if state.show_glyphs:
                    self.glyphs.draw(state.scene, target, state.selected_light,
                                     line_px=self._line_px(state, target))
        except (ShaderCompileError, ValueError, moderngl.Error) as e:
            # Keep the last good picture and say why; never lose the scene.
            state.status = f"Cannot draw this scene: {str(e).splitlines()[0]}"
            self._drawn_key = key
            return
        cpu = time.perf_counter() - start
        self.stats = FrameStats(
            cpu_draw_ms=cpu * 1e3, gpu_ms=self.stats.gpu_ms,
            triangles=stats.triangles, variant=stats.variant.label(),
            compile_seconds=stats.compile_seconds, redraws=self.stats.redraws + 1)
        self._drawn_key = key
        self._warmed.add((stats.variant, tuple((o.mesh, o.resolution)
                                               for o in state.scene.objects)))

    def _draw_view(self, state: AppState,
                   target: moderngl.Framebuffer) -> tuple[DrawStats, bool]:
        """The scene, a term view of it, or the split view into `target`;
        True when the frame is the scene's plain lit colour (so the probe can
        read its GPU value from it)."""
        scene = state.scene
        term = instruments.term_view(scene, state.term_mode, state.term_light,
                                     state.marker_colour)
        if state.split_mode is SplitMode.OFF:
            return self.renderer.draw(scene, target, term=term), term is None
        a, b = instruments.split_scenes(scene, state.split_mode, state.split_preset)
        (ta, fa), (tb, fb) = self._split_targets(target.size)
        stats = self.renderer.draw(a, fa, term=term)
        self.renderer.draw(b, fb, term=instruments.term_view(
            b, state.term_mode, state.term_light, state.marker_colour))
        self.compositor.draw(ta, tb, target, split_px=state.split_x * target.size[0],
                             difference=state.split_difference, gain=state.difference_gain)
        return stats, False

    def _split_targets(self, size: tuple[int, int]) -> list[
            tuple[moderngl.Texture, moderngl.Framebuffer]]:
        halves = []
        for half in self._halves:
            half.ensure(*size)
            assert half.texture is not None and half.framebuffer is not None
            halves.append((half.texture, half.framebuffer))
        return halves

    def _update_probe(self, state: AppState, target: moderngl.Framebuffer,
                      plain: bool) -> None:
        """Follow the probe's surface point into this view (AppState.follow_probe:
        a pixel just probed, or a scene or view size changed), and read the
        GPU's value at the pixel the point lies in: from the frame just drawn
        when it is the plain scene at full resolution (before any overlay),
        else from an offscreen render of the scene through the same
        Renderer.draw. Not during a reduced-resolution motion frame: the still
        frame after it reads it."""
        w, h = self.size
        state.follow_probe(w, h)
        result = state.current_probe()
        if result is None or target is not self.framebuffer:
            return
        x, y = result.x, result.y
        if plain:
            raw = target.read(viewport=(x, h - 1 - y, 1, 1), components=3)
            pixel = np.frombuffer(raw, np.uint8).astype(np.float64) / 255.0
            result.gpu = (float(pixel[0]), float(pixel[1]), float(pixel[2]))
        else:
            result.read_gpu(self.renderer.render_image(state.scene, w, h))
            target.use()

    def _draw_overlays(self, state: AppState, target: moderngl.Framebuffer) -> None:
        """Normals and the probe's arrows, over the frame (GL in app/render)."""
        scene = state.scene
        if state.show_normals and scene.objects:
            segments = probing.normal_segments(scene, state.normal_length)
            self.lines.draw(scene, target, [(segments, instruments.NORMALS_COLOUR)],
                            depth_test=True, line_px=0.5 * self._line_px(state, target))
        result = state.current_probe()
        if state.show_vectors and result is not None:
            origin = np.asarray(result.at_pixel.point)
            view = np.asarray(result.at_pixel.view)
            groups = [(instruments.arrow(origin, d, view), colour)
                      for _, d, colour in instruments.probe_vectors(result, state.selected_light)]
            self.lines.draw(scene, target, groups, depth_test=False,
                            line_px=self._line_px(state, target))

    def _line_px(self, state: AppState, target: moderngl.Framebuffer) -> float:
        """Glyph and arrow width in `target`'s pixels: 2 px at 1x UI scale, in
        proportion in a reduced-resolution motion frame."""
        return 2.0 * state.ui_scale * target.size[0] / max(self.size[0], 1)

    def _adapt_motion_scale(self, frame_ms: float) -> None:
        """Feedback on the measured frame time: shrink while over budget, grow
        back while comfortably under it."""
        if frame_ms > MOTION_BUDGET_MS:
            self.motion_scale = max(MIN_MOTION_SCALE, self.motion_scale * 0.85)
        elif frame_ms < 0.8 * MOTION_BUDGET_MS:
            self.motion_scale = min(1.0, self.motion_scale * 1.1)

    def _target(self, width: int, height: int, scale: float) -> moderngl.Framebuffer | None:
        """The full-size framebuffer, or the reduced one for a frame in motion."""
        self.reduced = scale < 0.999
        if not self.reduced:
            return self.framebuffer
        self._motion.ensure(max(1, round(width * scale)), max(1, round(height * scale)))
        return self._motion.framebuffer

    @property
    def shown_texture(self) -> moderngl.Texture | None:
        return self._motion.texture if self.reduced else self.texture

    def warm_up_one(self, state: AppState) -> bool:
        """Compile one not-yet-seen neighbouring variant; False when none is left."""
        if self._warm_source != (state.scene, state.selected_light):
            # Not in the frame of a change: that frame is the click's, and
            # must show it without a compile (or the neighbours' placement) in it.
            self._warm_source = (state.scene, state.selected_light)
            self._warm_queue = []
            self._warm_pending = True
            self._warm_since = time.perf_counter()
            return True
        if self._warm_pending:
            # Only once the scene has held still a moment: a run of quick
            # clicks (or slider steps) compiles nothing between them.
            if time.perf_counter() - self._warm_since < warmup.QUIET_S:
                return True
            self._warm_pending = False
            self._warm_queue = warmup.neighbours(state.scene, state.selected_light,
                                                 state.selected_object, state.view_aspect)
            return True
        while self._warm_queue:
            candidate = self._warm_queue.pop(0)
            variant = variant_for(candidate)
            meshes_key = tuple((o.mesh, o.resolution) for o in candidate.objects)
            key = (variant, meshes_key)
            # Compiled once is not enough: the program cache may have evicted it
            # since. One still there is touched, so that the cache (least
            # recently used goes first) keeps every neighbour of the scene on show.
            if key in self._warmed and variant in self.renderer.programs:
                self.renderer.programs.get(variant)
                continue
            self._warmed.add(key)
            self.screenshot_pixels(candidate, warmup.WARM_SIZE, warmup.WARM_SIZE)
            return True
        return False

    def read_pixels(self) -> np.ndarray:
        """The view's full-resolution frame as uint8 (H, W, 3), top row first (for tests)."""
        assert self.framebuffer is not None
        if self.reduced and self._state is not None:
            self.render(self._state, *self.size, full=True)
        # Through the framebuffer (glReadPixels), not glGetTexImage: the latter
        # read stale data under hello_imgui's GL state on Mesa.
        with keep_binding(self.ctx):
            raw = self.framebuffer.read(components=3)
        w, h = self.framebuffer.size
        return np.frombuffer(raw, np.uint8).reshape(h, w, 3)[::-1].copy()

    def measure_pixels(self, scene: Scene, width: int, height: int) -> np.ndarray:
        """The scene alone as float32, offscreen at the view's size: what Measure holds
        against the reference (no glyph, arrow or term view in it)."""
        with keep_binding(self.ctx):
            return self.renderer.render_image(scene, width, height, dtype="f32")

    def set_heatmap(self, rgb: np.ndarray | None) -> None:
        """Upload a heat map (H, W, 3 uint8, top row first) to show instead of the frame."""
        if self._heatmap is not None:
            self._heatmap.release()
            self._heatmap = None
        if rgb is not None:
            self._heatmap = image_texture(self.ctx, rgb)

    def screenshot_pixels(self, scene: Scene, width: int, height: int) -> np.ndarray:
        """Offscreen, without glyphs, through the same draw path as `lightlab render`."""
        with keep_binding(self.ctx):
            return self.renderer.render_image(scene, width, height)

    # ------------------------------------------------------------ ImGui

    def show(self, state: AppState, width: int, height: int, frame_ms: float = 0.0) -> None:
        """The image item plus its mouse gestures; call inside a window."""
        self.render(state, width, height, frame_ms)
        texture = self.shown_texture
        if state.show_heatmap and self._heatmap is not None \
                and self._heatmap.size == (width, height):
            texture = self._heatmap
        assert texture is not None
        origin = imgui.get_cursor_screen_pos()
        # GL's rows run bottom to top: flip the texture coordinates.
        imgui.image(imgui.ImTextureRef(texture.glo), imgui.ImVec2(width, height),
                    imgui.ImVec2(0, 1), imgui.ImVec2(1, 0))
        # Text and marks over the image (ImGui's draw list, not the texture).
        view_labels.draw(state, origin.x, origin.y, width, height)
        if self._instrument_gestures(state, origin.x, origin.y, width):
            return
        self._gestures(state, origin.x, origin.y, width, height)

    def _instrument_gestures(self, state: AppState, ox: float, oy: float, width: int) -> bool:
        """Ctrl+click (or Ctrl+drag) probes a pixel; dragging the split line
        moves it. True when the mouse was the instruments', not the camera's."""
        io = imgui.get_io()
        hovered = imgui.is_item_hovered()
        left = imgui.MouseButton_.left
        mx, my = io.mouse_pos.x - ox, io.mouse_pos.y - oy
        if self._split_drag:
            if not imgui.is_mouse_down(left):
                self._split_drag = False
            else:
                state.split_x = min(max(mx / max(width, 1), 0.0), 1.0)
            return True
        if self._drag is not None:
            return False
        if hovered and state.split_mode is not SplitMode.OFF and not state.split_difference \
                and imgui.is_mouse_clicked(left) and abs(mx - state.split_x * width) <= 6:
            self._split_drag = True
            return True
        if hovered and io.key_ctrl and imgui.is_mouse_down(left):
            # The pixel the mouse is over, row 0 at the top like the renderer's images.
            w, h = self.size
            x, y = int(mx), int(my)
            # The click takes the point there, even on the probe's own pixel
            # (its point may be hidden); a drag each new pixel it crosses.
            if 0 <= x < w and 0 <= y < h and (imgui.is_mouse_clicked(left)
                                              or (x, y) != state.probe_pixel):
                state.probe_pixel = (x, y)
                state.follow_probe(w, h)  # the point at that pixel of this view
            return True
        return False

    def _gestures(self, state: AppState, ox: float, oy: float, width: int, height: int) -> None:
        io = imgui.get_io()
        hovered = imgui.is_item_hovered()
        mx, my = io.mouse_pos.x - ox, io.mouse_pos.y - oy
        scene = state.scene
        pressed = False
        if hovered and imgui.is_mouse_clicked(imgui.MouseButton_.left) and not io.key_shift:
            pressed = True
            handle = picking.pick_handle(scene, width, height, mx, my)
            if handle is not None:
                self._drag, self._handle = "light", handle
                state.selected_light = handle.light
            else:
                self._drag = "orbit"
        elif hovered and (imgui.is_mouse_clicked(imgui.MouseButton_.middle)
                          or (imgui.is_mouse_clicked(imgui.MouseButton_.left) and io.key_shift)):
            pressed, self._drag = True, "pan"
        if pressed:
            self._press, self._moved = (mx, my), False
        if self._drag is not None and not (imgui.is_mouse_down(imgui.MouseButton_.left)
                                           or imgui.is_mouse_down(imgui.MouseButton_.middle)):
            flick = camera_control.drag_delta(False, self._moved, self._press, (mx, my),
                                              (1.0, 1.0)) != (0.0, 0.0)
            if self._drag == "orbit" and not self._moved and not flick:
                # A click, not a drag: select the object under the mouse.
                picked = picking.pick_object(scene, width, height, *self._press)
                if picked is not None:
                    state.selected_object = picked
            self._drag = None
            state.history.close()
        # The press frame's delta is the pointer's way from wherever it was
        # (the panel): not a drag. Nor is anything within the drag threshold
        # of the press point: a press without a drag selects.
        dx, dy = camera_control.drag_delta(pressed, self._moved, self._press, (mx, my),
                                           (io.mouse_delta.x, io.mouse_delta.y))
        if self._drag is not None and (dx or dy):
            self._moved = True
            if self._drag == "orbit":
                cam = camera_control.orbit(scene.camera, dx, dy)
                state.edit(replace(scene, camera=cam), key="view-orbit")
            elif self._drag == "pan":
                cam = camera_control.pan(scene.camera, dx, dy, height)
                state.edit(replace(scene, camera=cam), key="view-pan")
            elif self._drag == "light" and self._handle is not None \
                    and self._handle.light < len(scene.lights):
                moved = picking.drag_handle(scene, self._handle, width, height, mx, my)
                state.edit(paths.replaced(scene, f"lights[{self._handle.light}]", moved),
                           key="view-light")
                # Follow the mouse from where the handle now is.
                fresh = [h for h in picking.handles(state.scene)
                         if (h.light, h.kind) == (self._handle.light, self._handle.kind)]
                self._handle = fresh[0] if fresh else None
        if hovered and io.mouse_wheel:
            cam = camera_control.zoom(scene.camera, io.mouse_wheel)
            # A burst of notches is one undo step.
            state.edit(replace(state.scene, camera=cam), key="view-zoom",
                       burst_s=camera_control.ZOOM_BURST_S)

    def release(self) -> None:
        for target in (*self._halves, self._motion, self._view):
            target.release()
        self._timer.release()
        self.lines.release()
        self.compositor.release()
        self.glyphs.release()
        self.renderer.release()
        self.set_heatmap(None)


def _instrument_key(state: AppState) -> tuple[object, ...]:
    """The instruments' options the frame depends on (a change redraws it)."""
    split = (state.split_mode, state.split_preset, state.split_x, state.split_difference,
             state.difference_gain) if state.split_mode is not SplitMode.OFF else None
    return (state.probe_pixel, state.probe_point, state.selected_light, state.show_vectors,
            state.show_normals, state.normal_length, split, state.term_mode, state.term_light,
            state.marker_colour)
